#pragma once

#include <pcl/symmatch/eigen_abi.h>

#include <vector>

namespace pcl {
namespace symmatch {

/** \brief For each row of queries, the index of the nearest row of points (exact Euclidean
 * search, ties to the lowest index).
 *
 * The squared distances come from one matrix product per block, |p|^2 - 2 q.p, so the
 * search costs about 2 m n d flops and runs at matrix-product speed: in the dimensions of
 * descriptors and spectral embeddings (20-350) this beats a k-d tree, which degrades to a
 * scan there. Both matrices must have the same number of columns and finite entries;
 * points must not be empty. Blocks of queries are spread over threads (0: all cores).
 */
void
nearestRows (const Eigen::MatrixXf& queries, const Eigen::MatrixXf& points, std::vector<int>& nearest, int threads = 1);

}  // namespace symmatch
}  // namespace pcl
