#include <pcl/symmatch/geometry/geodesic_distance.h>

#include "support/test_meshes.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

using namespace pcl::symmatch;
using namespace pcl::symmatch::test;

namespace {

/** \brief The mean of |computed - exact| / exact over the vertices of each row but its
 * source.
 */
template <typename Exact>
double
meanRelativeError (const Cloud& cloud, const std::vector<int>& sources, const Eigen::MatrixXf& distances, Exact exact)
{
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t s = 0; s < sources.size (); ++s)
    for (int v = 0; v < static_cast<int> (cloud.size ()); ++v) {
      if (v == sources[s])
        continue;
      const double truth = exact (cloud[sources[s]], cloud[v]);
      sum += std::abs (distances (static_cast<Eigen::Index> (s), v) - truth) / truth;
      ++count;
    }
  return sum / static_cast<double> (count);
}

double
greatCircle (const pcl::PointXYZ& a, const pcl::PointXYZ& b)
{
  const Eigen::Vector3d p = a.getVector3fMap ().cast<double> ().normalized ();
  const Eigen::Vector3d q = b.getVector3fMap ().cast<double> ().normalized ();
  return std::atan2 (p.cross (q).norm (), p.dot (q));  // acos, accurate near 0 and pi too
}

double
euclidean (const pcl::PointXYZ& a, const pcl::PointXYZ& b)
{
  return (a.getVector3fMap () - b.getVector3fMap ()).cast<double> ().norm ();
}

}  // namespace

TEST (GeodesicDistance, IcosphereMatchesGreatCircleDistances)
{
  Cloud cloud;
  Triangles triangles;
  icosphere (5, cloud, triangles);
  ASSERT_EQ (10242u, cloud.size ());
  const GeodesicDistance geodesic (cloud, triangles);
  ASSERT_TRUE (geodesic.isValid ()) << geodesic.getError ();
  // The inscribed polyhedron's area is just below the sphere's.
  EXPECT_NEAR (4.0 * M_PI, geodesic.getArea (), 0.01);
  // Original icosahedron vertices (valence 5) and new ones (valence 6).
  const std::vector<int> sources = {0, 3, 5000, 10241};
  Eigen::MatrixXf distances;
  ASSERT_TRUE (geodesic.compute (sources, distances));
  ASSERT_EQ (4, distances.rows ());
  ASSERT_EQ (10242, distances.cols ());
  for (std::size_t s = 0; s < sources.size (); ++s)
    EXPECT_EQ (0.0f, distances (static_cast<Eigen::Index> (s), sources[s]));
  const double error = meanRelativeError (cloud, sources, distances, greatCircle);
  // Measured: 0.74 %, from the plain heat method with t = (mean edge length)^2.
  std::cout << "icosphere 10242: mean relative error " << 100.0 * error << " %\n";
  EXPECT_LE (error, 0.02);
}

TEST (GeodesicDistance, FlatGridMatchesEuclideanDistances)
{
  Cloud cloud;
  Triangles triangles;
  flatGrid (60, cloud, triangles);
  const GeodesicDistance geodesic (cloud, triangles);
  ASSERT_TRUE (geodesic.isValid ()) << geodesic.getError ();
  EXPECT_NEAR (1.0, geodesic.getArea (), 1e-6);
  // The centre, a corner and a point on an edge.
  const std::vector<int> sources = {30 * 61 + 30, 0, 10 * 61 + 60};
  Eigen::MatrixXf distances;
  ASSERT_TRUE (geodesic.compute (sources, distances));
  const double error = meanRelativeError (cloud, sources, distances, euclidean);
  // Measured: 0.94 % (the same t; the boundary gets the natural, Neumann, condition).
  std::cout << "flat grid 3721: mean relative error " << 100.0 * error << " %\n";
  EXPECT_LE (error, 0.02);
}

