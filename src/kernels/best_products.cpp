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
  // A block of products (points x queries) of 512 KB: it stays in a core's cache while its
  // columns are reduced.
  constexpr Eigen::Index query_block = 128, point_block = 1024;
  using ConstMap = Eigen::Map<const Eigen::MatrixXf, 0, Eigen::OuterStride<>>;
  const ConstMap q (queries, m, k, Eigen::OuterStride<> (ldq)), p (points, n, k, Eigen::OuterStride<> (ldp));
  const Eigen::Index blocks = (m + query_block - 1) / query_block;
  std::fill (best, best + m, -std::numeric_limits<float>::infinity ());
#pragma omp parallel num_threads(threads > 0 ? threads : omp_get_max_threads())
  {
    Eigen::MatrixXf products;
#pragma omp for schedule(dynamic)
    for (Eigen::Index block = 0; block < blocks; ++block) {
      const Eigen::Index start = block * query_block, rows = std::min (query_block, m - start);
      for (Eigen::Index first = 0; first < n; first += point_block) {
        const Eigen::Index size = std::min (point_block, n - first);
        products.setZero (size, rows);
        products.noalias () += p.middleRows (first, size) * q.middleRows (start, rows).transpose ();
        for (Eigen::Index i = 0; i < rows; ++i) {
          const float* column = products.col (i).data ();
          float top = best[start + i];
          Eigen::Index at = -1;
          for (Eigen::Index j = 0; j < size; ++j) {
            const float score = offsets ? column[j] - offsets[first + j] : column[j];
            if (score > top) {
              top = score;
              at = j;
            }
          }
          best[start + i] = top;
          if (index && at >= 0)
            index[start + i] = int (first + at);
        }
      }
    }
  }
}

}  // namespace symmatch
}  // namespace pcl
