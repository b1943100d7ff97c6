// Built into pcl_symmatch_kernels, possibly with -march=native: only raw pointers cross
// this file's boundary (see gemm.h).
#include "kernels/best_products.h"

#include <omp.h>

#include <algorithm>
#include <limits>

namespace pcl {
namespace symmatch {

void
bestProducts (const float* queries, Eigen::Index m, Eigen::Index ldq, const float* points, Eigen::Index n,
              Eigen::Index ldp, Eigen::Index k, const float* offsets, float* best, int* index, int threads)
{
  using ConstMap = Eigen::Map<const Eigen::MatrixXf, 0, Eigen::OuterStride<>>;
  const ConstMap q (queries, m, k, Eigen::OuterStride<> (ldq)), p (points, n, k, Eigen::OuterStride<> (ldp));
  std::fill (best, best + m, -std::numeric_limits<float>::infinity ());
  // The reduction runs along contiguous memory either way, so that it vectorises: with an
  // index, a block's products are queries x points and each point's column updates the
  // block's bests and indices; without one, points x queries and each query's column is one
  // maximum. Each block of products stays within a core's cache.
  const Eigen::Index query_block = index ? 512 : 128, point_block = index ? 4096 : 1024;
  const Eigen::Index blocks = (m + query_block - 1) / query_block;
#pragma omp parallel num_threads(threads > 0 ? threads : omp_get_max_threads())
  {
    // Each block's product on its own thread: Eigen reads the thread count of the calling
    // task, and would otherwise split every small product over a nested team.
    omp_set_num_threads (1);
    Eigen::MatrixXf products;
#pragma omp for schedule(dynamic)
    for (Eigen::Index block = 0; block < blocks; ++block) {
      const Eigen::Index start = block * query_block, rows = std::min (query_block, m - start);
      float* top = best + start;
      for (Eigen::Index first = 0; first < n; first += point_block) {
        const Eigen::Index size = std::min (point_block, n - first);
        if (index) {
          products.setZero (rows, size);
          products.noalias () += q.middleRows (start, rows) * p.middleRows (first, size).transpose ();
          int* at = index + start;
          for (Eigen::Index j = 0; j < size; ++j) {
            const float* column = products.col (j).data ();
            const float offset = offsets ? offsets[first + j] : 0.0f;
            for (Eigen::Index i = 0; i < rows; ++i) {
              const float score = column[i] - offset;
              if (score > top[i]) {
                top[i] = score;
                at[i] = int (first + j);
              }
            }
          }
        }
        else {
          products.setZero (size, rows);
          products.noalias () += p.middleRows (first, size) * q.middleRows (start, rows).transpose ();
          if (offsets)
            products.colwise () -= Eigen::Map<const Eigen::VectorXf> (offsets + first, size);
          Eigen::Map<Eigen::VectorXf> (top, rows) =
              Eigen::Map<Eigen::VectorXf> (top, rows).cwiseMax (products.colwise ().maxCoeff ().transpose ());
        }
      }
    }
  }
}

}  // namespace symmatch
}  // namespace pcl
