#pragma once

#include "kernels/gemm.h"
#include <pcl/symmatch/nn/losses.h>

#include <pcl/console/print.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pcl {
namespace symmatch {

namespace detail {

/** \brief Whether map has size entries, each an index below range, or -1 (no ground truth)
 * where missing is allowed.
 */
inline bool
indicesInRange (const std::vector<int>& map, Eigen::Index size, Eigen::Index range, bool missing = false)
{
  if (Eigen::Index (map.size ()) != size)
    return false;
  for (int v : map)
    if ((v < 0 && !(missing && v == -1)) || v >= range)
      return false;
  return true;
}

}  // namespace detail

template <typename Scalar>
Scalar
nnLoss (const RowMatrixT<Scalar>& s, const MatrixT<Scalar>& points_y, const std::vector<int>& map_xy,
        RowMatrixT<Scalar>* ds, Scalar weight)
{
  if (s.cols () != points_y.rows () || points_y.cols () != 3 ||
      !detail::indicesInRange (map_xy, s.rows (), points_y.rows (), true)) {
    PCL_ERROR ("[pcl::symmatch::nnLoss] soft map, target points and ground-truth map disagree in size\n");
    return std::numeric_limits<Scalar>::quiet_NaN ();
  }
  MatrixT<Scalar> residual (s.rows (), 3);
  multiply (s, points_y, residual);
  for (Eigen::Index i = 0; i < residual.rows (); ++i)
    if (map_xy[i] >= 0)
      residual.row (i) -= points_y.row (map_xy[i]);
    else
      residual.row (i).setZero ();
  if (ds)
    multiply (residual, points_y.transpose (), *ds, Scalar (2) * weight, Scalar (1));
  return residual.squaredNorm ();
}

template <typename Scalar>
Scalar
likelihoodLoss (const RowMatrixT<Scalar>& s, const std::vector<int>& map_xy, RowMatrixT<Scalar>* ds, Scalar weight)
{
  if (!detail::indicesInRange (map_xy, s.rows (), s.cols (), true)) {
    PCL_ERROR ("[pcl::symmatch::likelihoodLoss] soft map and ground-truth map disagree in size\n");
    return std::numeric_limits<Scalar>::quiet_NaN ();
  }
  Scalar loss = 0;
  for (Eigen::Index i = 0; i < s.rows (); ++i) {
    if (map_xy[i] < 0)
      continue;
    // A weight that underflowed to zero counts as the smallest normal one, not as infinity.
    const Scalar p = std::max (s (i, map_xy[i]), std::numeric_limits<Scalar>::min ());
    loss -= std::log (p);
    if (ds)
      (*ds) (i, map_xy[i]) -= weight / p;
  }
  return loss;
}

namespace detail {

/** \brief For each row of a, the row of b of greatest product (nearest, for unit rows) and
 * the mean over a's rows of the squared distance to it, 2 - 2 a_i . b_j.
 */
template <typename Scalar>
Scalar
nearestRowScore (const MatrixT<Scalar>& a, const MatrixT<Scalar>& b, std::vector<Eigen::Index>& nearest)
{
  MatrixT<Scalar> products (a.rows (), b.rows ());
  multiply (a, b.transpose (), products);
  nearest.resize (std::size_t (a.rows ()));
  Scalar sum = 0;
  for (Eigen::Index i = 0; i < a.rows (); ++i)
    sum += Scalar (2) - Scalar (2) * products.row (i).maxCoeff (&nearest[std::size_t (i)]);
  return sum / Scalar (a.rows ());
}

/** \brief Adds scale * dD/da and dD/db of nearestRowScore's D to da and db. */
template <typename Scalar>
void
nearestRowScoreBackward (const MatrixT<Scalar>& a, const MatrixT<Scalar>& b, const std::vector<Eigen::Index>& nearest,
                         Scalar scale, MatrixT<Scalar>& da, MatrixT<Scalar>& db)
{
  const Scalar g = Scalar (-2) * scale / Scalar (a.rows ());
  for (Eigen::Index i = 0; i < a.rows (); ++i) {
    da.row (i) += g * b.row (nearest[std::size_t (i)]);
    db.row (nearest[std::size_t (i)]) += g * a.row (i);
  }
}

}  // namespace detail

template <typename Scalar>
Scalar
turnLoss (const MatrixT<Scalar>& phi_x, const MatrixT<Scalar>& phi_turned, const MatrixT<Scalar>& phi_y, Scalar margin,
          MatrixT<Scalar>* d_x, MatrixT<Scalar>* d_turned, MatrixT<Scalar>* d_y, Scalar weight)
{
  const bool gradients = d_x || d_turned || d_y;
  if (phi_x.rows () == 0 || phi_y.rows () == 0 || phi_turned.rows () != phi_x.rows () ||
      phi_turned.cols () != phi_x.cols () || phi_y.cols () != phi_x.cols () ||
      (gradients && !(d_x && d_turned && d_y && d_x->rows () == phi_x.rows () && d_x->cols () == phi_x.cols () &&
                      d_turned->rows () == phi_x.rows () && d_turned->cols () == phi_x.cols () &&
                      d_y->rows () == phi_y.rows () && d_y->cols () == phi_y.cols ()))) {
    PCL_ERROR ("[pcl::symmatch::turnLoss] the embeddings (or their gradients) disagree in size\n");
    return std::numeric_limits<Scalar>::quiet_NaN ();
  }
  std::vector<Eigen::Index> nearest_x, nearest_turned;
  const Scalar n = Scalar (phi_x.rows ());
  const Scalar gap = detail::nearestRowScore (phi_x, phi_y, nearest_x) + margin -
                     detail::nearestRowScore (phi_turned, phi_y, nearest_turned);
  if (!(gap > 0))
    return Scalar (0);
  if (gradients) {
    detail::nearestRowScoreBackward (phi_x, phi_y, nearest_x, weight * n, *d_x, *d_y);
    detail::nearestRowScoreBackward (phi_turned, phi_y, nearest_turned, -weight * n, *d_turned, *d_y);
  }
  return n * gap;
}

template <typename Scalar>
Scalar
commSupLoss (const RowMatrixT<Scalar>& s, const std::vector<int>& sym_x, const std::vector<int>& sym_y,
             RowMatrixT<Scalar>* ds, Scalar weight, int threads)
{
  const Eigen::Index nx = s.rows (), ny = s.cols ();
  if (!detail::indicesInRange (sym_x, nx, nx, true) || !detail::indicesInRange (sym_y, ny, ny)) {
    PCL_ERROR ("[pcl::symmatch::commSupLoss] symmetry maps disagree with the soft map in size\n");
    return std::numeric_limits<Scalar>::quiet_NaN ();
  }
  // A = T_X S - S T_Y over the rows i with sym_x[i] >= 0: row i of T_X S is row sym_x[i] of
  // S; S T_Y adds column l into sym_y[l]. Rows of A are recomputed where needed rather than
  // stored: A is as large as S.
  const auto row_of_a = [&] (Eigen::Index i, VectorT<Scalar>& a) {
    a = s.row (sym_x[i]).transpose ();
    for (Eigen::Index l = 0; l < ny; ++l)
      a[sym_y[l]] -= s (i, l);
  };
  VectorT<Scalar> row_norms (nx);
#pragma omp parallel num_threads(threads)
  {
    VectorT<Scalar> a;
#pragma omp for schedule(static)
    for (Eigen::Index i = 0; i < nx; ++i) {
      row_norms[i] = 0;
      if (sym_x[i] >= 0) {
        row_of_a (i, a);
        row_norms[i] = a.squaredNorm ();
      }
    }
  }
  const Scalar norm = std::sqrt (row_norms.sum ());
  if (ds && norm > Scalar (0)) {
    // dS = T_X^T G - G T_Y^T with G = A / |A|: rows of G scattered back to sym_x, columns
    // gathered from sym_y. The scatter goes through each row's preimages so that threads
    // never write the same row.
    std::vector<int> start (nx + 1, 0), preimage (nx);
    for (int v : sym_x)
      if (v >= 0)
        ++start[v + 1];
    for (Eigen::Index l = 0; l < nx; ++l)
      start[l + 1] += start[l];
    std::vector<int> fill (start.begin (), start.end () - 1);
    for (Eigen::Index i = 0; i < nx; ++i)
      if (sym_x[i] >= 0)
        preimage[fill[sym_x[i]]++] = int (i);
    const Scalar g = weight / norm;
#pragma omp parallel num_threads(threads)
    {
      VectorT<Scalar> a;
#pragma omp for schedule(static)
      for (Eigen::Index l = 0; l < nx; ++l) {
        for (int k = start[l]; k < start[l + 1]; ++k) {
          row_of_a (preimage[k], a);
          ds->row (l) += g * a.transpose ();
        }
        if (sym_x[l] < 0)
          continue;
        row_of_a (l, a);
        for (Eigen::Index j = 0; j < ny; ++j)
          (*ds) (l, j) -= g * a[sym_y[j]];
      }
    }
  }
  return norm;
}

template <typename Scalar>
Scalar
commUnsLoss (const RowMatrixT<Scalar>& s_xfx_rows, const std::vector<int>& rows, const RowMatrixT<Scalar>& s_xy,
             const RowMatrixT<Scalar>& s_yyf, CommUnsGrad<Scalar>* grad, Scalar weight, int threads)
{
  const Eigen::Index nx = s_xy.rows (), ny = s_xy.cols (), r = Eigen::Index (rows.size ());
  if (r == 0 || s_xfx_rows.rows () != r || s_xfx_rows.cols () != nx || s_yyf.rows () != ny || s_yyf.cols () != ny ||
      !detail::indicesInRange (rows, r, nx)) {
    PCL_ERROR ("[pcl::symmatch::commUnsLoss] soft maps and sampled rows disagree in size\n");
    return std::numeric_limits<Scalar>::quiet_NaN ();
  }
  RowMatrixT<Scalar> s_xy_rows (r, ny);
  for (Eigen::Index k = 0; k < r; ++k)
    s_xy_rows.row (k) = s_xy.row (rows[k]);
  RowMatrixT<Scalar> a (r, ny);
  multiply (s_xfx_rows, s_xy, a, Scalar (1), Scalar (0), threads);
  multiply (s_xy_rows, s_yyf, a, Scalar (-1), Scalar (1), threads);
  const Scalar scale = Scalar (nx) / Scalar (r);
  const Scalar value = std::sqrt (scale * a.squaredNorm ());
  if (grad && value > Scalar (0)) {
    a *= weight * scale / value;  // a is now dL/dA_R
    multiply (a, s_xy.transpose (), grad->s_xfx_rows, Scalar (1), Scalar (1), threads);
    multiply (s_xfx_rows.transpose (), a, grad->s_xy, Scalar (1), Scalar (1), threads);
    RowMatrixT<Scalar> d_rows (r, ny);
    multiply (a, s_yyf.transpose (), d_rows, Scalar (1), Scalar (0), threads);
    for (Eigen::Index k = 0; k < r; ++k)
      grad->s_xy.row (rows[k]) -= d_rows.row (k);
    multiply (s_xy_rows.transpose (), a, grad->s_yyf, Scalar (-1), Scalar (1), threads);
  }
  return value;
}

}  // namespace symmatch
}  // namespace pcl
