// Evaluation costs on a mesh of the benchmarks' size: geodesic distances, Laplace-Beltrami
// bases and ZoomOut.
//
//   build/bench/bench_eval --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include "common/random.h"
#include <pcl/symmatch/geometry/geodesic_distance.h>
#include <pcl/symmatch/geometry/laplace_beltrami.h>
#include <pcl/symmatch/matching/zoomout.h>

#include <benchmark/benchmark.h>

#include <cmath>

using namespace pcl::symmatch;

namespace {

// A latitude-longitude sphere of 2 + 50 x 100 = 5002 vertices, about a FAUST-R shape's count.
void
sphere (pcl::PointCloud<pcl::PointXYZ>& vertices, std::vector<Eigen::Vector3i>& triangles)
{
  const int rings = 50, segments = 100;
  vertices.clear ();
  triangles.clear ();
  vertices.push_back (pcl::PointXYZ (0, 0, 1));
  for (int r = 1; r <= rings; ++r) {
    const double theta = M_PI * r / (rings + 1);
    for (int s = 0; s < segments; ++s) {
      const double phi = 2 * M_PI * s / segments;
      vertices.push_back (pcl::PointXYZ (float (std::sin (theta) * std::cos (phi)),
                                         float (std::sin (theta) * std::sin (phi)), float (std::cos (theta))));
    }
  }
  vertices.push_back (pcl::PointXYZ (0, 0, -1));
  const auto at = [&] (int r, int s) { return 1 + (r - 1) * segments + (s % segments); };
  const int south = int (vertices.size ()) - 1;
  for (int s = 0; s < segments; ++s) {
    triangles.emplace_back (0, at (1, s), at (1, s + 1));
    triangles.emplace_back (south, at (rings, s + 1), at (rings, s));
    for (int r = 1; r < rings; ++r) {
      triangles.emplace_back (at (r, s), at (r + 1, s), at (r + 1, s + 1));
      triangles.emplace_back (at (r, s), at (r + 1, s + 1), at (r, s + 1));
    }
  }
}

void
BM_GeodesicSetup (benchmark::State& state)
{
  pcl::PointCloud<pcl::PointXYZ> vertices;
  std::vector<Eigen::Vector3i> triangles;
  sphere (vertices, triangles);
  for (auto _ : state) {
    const GeodesicDistance geodesic (vertices, triangles);
    benchmark::DoNotOptimize (geodesic.getArea ());
  }
}

void
BM_GeodesicAllSources (benchmark::State& state)
{
  pcl::PointCloud<pcl::PointXYZ> vertices;
  std::vector<Eigen::Vector3i> triangles;
  sphere (vertices, triangles);
  const GeodesicDistance geodesic (vertices, triangles);
  std::vector<int> sources (vertices.size ());
  for (std::size_t i = 0; i < sources.size (); ++i)
    sources[i] = int (i);
  Eigen::MatrixXf distances;
  for (auto _ : state)
    if (!geodesic.compute (sources, distances))
      state.SkipWithError ("geodesic distances failed");
  state.counters["vertices"] = double (vertices.size ());
}

// The first 100 eigenpairs, of the mesh Laplacian (argument 1) or of the point-cloud
// Laplacian of the vertices alone (argument 0).
void
BM_Basis100 (benchmark::State& state)
{
  pcl::PointCloud<pcl::PointXYZ> vertices;
  std::vector<Eigen::Vector3i> triangles;
  sphere (vertices, triangles);
  if (state.range (0) == 0)
    triangles.clear ();
  LaplacianBasis basis;
  std::string error;
  for (auto _ : state)
    if (!computeShapeBasis (vertices, triangles, 100, basis, error))
      state.SkipWithError (error.c_str ());
}

// The default schedule, 20 to 100 in steps of 5, from a map half right, half random.
void
BM_ZoomOut (benchmark::State& state)
{
  pcl::PointCloud<pcl::PointXYZ> vertices;
  std::vector<Eigen::Vector3i> triangles;
  sphere (vertices, triangles);
  LaplacianBasis basis;
  std::string error;
  if (!computeShapeBasis (vertices, triangles, 100, basis, error))
    state.SkipWithError (error.c_str ());
  const int n = int (vertices.size ());
  std::vector<int> start (n);
  Random random (2);
  for (int i = 0; i < n; ++i)
    start[i] = random.uniform () < 0.5 ? i : int (random.uniformIndex (n));
  ZoomOutOptions options;
  options.threads = int (state.range (0));
  for (auto _ : state) {
    std::vector<int> map = start;
    if (!zoomOut (basis, basis, options, map, error))
      state.SkipWithError (error.c_str ());
  }
  state.counters["threads"] = double (options.threads);
}

}  // namespace

BENCHMARK (BM_Basis100)->Arg (1)->Arg (0)->Unit (benchmark::kMillisecond)->UseRealTime ();
BENCHMARK (BM_ZoomOut)->Arg (1)->Arg (2)->Unit (benchmark::kMillisecond)->UseRealTime ();
BENCHMARK (BM_GeodesicSetup)->Unit (benchmark::kMillisecond)->UseRealTime ();
BENCHMARK (BM_GeodesicAllSources)->Unit (benchmark::kMillisecond)->UseRealTime ();
BENCHMARK_MAIN ();
