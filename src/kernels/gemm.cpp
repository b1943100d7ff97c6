// Built into pcl_symmatch_kernels, possibly with -march=native: only raw pointers cross
// this file's boundary (see gemm.h).
#include "kernels/gemm.h"

#include <Eigen/Core>

#include <omp.h>

#include <algorithm>

namespace pcl {
namespace symmatch {

namespace {

/** Sets the calling thread's OpenMP thread count for one scope. Eigen's own count
 * (Eigen::setNbThreads) is one global shared by every thread, so concurrent callers asking
 * for different counts would race on it and run (and block) their products with each
 * other's; left unset, Eigen reads OpenMP's count, which is the calling thread's own.
 */
class ThreadCountScope
{
public:
  explicit ThreadCountScope (int threads) : saved_ (omp_get_max_threads ())
  {
    omp_set_num_threads (threads < 1 ? 1 : threads);
  }
  ~ThreadCountScope () { omp_set_num_threads (saved_); }
  ThreadCountScope (const ThreadCountScope&) = delete;
  ThreadCountScope&
  operator= (const ThreadCountScope&) = delete;

private:
  int saved_;
};

template <typename Scalar>
void
gemmImpl (Eigen::Index m, Eigen::Index n, Scalar alpha, const GemmOperand<Scalar>& a, const GemmOperand<Scalar>& b,
          Scalar beta, Scalar* c_data, Eigen::Index ldc, int threads)
{
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using ConstMap = Eigen::Map<const Matrix, 0, Eigen::OuterStride<>>;
  const ThreadCountScope thread_count (threads);
  const ConstMap am (a.data, a.rows, a.cols, Eigen::OuterStride<> (a.stride));
  const ConstMap bm (b.data, b.rows, b.cols, Eigen::OuterStride<> (b.stride));
  Eigen::Map<Matrix, 0, Eigen::OuterStride<>> c (c_data, m, n, Eigen::OuterStride<> (ldc));
  if (m == 0 || n == 0)
    return;
  if (beta == Scalar (0))
    c.setZero ();  // so that beta = 0 ignores whatever c held, NaN included
  else if (beta != Scalar (1))
    c *= beta;
  // Tall products go in blocks of rows: Eigen's parallel product packs all rows of op(A) at
  // once, and for 50k-point batches that buffer is so large that the allocator maps fresh
  // pages for it on every call. Blocks keep it small enough to be recycled.
  constexpr Eigen::Index kRowBlock = 4096;
  const Eigen::Index depth = a.transposed ? a.rows : a.cols;
  for (Eigen::Index r0 = 0; r0 < m; r0 += kRowBlock) {
    const Eigen::Index rows = std::min (kRowBlock, m - r0);
    auto block = c.middleRows (r0, rows);
    if (rows + n + depth < EIGEN_GEMM_TO_COEFFBASED_THRESHOLD) {
      // Eigen computes a product this small coefficient by coefficient, vectorised from where
      // the destination sits in memory, so that its rounding would depend on the address; a
      // plain loop gives the same bits wherever the matrices are.
      for (Eigen::Index j = 0; j < n; ++j)
        for (Eigen::Index i = 0; i < rows; ++i) {
          Scalar sum (0);
          for (Eigen::Index l = 0; l < depth; ++l)
            sum += (a.transposed ? am (l, r0 + i) : am (r0 + i, l)) * (b.transposed ? bm (j, l) : bm (l, j));
          block (i, j) += alpha * sum;
        }
    }
    else if (!a.transposed && !b.transposed)
      block.noalias () += alpha * am.middleRows (r0, rows) * bm;
    else if (a.transposed && !b.transposed)
      block.noalias () += alpha * am.middleCols (r0, rows).transpose () * bm;
    else if (!a.transposed && b.transposed)
      block.noalias () += alpha * am.middleRows (r0, rows) * bm.transpose ();
    else
      block.noalias () += alpha * am.middleCols (r0, rows).transpose () * bm.transpose ();
  }
}

}  // namespace

void
gemm (Eigen::Index m, Eigen::Index n, float alpha, const GemmOperand<float>& a, const GemmOperand<float>& b, float beta,
      float* c, Eigen::Index ldc, int threads)
{
  gemmImpl (m, n, alpha, a, b, beta, c, ldc, threads);
}

void
gemm (Eigen::Index m, Eigen::Index n, double alpha, const GemmOperand<double>& a, const GemmOperand<double>& b,
      double beta, double* c, Eigen::Index ldc, int threads)
{
  gemmImpl (m, n, alpha, a, b, beta, c, ldc, threads);
}

}  // namespace symmatch
}  // namespace pcl
