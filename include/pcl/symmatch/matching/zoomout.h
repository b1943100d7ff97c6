#pragma once

#include <pcl/symmatch/geometry/laplace_beltrami.h>

#include <string>
#include <vector>

namespace pcl {
namespace symmatch {

/** \brief The spectral upsampling schedule of zoomOut: k = k_start, k_start + step, ...,
 * and k_end last (also when step does not reach it exactly).
 * \ingroup symmatch
 */
struct ZoomOutOptions
{
  int k_start = 20;
  int k_end = 100;
  int step = 5;
  /** \brief Threads of the nearest-row searches, the n^2 part of each step (0: all cores). */
  int threads = 1;
  /** \brief One shape is a part of the other, both on one scale: a scan that lacks a limb
   * or a side. A part's Laplacian eigenvalues grow faster than the whole's (Weyl's law: in
   * proportion to the inverse of the area), so its first k basis functions stand for fewer
   * than the whole's first k. Each step of size k then fits a rectangular map: k functions
   * on the shape whose k-th eigenvalue is the smaller (the whole), and on the other as many
   * as have eigenvalues up to that one. Measured on FAUST-R's cut bodies it helps, on holed
   * ones (the extent kept, small parts missing) the square maps are better
   * (doc/evaluation.md). False (the default): square maps.
   */
  bool partial = false;
  /** \brief Refine the map and its inverse together (square maps only): each step also fits
   * the functional map of a target-to-source map, and re-matches each map against its own
   * functional map and the other's, so that the two stay each other's inverse (the
   * bijectivity of Ren et al., "Discrete Optimization for Shape Matching", 2021). The inverse
   * starts as the first step's recovery of the map's inverse. About four times the nearest-row
   * searches of one way. False (the default): the map alone.
   */
  bool both_ways = false;
};

/** \brief Refines a point-to-point map with ZoomOut (Melzi et al., "ZoomOut: Spectral
 * Upsampling for Efficient Shape Correspondence", 2019).
 *
 * map[i] is the target point matched to source point i, or -1 for none. With B_X, B_Y the
 * eigenvectors of source and target and M_X the source mass, each step k:
 *
 * 1. fits the k x k functional map C = argmin sum_i M_X[i] |B_X[i, :k] C - B_Y[map[i], :k]|^2
 *    over the matched i, i.e. C = pinv (B_X[:, :k]) B_Y[map, :k], mass-weighted: C takes
 *    the coefficients of a function on the target to those of its pull-back onto the
 *    source (with every point matched and an M-orthonormal basis, C = B_X^T M_X B_Y[map]);
 * 2. re-matches every source point: map[i] = the j whose row (B_Y[:, :k] C^T)[j] is nearest
 *    (Euclidean, nearestRows) to B_X[i, :k].
 *
 * With options.partial, C is rectangular, k_X x k_Y functions (ZoomOutOptions::partial).
 * With options.both_ways, a target-to-source map is refined beside it
 * (ZoomOutOptions::both_ways).
 *
 * Step 2 uses C^T as the inverse of C, exact for the orthogonal maps of isometries; it is the
 * recovery of the paper. The -1 entries only leave rows out of the first fit: on return every
 * entry is a target index.
 *
 * Self-symmetry needs nothing special: zoomOut (basis, basis, options, symmetry_map, error)
 * refines a self-map from a starting symmetry map (which must not be near the identity, the
 * other fixed point).
 *
 * Needs 1 <= k_start <= k_end <= the column count of both bases, step >= 1, threads >= 0,
 * bases whose eigenvectors, eigenvalues and mass agree in size, one map entry per source
 * point, entries in [-1, target points), and at least k_start matched points. Returns false
 * with a one-line reason; map is then left unchanged.
 */
bool
zoomOut (const LaplacianBasis& source, const LaplacianBasis& target, const ZoomOutOptions& options,
         std::vector<int>& map, std::string& error);

}  // namespace symmatch
}  // namespace pcl
