#include "kernels/gemm.h"
#include <pcl/symmatch/matching/nearest_rows.h>

#include <omp.h>

#include <algorithm>
#include <cassert>
#include <limits>

namespace pcl {
namespace symmatch {

namespace {

// Blocks small enough that a block of products (query x point) stays in cache-sized memory.
constexpr Eigen::Index query_block = 512;
constexpr Eigen::Index point_block = 4096;

}  // namespace

void
nearestRows (const Eigen::MatrixXf& queries, const Eigen::MatrixXf& points, std::vector<int>& nearest, int threads)
{
  assert (queries.cols () == points.cols () && points.rows () > 0);
  const Eigen::Index m = queries.rows (), n = points.rows ();
  nearest.assign (static_cast<std::size_t> (m), 0);
  const Eigen::VectorXf point_norms = points.rowwise ().squaredNorm ();
  const Eigen::Index blocks = (m + query_block - 1) / query_block;
  const int thread_count = threads > 0 ? threads : omp_get_max_threads ();
#pragma omp parallel num_threads(thread_count)
  {
    Eigen::MatrixXf products;
#pragma omp for schedule(dynamic)
    for (Eigen::Index block = 0; block < blocks; ++block) {
      const Eigen::Index start = block * query_block, rows = std::min (query_block, m - start);
      std::vector<float> best (static_cast<std::size_t> (rows), std::numeric_limits<float>::infinity ());
      for (Eigen::Index first = 0; first < n; first += point_block) {
        const Eigen::Index cols = std::min (point_block, n - first);
        products.resize (rows, cols);
        multiply (queries.middleRows (start, rows), points.middleRows (first, cols).transpose (), products);
        for (Eigen::Index j = 0; j < cols; ++j) {
          const float norm = point_norms[first + j];
          for (Eigen::Index i = 0; i < rows; ++i) {
            const float score = norm - 2.0f * products (i, j);
            if (score < best[i]) {
              best[i] = score;
              nearest[start + i] = static_cast<int> (first + j);
            }
          }
        }
      }
    }
  }
}

}  // namespace symmatch
}  // namespace pcl
