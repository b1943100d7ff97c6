#pragma once

#include <pcl/symmatch/nn/layers.h>

#include <vector>

namespace pcl {
namespace symmatch {

/** \brief Nearest-neighbour loss of one pair: L_NN = sum_i |(S P_Y)[i] - P_Y[map_xy[i]]|^2,
 * where S (n_X x n_Y) is the soft map X -> Y and map_xy the ground-truth map as indices of Y,
 * -1 for a point of X with no partner in Y (not counted, as in the likelihood loss).
 * When ds is given, adds weight * dL/dS to it. Returns NaN (PCL_ERROR) if sizes disagree.
 */
template <typename Scalar>
Scalar
nnLoss (const RowMatrixT<Scalar>& s, const MatrixT<Scalar>& points_y, const std::vector<int>& map_xy,
        RowMatrixT<Scalar>* ds = nullptr, Scalar weight = Scalar (1));

/** \brief Likelihood loss of one pair: L = -sum_i log S[i, map_xy[i]], each row of the soft
 * map S (n_X x n_Y) scored by the weight it puts on its ground-truth point. L_NN scores a
 * row by the mean of its positions, which a blurred row can get right while its largest
 * weight, the point a nearest-neighbour search returns, is elsewhere; this loss scores the
 * weight itself. A point of X whose map_xy is -1 has no partner in Y (a part of X that Y
 * lacks) and is not counted. When ds is given, adds weight * dL/dS to it (non-zero only at the
 * ground-truth entries). Returns NaN (PCL_ERROR) if sizes disagree.
 */
template <typename Scalar>
Scalar
likelihoodLoss (const RowMatrixT<Scalar>& s, const std::vector<int>& map_xy, RowMatrixT<Scalar>* ds = nullptr,
                Scalar weight = Scalar (1));

/** \brief Supervised commutativity loss of one pair: |T_X S - S T_Y|_F (not squared), with the
 * ground-truth symmetry maps as indices (sym_x[i]: the point of X symmetric to point i), so
 * both products are gathers and scatters of S: O(n^2). Any index maps are allowed, not only
 * permutations. A point of X whose sym_x is -1 has no symmetric partner in X (a partial X):
 * its row of A is not counted; sym_y must give every point of Y one. When ds is given, adds weight * dL/dS (zero where
 * the loss is zero). Returns NaN (PCL_ERROR) if sizes disagree.
 */
template <typename Scalar>
Scalar
commSupLoss (const RowMatrixT<Scalar>& s, const std::vector<int>& sym_x, const std::vector<int>& sym_y,
             RowMatrixT<Scalar>* ds = nullptr, Scalar weight = Scalar (1), int threads = 1);

/** \brief Turn loss of one pair (doc/training.md, "Frames"): a cloud in a turn of its
 * principal frame other than the one training orients it to must score at least margin
 * worse against Y than the cloud in its own turn, by the score a model chooses turns by
 * (EmbeddingModel::frameScore: the mean over a cloud's rows of the squared distance to the
 * nearest row of the reference, which Y's embeddings stand for here). With D that score,
 * the loss is n_X max(0, D(phi_x) + margin - D(phi_turned)), summed over X's points as the
 * match losses are. phi_x and phi_turned are the same points' embeddings (n_X x k) in the two
 * turns, phi_y Y's (n_Y x k), all rows of unit length. When the gradients are given, adds
 * weight * dL/dphi to them (at a tie of two nearest rows, that of the first). Returns NaN
 * (PCL_ERROR) if sizes disagree.
 */
template <typename Scalar>
Scalar
turnLoss (const MatrixT<Scalar>& phi_x, const MatrixT<Scalar>& phi_turned, const MatrixT<Scalar>& phi_y, Scalar margin,
          MatrixT<Scalar>* d_x = nullptr, MatrixT<Scalar>* d_turned = nullptr, MatrixT<Scalar>* d_y = nullptr,
          Scalar weight = Scalar (1));

/** \brief Gradient slots of commUnsLoss; each is added to.
 * \ingroup symmatch
 */
template <typename Scalar>
struct CommUnsGrad
{
  RowMatrixT<Scalar>& s_xfx_rows;
  RowMatrixT<Scalar>& s_xy;
  RowMatrixT<Scalar>& s_yyf;
};

/** \brief Unsupervised commutativity loss of one pair, |A|_F with A = S_XfX S_XY - S_XY S_YYf,
 * estimated from a subset R of the rows of A.
 *
 * rows lists R (distinct indices of X); s_xfx_rows holds the rows R of S_XfX (|R| x n_X).
 * The value returned is sqrt((n_X / |R|) |A_R|^2): for R drawn uniformly without replacement
 * its square is an unbiased estimate of |A|_F^2 (expectation factor exactly 1), and with R = all
 * rows it is the exact loss. Cost 6 |R| n^2 multiply-adds with the gradient instead of 6 n^3.
 * Returns NaN (PCL_ERROR) if sizes disagree.
 */
template <typename Scalar>
Scalar
commUnsLoss (const RowMatrixT<Scalar>& s_xfx_rows, const std::vector<int>& rows, const RowMatrixT<Scalar>& s_xy,
             const RowMatrixT<Scalar>& s_yyf, CommUnsGrad<Scalar>* grad = nullptr, Scalar weight = Scalar (1),
             int threads = 1);

}  // namespace symmatch
}  // namespace pcl
