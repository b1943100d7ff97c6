#pragma once

#include "kernels/gemm.h"
#include "kernels/softmax_rows.h"
#include <pcl/symmatch/nn/soft_map.h>

namespace pcl {
namespace symmatch {

template <typename Scalar>
void
softMap (const MatrixT<Scalar>& phi_x, const MatrixT<Scalar>& phi_y, Scalar tau, RowMatrixT<Scalar>& s, int threads)
{
  s.resize (phi_x.rows (), phi_y.rows ());
  multiply (phi_x, phi_y.transpose (), s, Scalar (1) / tau, Scalar (0), threads);
  softmaxRows (s.data (), s.rows (), s.cols (), s.outerStride (), threads);
}

template <typename Scalar>
void
softMapBackward (const MatrixT<Scalar>& phi_x, const MatrixT<Scalar>& phi_y, const RowMatrixT<Scalar>& s, Scalar tau,
                 RowMatrixT<Scalar>& ds, MatrixT<Scalar>& d_phi_x, MatrixT<Scalar>& d_phi_y, int threads)
{
  // The softmax Jacobian per row, then the 1/tau of the logits.
  softmaxRowsBackward (s.data (), ds.data (), s.rows (), s.cols (), s.outerStride (), Scalar (1) / tau, threads);
  multiply (ds, phi_y, d_phi_x, Scalar (1), Scalar (1), threads);
  multiply (ds.transpose (), phi_x, d_phi_y, Scalar (1), Scalar (1), threads);
}

}  // namespace symmatch
}  // namespace pcl
