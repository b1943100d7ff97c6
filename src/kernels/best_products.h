#pragma once

#include "kernels/kernel_api.h"

#include <Eigen/Core>

#include <cassert>
#include <vector>

namespace pcl {
namespace symmatch {

/** \brief For each of the m rows q_i of queries, the largest q_i . p_j - offsets[j] over the n
 * rows p_j of points (offsets null: 0), into best[i], and when index is not null the lowest j
 * that gives it, into index[i]. queries (m x k) and points (n x k) are column-major with
 * leading dimensions ldq and ldp, n >= 1, all entries finite.
 *
 * Both nearest-row searches of the library are this: the nearest neighbour in Euclidean
 * distance maximises q . p - |p|^2 / 2 (nearestRows), the nearest of unit rows q . p
 * (EmbeddingModel's frame scores). Blocks of queries are spread over threads (0: all cores);
 * each block's products with a block of points are one matrix product, small enough to stay
 * in cache and laid out so that the reduction runs along contiguous memory. The products are
 * those of the two searches before they shared this function, bit for bit.
 */
PCL_SYMMATCH_KERNEL_API void
bestProducts (const float* queries, Eigen::Index m, Eigen::Index ldq, const float* points, Eigen::Index n,
              Eigen::Index ldp, Eigen::Index k, const float* offsets, float* best, int* index, int threads);

/** \brief bestProducts for column-major Eigen objects with direct access (matrices, their
 * blocks of rows, Refs); best is resized to the queries' rows, and so is index when given.
 */
template <typename DerivedQ, typename DerivedP>
void
bestProducts (const Eigen::MatrixBase<DerivedQ>& queries, const Eigen::MatrixBase<DerivedP>& points,
              const float* offsets, Eigen::VectorXf& best, std::vector<int>* index, int threads)
{
  static_assert (!DerivedQ::IsRowMajor && !DerivedP::IsRowMajor, "column-major operands");
  assert (queries.cols () == points.cols () && queries.innerStride () == 1 && points.innerStride () == 1);
  best.resize (queries.rows ());
  if (index)
    index->assign (std::size_t (queries.rows ()), 0);
  bestProducts (queries.derived ().data (), queries.rows (), queries.outerStride (), points.derived ().data (),
                points.rows (), points.outerStride (), queries.cols (), offsets, best.data (),
                index ? index->data () : nullptr, threads);
}

}  // namespace symmatch
}  // namespace pcl
