#include "common/random.h"
#include <pcl/symmatch/data/surface_sampling.h>

#include <pcl/common/point_tests.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

namespace pcl {
namespace symmatch {

bool
triangleMeasures (const pcl::PointCloud<pcl::PointXYZ>& vertices, const std::vector<Eigen::Vector3i>& triangles,
                  std::vector<double>& areas, std::vector<Eigen::Vector3d>& centroids, std::string& error)
{
  const int n = int (vertices.size ());
  std::vector<double> out_areas (triangles.size ());
  std::vector<Eigen::Vector3d> out_centroids (triangles.size ());
  for (std::size_t t = 0; t < triangles.size (); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int v = triangles[t][k];
      if (v < 0 || v >= n) {
        error = "triangle " + std::to_string (t) + " names vertex " + std::to_string (v) + " of " + std::to_string (n);
        return false;
      }
      if (!pcl::isFinite (vertices[v])) {
        error =
            "triangle " + std::to_string (t) + " has a corner that is not finite (vertex " + std::to_string (v) + ")";
        return false;
      }
    }
    const Eigen::Vector3d a = vertices[triangles[t][0]].getVector3fMap ().cast<double> ();
    const Eigen::Vector3d b = vertices[triangles[t][1]].getVector3fMap ().cast<double> ();
    const Eigen::Vector3d c = vertices[triangles[t][2]].getVector3fMap ().cast<double> ();
    out_areas[t] = 0.5 * (b - a).cross (c - a).norm ();
    out_centroids[t] = (a + b + c) / 3.0;
  }
  areas = std::move (out_areas);
  centroids = std::move (out_centroids);
  return true;
}

bool
sampleSurface (const pcl::PointCloud<pcl::PointXYZ>& vertices, const std::vector<Eigen::Vector3i>& triangles,
               std::size_t count, const SurfaceDensity& density, Random& random, SurfaceSamples& out,
               std::string& error)
{
  if (count == 0) {
    error = "no samples asked of the surface";
    return false;
  }
  if (triangles.empty ()) {
    error = "the mesh has no triangles to sample";
    return false;
  }
  if (!(density.ratio >= 1.0) || !std::isfinite (density.ratio)) {
    error = "the density ratio must be a finite number of at least 1, not " + std::to_string (density.ratio);
    return false;
  }
  std::vector<double> areas;
  std::vector<Eigen::Vector3d> centroids;
  if (!triangleMeasures (vertices, triangles, areas, centroids, error))
    return false;
  const double total = std::accumulate (areas.begin (), areas.end (), 0.0);
  if (!(total > 0.0) || !std::isfinite (total)) {
    error = "the surface has no area to sample";
    return false;
  }

  SurfaceSamples samples;
  std::vector<double> weights = areas;
  if (density.uneven) {
    const std::array<double, 3> direction = random.unitVector ();
    const Eigen::Vector3d d (direction[0], direction[1], direction[2]);
    samples.direction = d.cast<float> ();
    Eigen::Vector3d centre = Eigen::Vector3d::Zero ();
    for (std::size_t t = 0; t < triangles.size (); ++t)
      centre += areas[t] * centroids[t];
    centre /= total;
    double second_moment = 0.0;
    for (std::size_t t = 0; t < triangles.size (); ++t)
      second_moment += areas[t] * (centroids[t] - centre).squaredNorm ();
    const double radius = std::sqrt (second_moment / total);
    // In logarithms, less the largest exponent: a tiny triangle far out cannot overflow exp.
    const double a = 0.5 * std::log (density.ratio);
    std::vector<double> exponents (triangles.size (), 0.0);
    double largest = -std::numeric_limits<double>::infinity ();
    for (std::size_t t = 0; t < triangles.size (); ++t)
      if (areas[t] > 0.0 && radius > 0.0) {
        exponents[t] = a * (centroids[t] - centre).dot (d) / radius;
        largest = std::max (largest, exponents[t]);
      }
    for (std::size_t t = 0; t < triangles.size (); ++t)
      if (areas[t] > 0.0 && radius > 0.0)
        weights[t] = areas[t] * std::exp (exponents[t] - largest);
  }
  // Cut after the last triangle of positive weight, which a draw rounded up to the total takes.
  std::size_t picked = weights.size ();
  while (!(weights[picked - 1] > 0.0))
    --picked;
  std::vector<double> cumulative (picked);
  std::partial_sum (weights.begin (), weights.begin () + long (picked), cumulative.begin ());

  samples.points.resize (count);
  samples.triangle.resize (count);
  samples.nearest_vertex.resize (count);
  for (std::size_t i = 0; i < count; ++i) {
    // The first triangle whose cumulative weight passes the draw: one of zero weight never does.
    const double pick = random.uniform () * cumulative.back ();
    const std::size_t t =
        std::min (std::size_t (std::upper_bound (cumulative.begin (), cumulative.end (), pick) - cumulative.begin ()),
                  picked - 1);
    double u = random.uniform (), v = random.uniform ();
    if (u + v > 1.0) {  // the other half of the parallelogram, folded onto the triangle
      u = 1.0 - u;
      v = 1.0 - v;
    }
    const Eigen::Vector3i& corners = triangles[t];
    const Eigen::Vector3d a = vertices[corners[0]].getVector3fMap ().cast<double> ();
    const Eigen::Vector3d b = vertices[corners[1]].getVector3fMap ().cast<double> ();
    const Eigen::Vector3d c = vertices[corners[2]].getVector3fMap ().cast<double> ();
    const Eigen::Vector3f point = (a + u * (b - a) + v * (c - a)).cast<float> ();
    samples.points[i].getVector3fMap () = point;
    samples.triangle[i] = int (t);
    int nearest = corners[0];
    for (int k = 1; k < 3; ++k)
      if ((vertices[corners[k]].getVector3fMap () - point).squaredNorm () <
          (vertices[nearest].getVector3fMap () - point).squaredNorm ())
        nearest = corners[k];
    samples.nearest_vertex[i] = nearest;
  }
  out = std::move (samples);
  return true;
}

}  // namespace symmatch
}  // namespace pcl
