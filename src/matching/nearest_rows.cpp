#include "kernels/best_products.h"
#include <pcl/symmatch/matching/nearest_rows.h>

#include <cassert>

namespace pcl {
namespace symmatch {

void
nearestRows (const Eigen::MatrixXf& queries, const Eigen::MatrixXf& points, std::vector<int>& nearest, int threads)
{
  assert (queries.cols () == points.cols () && points.rows () > 0);
  // The nearest p maximises q.p - |p|^2 / 2; halving is exact, so ties are those of the
  // distance itself.
  const Eigen::VectorXf offsets = 0.5f * points.rowwise ().squaredNorm ();
  Eigen::VectorXf best;
  bestProducts (queries, points, offsets.data (), best, &nearest, threads);
}

}  // namespace symmatch
}  // namespace pcl
