#pragma once

#include <pcl/symmatch/nn/layers.h>

#include <vector>

namespace pcl {
namespace symmatch {

/** \brief The local support term of the first per-point layer: for point i and channel c,
 * s[i, c] = max over the points j of i's cloud within radius of i (i itself included) of
 * <w_c, x_j - x_i>, the support function of i's neighbourhood in the direction w_c.
 *
 * The per-point MLP alone sees a point's coordinates only, so what a point's surroundings look
 * like reaches it through the max-pooled global feature, which changes with every part of the
 * shape (a cut limb far away too). The support term is read from the ball itself: it does not
 * depend on where the cloud sits or on what lies outside the ball, and being a maximum it
 * hardly depends on how densely the ball is sampled. Neighbours are found on a grid of
 * radius-sized cells, cloud by cloud (the rows offsets[b] to offsets[b + 1] - 1); nothing
 * is stored but the result, so memory is the output's whatever the neighbourhoods' size.
 * \param[in] points points x 3
 * \param[in] offsets cloud delimiters, as PointNet's
 * \param[in] radius neighbourhood radius (> 0)
 * \param[in] weight channels x 3, row-major (the directions w_c)
 * \param[out] support points x channels
 * \param[out] argmax when given, points x channels: the row j that won each maximum, for
 * localSupportBackward
 * \param[in] threads threads over the points; the result does not depend on them
 * \ingroup symmatch
 */
template <typename Scalar>
void
localSupport (const MatrixT<Scalar>& points, const std::vector<int>& offsets, Scalar radius,
              const Eigen::Map<const RowMatrixT<Scalar>>& weight, MatrixT<Scalar>& support,
              Eigen::MatrixXi* argmax = nullptr, int threads = 1);

/** \brief Backward of localSupport: adds to d_weight (channels x 3) the gradient of
 * d_support (points x channels), and when d_points is given adds the gradient with respect
 * to the points to it (points x 3).
 */
template <typename Scalar>
void
localSupportBackward (const MatrixT<Scalar>& points, const Eigen::MatrixXi& argmax,
                      const Eigen::Map<const RowMatrixT<Scalar>>& weight, const MatrixT<Scalar>& d_support,
                      Eigen::Map<RowMatrixT<Scalar>>& d_weight, MatrixT<Scalar>* d_points, int threads = 1);

}  // namespace symmatch
}  // namespace pcl
