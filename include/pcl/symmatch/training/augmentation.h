#pragma once

#include <pcl/symmatch/eigen_abi.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <string>
#include <vector>

namespace pcl {
namespace symmatch {

/** \brief The library's seeded generator (internal; its streams are part of a run's state). */
class Random;

/** \brief How the points of a training cloud are drawn from a shape's vertices.
 * \ingroup symmatch
 */
enum class Subsampling
{
  RANDOM,          //!< uniformly at random, without replacement
  FARTHEST_POINT,  //!< farthest point sampling, spread evenly (pcl::FarthestPointSampling)
  /** points drawn on the shape's triangles by area (sampleSurface), each taking the part of
   * the nearest corner of its triangle: clouds sampled as a scanner samples, not as the
   * dataset's meshes were made */
  SURFACE
};

/** \brief "random", "farthest" or "surface"; false (out unchanged) for another name. */
bool
parseSubsampling (const std::string& name, Subsampling& out);
const char*
subsamplingName (Subsampling s);

/** \brief Where a mirrored training cloud's ground truth comes from.
 * \ingroup symmatch
 */
enum class MirrorTruth
{
  SYMMETRY,  //!< the dataset's symmetry ground truth
  /** the shapes' geometry and shared rows alone (voteMirrorSymmetry), for data without
   * symmetry ground truth: no symmetry file is used */
  NEAREST
};

/** \brief "symmetry" or "nearest"; false (out unchanged) for another name. */
bool
parseMirrorTruth (const std::string& name, MirrorTruth& out);
const char*
mirrorTruthName (MirrorTruth t);

/** \brief How training clouds are drawn and perturbed, so that the model learns to cope with
 * what it meets at test time (noisy scans such as FAUST-N, stray points, unaligned bodies).
 * \ingroup symmatch
 */
struct AugmentationOptions
{
  Subsampling subsampling = Subsampling::RANDOM;
  /** \brief Gaussian noise sigma per coordinate, as a fraction of the cloud's height (its y
   * extent); FAUST-N is 0.0059.
   */
  double noise = 0.0;
  /** \brief Fraction of the points replaced by uniform samples in the cloud's bounding box. */
  double outliers = 0.0;
  /** \brief Largest relative stretch of a random anisotropic scaling about the centroid: each
   * axis is scaled by its own factor, log-uniform in [1 / (1 + scale), 1 + scale]. The model's
   * input normalisation removes a common scale, so what this changes is the body's proportions
   * (height against width and depth), the way one person differs from another.
   */
  double scale = 0.0;
  /** \brief Largest |angle| (radians) of a random rotation about the up axis y, through the
   * centroid.
   */
  double rotation = 0.0;
  /** \brief Probability that a training cloud is its shape's mirror image (x -> -x of the
   * normalised input, the library frame's left/right reflection, as the loss flips its clouds),
   * its ground truth carried over by the shape's symmetry: a mirrored point takes the part of
   * its symmetric vertex (makeTrainingPair). Without it the network may tell left from right
   * by cues of the pose (which leg is in front) that the mirror image reverses, so the
   * symmetry found through the mirror swaps whole limbs on asymmetric poses. Needs the shapes'
   * symmetry ground truth, or mirror_truth NEAREST.
   */
  double mirror = 0.0;
  /** \brief The symmetric vertices a mirrored cloud's ground truth is carried over by: the
   * dataset's (SYMMETRY) or those the shapes' mirror-nearest vertices agree on (NEAREST,
   * voteMirrorSymmetry in Trainer::setShapes), where a vertex without one leaves its mirrored
   * point without a partner.
   */
  MirrorTruth mirror_truth = MirrorTruth::SYMMETRY;
  /** \brief With Subsampling::SURFACE, the probability that a cloud's density varies across
   * it (SurfaceDensity::uneven, ten times denser one RMS radius ahead than behind along a
   * random direction), as a scanner sees one side more closely.
   */
  double uneven = 0.0;
  /** \brief Probability that the first cloud of a training pair is partial: only the part of
   * its shape that a region of drawPartialRegion keeps (cuts, two cuts or holes, each as
   * likely), as a scan from one side or an occlusion leaves a body, so that the network's
   * global feature stops assuming a whole body. The second cloud stays whole, so every point
   * of the first keeps its partner there (makeTrainingPair). Needs the shapes' triangles.
   */
  double partial = 0.0;
};

/** \brief False with a one-line reason unless noise >= 0, 0 <= outliers < 1, scale >= 0,
 * rotation >= 0, 0 <= mirror <= 1, 0 <= uneven <= 1 (above 0 only with Subsampling::SURFACE)
 * and 0 <= partial <= 1, all finite; mirror_truth NEAREST only with mirror > 0.
 */
bool
checkAugmentation (const AugmentationOptions& options, std::string& error);

/** \brief count indices of distinct points of cloud, drawn uniformly (ascending) or by
 * pcl::FarthestPointSampling (in the order picked; Subsampling::SURFACE draws no vertices,
 * and gives uniform ones here), from random alone: no global state, so
 * samples are reproducible whatever other threads do. count >= the cloud's size gives all
 * indices in order, count <= 0 none.
 */
std::vector<int>
subsample (const pcl::PointCloud<pcl::PointXYZ>& cloud, int count, Subsampling method, Random& random);

/** \brief Applies scaling (so that noise is relative to the scaled height and the axes
 * scaled are the body's, before it turns), then noise, outliers and rotation, each only when
 * its strength is non-zero (so a zero strength draws nothing from random), in place. Extents and centroid are
 * those of the finite points; non-finite points stay as they are. Options that fail
 * checkAugmentation leave the cloud unchanged.
 */
void
augment (pcl::PointCloud<pcl::PointXYZ>& cloud, const AugmentationOptions& options, Random& random);

}  // namespace symmatch
}  // namespace pcl