TEST (GeodesicDistance, AllSourcesOnAnIcosphereAreSymmetricAndTimed)
{
  Cloud cloud;
  Triangles triangles;
  icosphere (4, cloud, triangles);
  const auto start = std::chrono::steady_clock::now ();
  const GeodesicDistance geodesic (cloud, triangles);
  ASSERT_TRUE (geodesic.isValid ()) << geodesic.getError ();
  const auto built = std::chrono::steady_clock::now ();
  std::vector<int> sources (cloud.size ());
  std::iota (sources.begin (), sources.end (), 0);
  Eigen::MatrixXf distances;
  ASSERT_TRUE (geodesic.compute (sources, distances));
  const auto done = std::chrono::steady_clock::now ();
  // Measured on 2 cores (Release): setup 0.011 s, distances 0.62 s (0.24 ms a source).
  std::cout << "icosphere 2562, all sources: setup " << std::chrono::duration<double> (built - start).count ()
            << " s, distances " << std::chrono::duration<double> (done - built).count () << " s\n";
  ASSERT_EQ (distances.rows (), distances.cols ());
  // The heat method is not exactly symmetric, but close to it.
  const double asymmetry = (distances - distances.transpose ()).cwiseAbs ().mean ();
  EXPECT_LT (asymmetry, 0.01 * distances.mean ());
  EXPECT_TRUE (distances.allFinite ());
  EXPECT_GE (distances.minCoeff (), -1e-3f);
}

TEST (GeodesicDistance, SeparateComponentsAreAtInfinity)
{
  Cloud cloud;
  Triangles triangles;
  flatGrid (4, cloud, triangles);
  const std::size_t first = cloud.size ();
  Cloud second;
  Triangles second_triangles;
  flatGrid (4, second, second_triangles);
  for (const pcl::PointXYZ& point : second)
    cloud.push_back (pcl::PointXYZ (point.x + 5.0f, point.y, point.z));
  for (const Eigen::Vector3i& t : second_triangles)
    triangles.push_back (t + Eigen::Vector3i::Constant (static_cast<int> (first)));
  const GeodesicDistance geodesic (cloud, triangles);
  ASSERT_TRUE (geodesic.isValid ()) << geodesic.getError ();
  EXPECT_NEAR (2.0, geodesic.getArea (), 1e-6);
  Eigen::MatrixXf distances;
  ASSERT_TRUE (geodesic.compute ({0}, distances));
  EXPECT_NEAR (std::sqrt (2.0f), distances (0, 24), 0.1f);
  EXPECT_TRUE (std::isinf (distances (0, static_cast<Eigen::Index> (first))));
}

TEST (GeodesicDistance, BadMeshesAndSourcesAreRefused)
{
  Cloud cloud;
  Triangles triangles;
  flatGrid (2, cloud, triangles);
  auto refusal = [] (const Cloud& vertices, const Triangles& faces) {
    const GeodesicDistance geodesic (vertices, faces);
    EXPECT_FALSE (geodesic.isValid ());
    Eigen::MatrixXf distances (1, 1);
    EXPECT_FALSE (geodesic.compute ({0}, distances));
    EXPECT_EQ (1, distances.size ());
    return geodesic.getError ();
  };
  EXPECT_EQ ("no vertices", refusal (Cloud (), triangles));
  EXPECT_EQ ("no triangles", refusal (cloud, {}));
  Triangles bad = triangles;
  bad[1] = {0, 1, 9};
  EXPECT_NE (std::string::npos, refusal (cloud, bad).find ("out of range"));
  bad[1] = {0, -1, 2};
  EXPECT_NE (std::string::npos, refusal (cloud, bad).find ("out of range"));
  bad[1] = {0, 1, 1};
  EXPECT_NE (std::string::npos, refusal (cloud, bad).find ("repeats a vertex"));
  bad[1] = {0, 1, 2};  // collinear: the bottom row
  EXPECT_NE (std::string::npos, refusal (cloud, bad).find ("zero area"));
  Cloud nan_cloud = cloud;
  nan_cloud[4].y = std::numeric_limits<float>::quiet_NaN ();
  EXPECT_NE (std::string::npos, refusal (nan_cloud, triangles).find ("vertex 4 has a non-finite"));
  Cloud extra = cloud;
  extra.push_back (pcl::PointXYZ (3.0f, 3.0f, 0.0f));
  EXPECT_NE (std::string::npos, refusal (extra, triangles).find ("vertex 9 is in no triangle"));

  const GeodesicDistance geodesic (cloud, triangles);
  ASSERT_TRUE (geodesic.isValid ());
  EXPECT_TRUE (geodesic.getError ().empty ());
  Eigen::MatrixXf distances (1, 1);
  EXPECT_FALSE (geodesic.compute ({0, 9}, distances));
  EXPECT_FALSE (geodesic.compute ({-1}, distances));
  EXPECT_EQ (1, distances.size ());
  EXPECT_TRUE (geodesic.compute ({}, distances));
  EXPECT_EQ (0, distances.rows ());
}
