#pragma once

#include "kernels/kernel_api.h"

#include <Eigen/Core>

#include <cassert>

namespace pcl {
namespace symmatch {

/** \brief One operand of gemm: a column-major matrix (rows x cols, leading dimension stride),
 * used transposed when transposed is set. A row-major matrix is its transpose stored
 * column-major.
 */
template <typename Scalar>
struct GemmOperand
{
  const Scalar* data;
  Eigen::Index rows, cols, stride;
  bool transposed;
};

/** \brief C = alpha op(A) op(B) + beta C, C column-major (m x n, leading dimension ldc).
 *
 * The products live in a separate library (pcl_symmatch_kernels) built for the build
 * machine's CPU: AVX-512 makes Eigen switch to 64-byte aligned allocation, which must not
 * meet the 16-byte allocation of libpcl and of its users, so that code sees raw pointers
 * only and keeps its own Eigen to itself.
 */
PCL_SYMMATCH_KERNEL_API void
gemm (Eigen::Index m, Eigen::Index n, float alpha, const GemmOperand<float>& a, const GemmOperand<float>& b, float beta,
      float* c, Eigen::Index ldc, int threads);
PCL_SYMMATCH_KERNEL_API void
gemm (Eigen::Index m, Eigen::Index n, double alpha, const GemmOperand<double>& a, const GemmOperand<double>& b,
      double beta, double* c, Eigen::Index ldc, int threads);

/** \brief Who computes the products, for reports: "Eigen x.y.z", or OpenBLAS's version, build and
 * kernels when the build chose it (SYMMATCH_BLAS=OpenBLAS).
 */
PCL_SYMMATCH_KERNEL_API const char*
gemmBackend ();

namespace detail {

template <typename Derived>
GemmOperand<typename Derived::Scalar>
gemmOperand (const Eigen::MatrixBase<Derived>& x, bool transpose)
{
  assert (x.innerStride () == 1);
  // A row-major matrix is the transpose of the same memory read column-major.
  if (Derived::IsRowMajor)
    return {x.derived ().data (), x.cols (), x.rows (), x.outerStride (), !transpose};
  return {x.derived ().data (), x.rows (), x.cols (), x.outerStride (), transpose};
}

}  // namespace detail

/** \brief c = alpha a b + beta c for Eigen objects with direct access (matrices, maps, blocks,
 * transposes of those); c must already have the product's size.
 */
template <typename DerivedA, typename DerivedB, typename DerivedC>
void
multiply (const Eigen::MatrixBase<DerivedA>& a, const Eigen::MatrixBase<DerivedB>& b,
          const Eigen::MatrixBase<DerivedC>& c_out, typename DerivedC::Scalar alpha = 1,
          typename DerivedC::Scalar beta = 0, int threads = 1)
{
  // Eigen's idiom for writing into an expression passed as a temporary (a block).
  auto& c = const_cast<Eigen::MatrixBase<DerivedC>&> (c_out);
  assert (a.cols () == b.rows () && c.rows () == a.rows () && c.cols () == b.cols ());
  if (DerivedC::IsRowMajor)  // C^T = B^T A^T, column-major
    gemm (c.cols (), c.rows (), alpha, detail::gemmOperand (b, true), detail::gemmOperand (a, true), beta,
          c.derived ().data (), c.outerStride (), threads);
  else
    gemm (c.rows (), c.cols (), alpha, detail::gemmOperand (a, false), detail::gemmOperand (b, false), beta,
          c.derived ().data (), c.outerStride (), threads);
}

}  // namespace symmatch
}  // namespace pcl
