#pragma once

#include "kernels/gemm.h"
#include <pcl/symmatch/nn/soft_map.h>

namespace pcl {
namespace symmatch {

template <typename Scalar>
void
softMap (const MatrixT<Scalar>& phi_x, const MatrixT<Scalar>& phi_y, Scalar tau, RowMatrixT<Scalar>& s, int threads)
{
  s.resize (phi_x.rows (), phi_y.rows ());
  multiply (phi_x, phi_y.transpose (), s, Scalar (1) / tau, Scalar (0), threads);
  const Eigen::Index rows = s.rows ();
#pragma omp parallel for num_threads(threads) schedule(static)
  for (Eigen::Index i = 0; i < rows; ++i) {
    auto row = s.row (i).array ();
    row = (row - row.maxCoeff ()).exp ();
    row /= row.sum ();
  }
}

template <typename Scalar>
void
softMapBackward (const MatrixT<Scalar>& phi_x, const MatrixT<Scalar>& phi_y, const RowMatrixT<Scalar>& s, Scalar tau,
                 RowMatrixT<Scalar>& ds, MatrixT<Scalar>& d_phi_x, MatrixT<Scalar>& d_phi_y, int threads)
{
  const Eigen::Index rows = s.rows ();
  // Softmax Jacobian per row: dlogit = S * (dS - <dS, S>), then the 1/tau of the logits.
#pragma omp parallel for num_threads(threads) schedule(static)
  for (Eigen::Index i = 0; i < rows; ++i) {
    const Scalar dot = (ds.row (i).array () * s.row (i).array ()).sum ();
    ds.row (i).array () = (s.row (i).array () * (ds.row (i).array () - dot)) / tau;
  }
  multiply (ds, phi_y, d_phi_x, Scalar (1), Scalar (1), threads);
  multiply (ds.transpose (), phi_x, d_phi_y, Scalar (1), Scalar (1), threads);
}

}  // namespace symmatch
}  // namespace pcl
