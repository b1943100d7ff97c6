#pragma once

#include <pcl/symmatch/nn/layers.h>

namespace pcl {
namespace symmatch {

/** \brief The soft map between two embeddings: S[i, j] = softmax_j (<phi_x[i], phi_y[j]> / tau),
 * each row a probability distribution over the points of Y. Rows are shifted by their
 * maximum before exp, so S is finite for any tau > 0.
 */
template <typename Scalar>
void
softMap (const MatrixT<Scalar>& phi_x, const MatrixT<Scalar>& phi_y, Scalar tau, RowMatrixT<Scalar>& s,
         int threads = 1);

/** \brief Backward of softMap: given dL/dS (consumed as scratch), adds dL/dphi_x and
 * dL/dphi_y to d_phi_x and d_phi_y (which must have the shapes of phi_x and phi_y).
 */
template <typename Scalar>
void
softMapBackward (const MatrixT<Scalar>& phi_x, const MatrixT<Scalar>& phi_y, const RowMatrixT<Scalar>& s, Scalar tau,
                 RowMatrixT<Scalar>& ds, MatrixT<Scalar>& d_phi_x, MatrixT<Scalar>& d_phi_y, int threads = 1);

}  // namespace symmatch
}  // namespace pcl
