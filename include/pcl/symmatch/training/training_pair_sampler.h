#pragma once

#include <pcl/symmatch/nn/input_normalization.h>
#include <pcl/symmatch/training/augmentation.h>
#include <pcl/symmatch/training/training_shape.h>
#include <pcl/symmatch/training/training_step.h>

#include <string>

namespace pcl {
namespace symmatch {

/** \brief points (n x 3) normalised as the model's input in the frame a training shape of
 * that orientation has: of normalization's candidates, the one whose rotation is nearest to
 * orientation (the largest trace of their product), for training knows how its shapes stand
 * where a model at inference chooses by its reference embeddings. False as
 * InputNormalization::candidates.
 */
bool
orientedInput (const Eigen::MatrixXf& points, const InputNormalization& normalization,
               const Eigen::Matrix3d& orientation, Eigen::MatrixXf& out);

/** \brief Of candidates (not empty), the position of the one orientedInput takes: the one
 * whose rotation is nearest to orientation, the first of equal ones.
 */
std::size_t
orientedCandidate (const std::vector<InputTransform>& candidates, const Eigen::Matrix3d& orientation);

/** \brief One training pair from two shapes of one dataset: points points subsampled from each
 * (independently, with augmentation.subsampling), augmented, and normalised with normalization
 * (each cloud on its own, as the model's input, by orientedInput with its shape's orientation), with the ground truth
 * among the sampled points:
 *  - map_xy[k] = the sampled point of y nearest (3D, on y's clean vertices) to
 *    correspondingVertex (x, y, sx[k]), sx[k] being the vertex sampled as point k of x;
 *  - sym_x[k] = the sampled point of x nearest to x.symmetric_vertex[sx[k]] (sym_y likewise)
 *    when with_symmetry, else left empty.
 *
 * With augmentation.mirror > 0 each cloud is, with that probability, the mirror image of its
 * sample; in a mirrored x, sx[k] takes the part of x.symmetric_vertex[sx[k]] in map_xy, and in a
 * mirrored y the image found is replaced by its symmetric vertex (the symmetry maps stay as
 * they are: mirroring keeps symmetric points symmetric). Both shapes then need symmetric
 * vertices, whatever with_symmetry says; without with_symmetry a vertex may have none (-1,
 * mirrorNearestSymmetry), and a point whose truth would pass through it gets map_xy -1.
 *
 * With Subsampling::SURFACE the points are drawn on the shapes' triangles instead (each
 * taking the part of its triangle's nearest corner: sx[k] above is that corner), and the
 * nearest sampled point to a vertex is the nearest in 3D among the samples.
 *
 * With augmentation.partial > 0, x is with that probability partial: its points are drawn
 * from the part of it that a region of drawPartialRegion keeps (of a kind picked uniformly
 * among cuts, two cuts and holes), and sym_x[k] is -1 where x.symmetric_vertex[sx[k]] is
 * outside the region; y stays whole, so map_xy is whole too. A partial x has fewer points
 * than asked when the region keeps fewer vertices.
 *
 * Outliers keep the ground truth of the point they replaced. Draws from random in a fixed
 * order: whether x, then y, is mirrored (only when augmentation.mirror > 0), whether x is
 * partial (only when augmentation.partial > 0) and then its kind and region, x's sample, y's
 * sample, x's augmentation, y's augmentation. Returns false with error set to a one-line reason
 * (fewer vertices than points, symmetry asked but absent, shapes with different row counts,
 * inconsistent or non-finite shapes, bad options); pair is then unchanged.
 */
bool
makeTrainingPair (const TrainingShape& x, const TrainingShape& y, int points, const AugmentationOptions& augmentation,
                  const InputNormalization& normalization, bool with_symmetry, Random& random,
                  TrainingPair<float>& pair, std::string& error);

}  // namespace symmatch
}  // namespace pcl
