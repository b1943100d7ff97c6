#pragma once

#include <pcl/symmatch/eigen_abi.h>

#include <pcl/memory.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace pcl {
namespace symmatch {

/** \brief Area-normalised geodesic errors of maps into one shape, the measure of the
 * benchmarks: the geodesic distance on the target between predicted and true vertex,
 * divided by sqrt (target area).
 *
 * The distances from every vertex that ground truth names (the "sources") to all vertices
 * are computed once, by GeodesicDistance, so that any number of maps into the shape are
 * then measured by lookups. computeCached keeps them in a file per shape: a 5000-vertex
 * FAUST-R shape takes 100 MB, a 12500-vertex SCAPE shape 625 MB.
 * \ingroup symmatch
 */
class GeodesicError
{
public:
  using Ptr = shared_ptr<GeodesicError>;
  using ConstPtr = shared_ptr<const GeodesicError>;

  /** \brief The distances from each distinct vertex of truth_vertices on the mesh. */
  bool
  compute (const pcl::PointCloud<pcl::PointXYZ>& vertices, const std::vector<Eigen::Vector3i>& triangles,
           const std::vector<int>& truth_vertices, std::string& error);

  /** \brief As compute, reading the distances from cache_path when it holds them for this
   * very mesh and these sources (a checksum of both is stored with them), else computing
   * them and writing the file atomically. A stale, truncated or corrupt file is replaced.
   */
  bool
  computeCached (const pcl::PointCloud<pcl::PointXYZ>& vertices, const std::vector<Eigen::Vector3i>& triangles,
                 const std::vector<int>& truth_vertices, const std::string& cache_path, std::string& error);

  /** \brief errors[i]: the distance from truth[i] to predicted[i] over sqrt (area). Every
   * truth vertex must be a source and every predicted vertex a vertex of the mesh.
   */
  bool
  evaluate (const std::vector<int>& predicted, const std::vector<int>& truth, std::vector<float>& errors,
            std::string& error) const;

  /** \brief The target's surface area. */
  double
  getArea () const
  {
    return area_;
  }

  /** \brief True when the cached file was read rather than computed by the last call. */
  bool
  wasLoaded () const
  {
    return loaded_;
  }

private:
  /** \brief The checksum that ties a cache file to its mesh and sources. */
  static std::uint32_t
  meshKey (const pcl::PointCloud<pcl::PointXYZ>& vertices, const std::vector<Eigen::Vector3i>& triangles,
           const std::vector<int>& sources);

  bool
  load (const std::string& path, std::uint32_t key, std::size_t vertex_count, const std::vector<int>& sources);

  bool
  save (const std::string& path, std::uint32_t key, std::string& error) const;

  std::vector<int> sources_;
  std::vector<int> source_row_;  // row of distances_ for each vertex, -1 for none
  Eigen::MatrixXf distances_;    // sources x vertices
  double area_ = 0.0;
  bool loaded_ = false;
};

}  // namespace symmatch
}  // namespace pcl
