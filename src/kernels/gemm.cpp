// Built into pcl_symmatch_kernels, possibly with -march=native: only raw pointers cross
// this file's boundary (see gemm.h).
#include <pcl/symmatch/gemm.h>

#include <Eigen/Core>

namespace pcl {
namespace symmatch {

namespace {

template <typename Scalar>
void
gemmImpl (Eigen::Index m, Eigen::Index n, Scalar alpha, const GemmOperand<Scalar>& a, const GemmOperand<Scalar>& b,
          Scalar beta, Scalar* c_data, Eigen::Index ldc, int threads)
{
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using ConstMap = Eigen::Map<const Matrix, 0, Eigen::OuterStride<>>;
  Eigen::setNbThreads (threads < 1 ? 1 : threads);
  const ConstMap am (a.data, a.rows, a.cols, Eigen::OuterStride<> (a.stride));
  const ConstMap bm (b.data, b.rows, b.cols, Eigen::OuterStride<> (b.stride));
  Eigen::Map<Matrix, 0, Eigen::OuterStride<>> c (c_data, m, n, Eigen::OuterStride<> (ldc));
  if (m == 0 || n == 0)
    return;
  if (beta == Scalar (0))
    c.setZero ();  // so that beta = 0 ignores whatever c held, NaN included
  else if (beta != Scalar (1))
    c *= beta;
  if (!a.transposed && !b.transposed)
    c.noalias () += alpha * am * bm;
  else if (a.transposed && !b.transposed)
    c.noalias () += alpha * am.transpose () * bm;
  else if (!a.transposed && b.transposed)
    c.noalias () += alpha * am * bm.transpose ();
  else
    c.noalias () += alpha * am.transpose () * bm.transpose ();
}

}  // namespace

void
gemm (Eigen::Index m, Eigen::Index n, float alpha, const GemmOperand<float>& a, const GemmOperand<float>& b,
      float beta, float* c, Eigen::Index ldc, int threads)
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
