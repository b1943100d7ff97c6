// Built into pcl_symmatch_kernels, possibly with -march=native: only raw pointers cross
// this file's boundary (see gemm.h).
#include "kernels/gemm.h"

#include <Eigen/Core>

#include <omp.h>

#ifdef SYMMATCH_OPENBLAS
#include <cblas.h>
#endif

#include <algorithm>
#include <climits>
#include <string>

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

#ifdef SYMMATCH_OPENBLAS
/** C += op(A) op(B), all column-major: C's scaling by beta is done before, as for Eigen. */
void
blasProduct (CBLAS_TRANSPOSE ta, CBLAS_TRANSPOSE tb, int m, int n, int k, float alpha, const float* a, int lda,
             const float* b, int ldb, float* c, int ldc)
{
  cblas_sgemm (CblasColMajor, ta, tb, m, n, k, alpha, a, lda, b, ldb, 1.0f, c, ldc);
}

void
blasProduct (CBLAS_TRANSPOSE ta, CBLAS_TRANSPOSE tb, int m, int n, int k, double alpha, const double* a, int lda,
             const double* b, int ldb, double* c, int ldc)
{
  cblas_dgemm (CblasColMajor, ta, tb, m, n, k, alpha, a, lda, b, ldb, 1.0, c, ldc);
}
#endif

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
  if (beta != Scalar (1)) {
    // A large destination is cleared (or scaled) by all the product's threads, which would
    // otherwise wait for one of them: a training batch's layer outputs are hundreds of MB.
    const bool shared = threads > 1 && m * n >= (Eigen::Index (1) << 18) && !omp_in_parallel ();
#pragma omp parallel for num_threads(threads) schedule(static) if (shared)
    for (Eigen::Index j = 0; j < n; ++j)
      if (beta == Scalar (0))
        c.col (j).setZero ();  // so that beta = 0 ignores whatever c held, NaN included
      else
        c.col (j) *= beta;
  }
  const Eigen::Index depth = a.transposed ? a.rows : a.cols;
  // Eigen computes a product this small coefficient by coefficient, vectorised from where the
  // destination sits in memory, so that its rounding would depend on the address; a plain
  // loop gives the same bits wherever the matrices are.
  const auto plain_product = [&] (Eigen::Index r0, Eigen::Index rows) {
    for (Eigen::Index j = 0; j < n; ++j)
      for (Eigen::Index i = 0; i < rows; ++i) {
        Scalar sum (0);
        for (Eigen::Index l = 0; l < depth; ++l)
          sum += (a.transposed ? am (l, r0 + i) : am (r0 + i, l)) * (b.transposed ? bm (j, l) : bm (l, j));
        c (r0 + i, j) += alpha * sum;
      }
  };
  const auto is_small = [&] (Eigen::Index rows) { return rows + n + depth < EIGEN_GEMM_TO_COEFFBASED_THRESHOLD; };
#ifdef SYMMATCH_OPENBLAS
  // OpenBLAS's OpenMP build takes its thread count from the caller's (set above) and runs
  // serially inside a parallel region, as the blocks of inference call it.
  // (Anything OpenBLAS would refuse, as a leading dimension below its rows, goes to Eigen.)
  const bool blas_accepts = depth > 0 && std::max ({m, n, depth, a.stride, b.stride, ldc}) <= INT_MAX &&
                            a.stride >= a.rows && b.stride >= b.rows && ldc >= m;
  if (blas_accepts && !is_small (m)) {
    blasProduct (a.transposed ? CblasTrans : CblasNoTrans, b.transposed ? CblasTrans : CblasNoTrans, int (m), int (n),
                 int (depth), alpha, a.data, int (a.stride), b.data, int (b.stride), c_data, int (ldc));
    return;
  }
#endif
  // Tall products go in blocks of rows: Eigen's parallel product packs all rows of op(A) at
  // once, and for 50k-point batches that buffer is so large that the allocator maps fresh
  // pages for it on every call. Blocks keep it small enough to be recycled.
  constexpr Eigen::Index kRowBlock = 4096;
  for (Eigen::Index r0 = 0; r0 < m; r0 += kRowBlock) {
    const Eigen::Index rows = std::min (kRowBlock, m - r0);
    auto block = c.middleRows (r0, rows);
    if (is_small (rows))
      plain_product (r0, rows);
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

const char*
gemmBackend ()
{
#ifdef SYMMATCH_OPENBLAS
  // The configuration begins with "OpenBLAS" and its version.
  static const std::string name = std::string (openblas_get_config ()) + ", kernels for " + openblas_get_corename ();
#else
  static const std::string name = "Eigen " + std::to_string (EIGEN_WORLD_VERSION) + "." +
                                  std::to_string (EIGEN_MAJOR_VERSION) + "." + std::to_string (EIGEN_MINOR_VERSION);
#endif
  return name.c_str ();
}

}  // namespace symmatch
}  // namespace pcl
