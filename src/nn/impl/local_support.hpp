#pragma once

#include "kernels/support_update.h"
#include <pcl/symmatch/nn/local_support.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace pcl {
namespace symmatch {

namespace detail {

using Cell = std::array<std::int64_t, 3>;

/** \brief The grid cell of a point, cells of side radius from the cloud's lowest corner. A
 * cloud more than 2^62 radii across (a tiny radius, or coordinates near the float range) has
 * its far cells clamped, which merges them and keeps the result exact.
 */
template <typename Scalar>
Cell
cellOf (const MatrixT<Scalar>& points, Eigen::Index row, const Eigen::Matrix<Scalar, 1, 3>& low, Scalar radius)
{
  constexpr double kFarthest = 4.6e18;  // within int64's range
  Cell cell;
  for (int k = 0; k < 3; ++k) {
    const double steps = std::floor ((double (points (row, k)) - double (low[k])) / double (radius));
    cell[k] = std::int64_t (std::min (steps, kFarthest));
  }
  return cell;
}

}  // namespace detail

template <typename Scalar>
void
localSupport (const MatrixT<Scalar>& points, const std::vector<int>& offsets, Scalar radius,
              const Eigen::Map<const RowMatrixT<Scalar>>& weight, MatrixT<Scalar>& support, Eigen::MatrixXi* argmax,
              int threads)
{
  using detail::Cell;
  const Eigen::Index n = points.rows (), channels = weight.rows ();
  support.resize (n, channels);
  if (argmax)
    argmax->resize (n, channels);
  // One direction component per column, each contiguous over the channels.
  const Eigen::Matrix<Scalar, Eigen::Dynamic, 3> directions = weight;
  const Scalar *w0 = directions.col (0).data (), *w1 = directions.col (1).data (), *w2 = directions.col (2).data ();
  const Scalar radius_sq = radius * radius;
  for (std::size_t b = 0; b + 1 < offsets.size (); ++b) {
    const int begin = offsets[b], size = offsets[b + 1] - offsets[b];
    const Eigen::Matrix<Scalar, 1, 3> low = points.middleRows (begin, size).colwise ().minCoeff ();
    // The cloud's points sorted by cell (lexicographically), so that the cells of one x and y
    // and three consecutive z form one run, and copied in that order, so that a run is
    // contiguous in memory.
    std::vector<std::pair<Cell, int>> sorted (static_cast<std::size_t> (size));
    for (int k = 0; k < size; ++k)
      sorted[std::size_t (k)] = {detail::cellOf (points, begin + k, low, radius), begin + k};
    std::sort (sorted.begin (), sorted.end ());
    std::vector<Cell> cells (sorted.size ());
    std::vector<int> ids (sorted.size ());
    std::vector<Scalar> xyz (3 * sorted.size ());
    for (std::size_t k = 0; k < sorted.size (); ++k) {
      cells[k] = sorted[k].first;
      ids[k] = sorted[k].second;
      for (int a = 0; a < 3; ++a)
        xyz[3 * k + a] = points (ids[k], a);
    }
#pragma omp parallel num_threads(threads)
    {
      Eigen::Array<Scalar, Eigen::Dynamic, 1> best (channels);
      Eigen::ArrayXi winner (argmax ? channels : 0);
      // The candidate runs of the last cell: points in order share their cells.
      std::array<std::pair<std::size_t, std::size_t>, 9> runs;
      const Cell* runs_cell = nullptr;
#pragma omp for schedule(static)
      for (int k = 0; k < size; ++k) {
        const Cell& cell = cells[std::size_t (k)];
        const int i = ids[std::size_t (k)];
        if (!runs_cell || *runs_cell != cell) {
          std::size_t r = 0;
          for (std::int64_t dx = -1; dx <= 1; ++dx)
            for (std::int64_t dy = -1; dy <= 1; ++dy, ++r) {
              const Cell first{cell[0] + dx, cell[1] + dy, cell[2] - 1}, last{cell[0] + dx, cell[1] + dy, cell[2] + 2};
              const auto from = std::lower_bound (cells.begin (), cells.end (), first);
              runs[r] = {std::size_t (from - cells.begin ()),
                         std::size_t (std::lower_bound (from, cells.end (), last) - cells.begin ())};
            }
          runs_cell = &cell;
        }
        // The point itself gives 0, where every maximum starts.
        best.setZero ();
        winner.setConstant (i);
        for (const auto& [from, to] : runs)
          supportUpdate (&xyz[3 * std::size_t (k)], xyz.data () + 3 * from, ids.data () + from, to - from, radius_sq,
                         w0, w1, w2, channels, best.data (), argmax ? winner.data () : nullptr);
        support.row (i) = best.transpose ().matrix ();
        if (argmax)
          argmax->row (i) = winner.transpose ().matrix ();
      }
    }
  }
}

template <typename Scalar>
void
localSupportBackward (const MatrixT<Scalar>& points, const Eigen::MatrixXi& argmax,
                      const Eigen::Map<const RowMatrixT<Scalar>>& weight, const MatrixT<Scalar>& d_support,
                      Eigen::Map<RowMatrixT<Scalar>>& d_weight, MatrixT<Scalar>* d_points, int threads)
{
  const Eigen::Index n = points.rows (), channels = weight.rows ();
#pragma omp parallel for num_threads(threads) schedule(static)
  for (Eigen::Index c = 0; c < channels; ++c) {
    Scalar sum[3] = {0, 0, 0};
    for (Eigen::Index i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k)
        sum[k] += d_support (i, c) * (points (argmax (i, c), k) - points (i, k));
    for (int k = 0; k < 3; ++k)
      d_weight (c, k) += sum[k];
  }
  if (!d_points)
    return;
  // A scatter: one thread, so that the sums are in one order.
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index c = 0; c < channels; ++c) {
      for (int k = 0; k < 3; ++k) {
        const Scalar g = d_support (i, c) * weight (c, k);
        (*d_points) (argmax (i, c), k) += g;
        (*d_points) (i, k) -= g;
      }
    }
}

}  // namespace symmatch
}  // namespace pcl
