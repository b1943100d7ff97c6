// Evaluation costs: geodesic distances on a mesh of the benchmarks' size.
//
//   build/bench/bench_eval --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <pcl/symmatch/geodesic_distance.h>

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

}  // namespace

BENCHMARK (BM_GeodesicSetup)->Unit (benchmark::kMillisecond)->UseRealTime ();
BENCHMARK (BM_GeodesicAllSources)->Unit (benchmark::kMillisecond)->UseRealTime ();
BENCHMARK_MAIN ();
