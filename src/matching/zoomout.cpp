#include "kernels/gemm.h"
#include <pcl/symmatch/matching/nearest_rows.h>
#include <pcl/symmatch/matching/zoomout.h>

#include <Eigen/Cholesky>

#include <omp.h>

#include <algorithm>
#include <numeric>
#include <utility>

namespace pcl {
namespace symmatch {

namespace {

/** \brief Why a basis is unusable, or empty. */
std::string
basisProblem (const LaplacianBasis& basis, const char* name)
{
  const Eigen::Index n = basis.eigenvectors.rows ();
  if (n == 0 || basis.mass.size () != n || basis.eigenvalues.size () != basis.eigenvectors.cols ())
    return std::string ("the ") + name + " basis is empty or its eigenvectors (" + std::to_string (n) + " x " +
           std::to_string (basis.eigenvectors.cols ()) + "), eigenvalues (" +
           std::to_string (basis.eigenvalues.size ()) + ") and mass (" + std::to_string (basis.mass.size ()) +
           ") disagree in size";
  if (!basis.eigenvectors.allFinite () || !(basis.mass.array () > 0.0).all () || !basis.mass.allFinite ())
    return std::string ("the ") + name + " basis has non-finite eigenvectors or a mass that is not positive";
  return {};
}

/** \brief How many of eigenvalues lie at or below bound, between 1 and k: the basis size
 * whose frequencies reach those of the other shape's first k functions.
 */
Eigen::Index
sizeAtFrequency (const Eigen::VectorXd& eigenvalues, double bound, int k)
{
  Eigen::Index count = 0;
  while (count < k && eigenvalues[count] <= bound)
    ++count;
  return std::max<Eigen::Index> (1, count);
}

/** \brief The functional map of step k: C (ks x kt) = argmin sum over the matched i of
 * M_from[i] |B_from[i, :ks] C - B_to[map[i], :kt]|^2; false when the matched points do not
 * span ks functions.
 */
bool
fitFunctionalMap (const LaplacianBasis& from, const LaplacianBasis& to, const std::vector<int>& matched,
                  const std::vector<int>& map, Eigen::Index ks, Eigen::Index kt, Eigen::MatrixXd& c)
{
  // The least-squares fit over the matched rows: (X^T M X) C = X^T M Y[map].
  const Eigen::Index rows = static_cast<Eigen::Index> (matched.size ());
  Eigen::MatrixXd plain (rows, ks), weighted (rows, ks), pulled (rows, kt);
  for (Eigen::Index r = 0; r < rows; ++r) {
    const int i = matched[r];
    plain.row (r) = from.eigenvectors.row (i).head (ks);
    weighted.row (r) = from.mass[i] * plain.row (r);
    pulled.row (r) = to.eigenvectors.row (map[i]).head (kt);
  }
  // Products of n k^2 stay on one thread: threading them gains little and, on a machine
  // with a busy core, made a whole run five times slower.
  Eigen::MatrixXd gram (ks, ks), right (ks, kt);
  multiply (weighted.transpose (), plain, gram);
  multiply (weighted.transpose (), pulled, right);
  const Eigen::LLT<Eigen::MatrixXd> cholesky (gram);
  if (cholesky.info () != Eigen::Success)
    return false;
  c = cholesky.solve (right);
  return true;
}

/** \brief [a, b] side by side, as floats. */
Eigen::MatrixXf
sideBySide (const Eigen::MatrixXd& a, const Eigen::MatrixXd& b)
{
  Eigen::MatrixXf out (a.rows (), a.cols () + b.cols ());
  out << a.cast<float> (), b.cast<float> ();
  return out;
}

}  // namespace

bool
zoomOut (const LaplacianBasis& source, const LaplacianBasis& target, const ZoomOutOptions& options,
         std::vector<int>& map, std::string& error)
{
  error = basisProblem (source, "source");
  if (error.empty ())
    error = basisProblem (target, "target");
  if (!error.empty ())
    return false;
  const Eigen::Index source_size = source.eigenvectors.rows (), target_size = target.eigenvectors.rows ();
  const Eigen::Index columns = std::min (source.eigenvectors.cols (), target.eigenvectors.cols ());
  if (options.k_start < 1 || options.k_end < options.k_start || options.k_end > columns || options.step < 1 ||
      options.threads < 0) {
    error = "ZoomOut needs 1 <= k_start (" + std::to_string (options.k_start) + ") <= k_end (" +
            std::to_string (options.k_end) + ") <= basis size (" + std::to_string (columns) + "), step (" +
            std::to_string (options.step) + ") >= 1 and threads >= 0";
    return false;
  }
  if (map.size () != static_cast<std::size_t> (source_size)) {
    error = "the map has " + std::to_string (map.size ()) + " entries for " + std::to_string (source_size) +
            " source points";
    return false;
  }
  std::vector<int> matched;
  for (std::size_t i = 0; i < map.size (); ++i) {
    if (map[i] < -1 || map[i] >= target_size) {
      error = "map entry " + std::to_string (i) + " is " + std::to_string (map[i]) + ", not -1 or a target index (" +
              std::to_string (target_size) + " points)";
      return false;
    }
    if (map[i] >= 0)
      matched.push_back (static_cast<int> (i));
  }
  if (matched.size () < static_cast<std::size_t> (options.k_start)) {
    error = "the map matches " + std::to_string (matched.size ()) + " points, fewer than k_start (" +
            std::to_string (options.k_start) + ")";
    return false;
  }
  const int threads = options.threads > 0 ? options.threads : omp_get_max_threads ();

  if (options.both_ways && options.partial) {
    error = "ZoomOut both ways fits square maps, not the rectangular ones of a part";
    return false;
  }
  std::vector<int> current = map, reverse;
  const auto all = [] (std::size_t n) {
    std::vector<int> indices (n);
    std::iota (indices.begin (), indices.end (), 0);
    return indices;
  };
  for (int k = options.k_start;; k = std::min (k + options.step, options.k_end)) {
    // A part's eigenvalues grow faster than the whole's: it gets the functions up to the
    // whole's k-th frequency, the whole k.
    const Eigen::Index ks = options.partial ? sizeAtFrequency (source.eigenvalues, target.eigenvalues[k - 1], k) : k;
    const Eigen::Index kt = options.partial ? sizeAtFrequency (target.eigenvalues, source.eigenvalues[k - 1], k) : k;
    Eigen::MatrixXd c;
    if (!fitFunctionalMap (source, target, matched, current, ks, kt, c)) {
      error = "the matched source points do not span " + std::to_string (ks) + " basis functions";
      return false;
    }
    const Eigen::MatrixXd basis_x = source.eigenvectors.leftCols (ks), basis_y = target.eigenvectors.leftCols (kt);
    Eigen::MatrixXd mapped (target_size, ks);
    multiply (basis_y, c.transpose (), mapped);
    if (!options.both_ways)
      nearestRows (basis_x.cast<float> (), mapped.cast<float> (), current, threads);
    else {
      // The reverse map's functional map d (B_Y d ~ B_X[reverse]); before there is a
      // reverse map, the inverse of an isometry's map, c^T.
      Eigen::MatrixXd d = c.transpose ();
      if (!reverse.empty () && !fitFunctionalMap (target, source, all (reverse.size ()), reverse, kt, ks, d)) {
        error = "the matched target points do not span " + std::to_string (kt) + " basis functions";
        return false;
      }
      // Each map is re-matched against its own functional map and the other's: i and j
      // match when B_X[i] ~ B_Y[j] c^T (the map) and B_X[i] ~ B_Y[j] d (its inverse).
      Eigen::MatrixXd pushed (target_size, ks), pulled (source_size, kt), back (source_size, kt);
      multiply (basis_y, d, pushed);
      multiply (basis_x, c, pulled);
      multiply (basis_x, d.transpose (), back);
      nearestRows (sideBySide (basis_x, basis_x), sideBySide (mapped, pushed), current, threads);
      nearestRows (sideBySide (basis_y, basis_y), sideBySide (back, pulled), reverse, threads);
    }
    if (k == options.k_end)
      break;
    // From now on every source point is matched.
    matched = all (current.size ());
  }
  map = std::move (current);
  return true;
}

}  // namespace symmatch
}  // namespace pcl
