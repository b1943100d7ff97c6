#pragma once
// The benchmark evaluation (doc/evaluation.md): the pairs of a split, the errors of every
// method's map on each, and what is reported of them (the table, per-pair CSV, accuracy
// curves).

#include <pcl/symmatch/data/dataset.h>
#include <pcl/symmatch/data/partial_shape.h>
#include <pcl/symmatch/data/surface_sampling.h>
#include <pcl/symmatch/eigen_abi.h>
#include <pcl/symmatch/evaluation/descriptor_methods.h>
#include <pcl/symmatch/evaluation/geodesic_error.h>
#include <pcl/symmatch/evaluation/map_error.h>
#include <pcl/symmatch/matching/zoomout.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace pcl {
namespace symmatch {

/** \brief What a pair's map is measured against: the shape correspondence between two
 * shapes, or a shape's left/right symmetry (a map from the shape to its mirror image).
 * \ingroup symmatch
 */
enum class EvaluationTask
{
  MATCH,
  SYMMETRY
};

/** \brief "match" or "symmetry". */
std::string
evaluationTaskName (EvaluationTask task);

/** \brief One evaluated map: source and target as positions in EvaluationPlan::shapes (both
 * the same shape for symmetry).
 * \ingroup symmatch
 */
struct EvaluationPair
{
  std::size_t source = 0;
  std::size_t target = 0;
};

/** \brief The shapes and pairs an evaluation measures.
 * \ingroup symmatch
 */
struct EvaluationPlan
{
  /** \brief Positions in DatasetDescription::shapes, in the order the pairs first use them. */
  std::vector<std::size_t> shapes;
  /** \brief The pairs, in the order of the dataset's list (testPairs, or the shapes). */
  std::vector<EvaluationPair> pairs;
};

/** \brief count of items, evenly spread over them: items[k * size / count] for k < count;
 * all of them when count is 0 or not less than their number.
 */
std::vector<std::pair<std::size_t, std::size_t>>
spreadPairs (const std::vector<std::pair<std::size_t, std::size_t>>& pairs, std::size_t count);

/** \brief Plans the evaluation of a split (the test shapes, or the training shapes when
 * train_split is set): for MATCH its ordered pairs of shapes (testPairs), for SYMMETRY each
 * shape paired with itself, cut to pair_limit pairs (spreadPairs, 0: all). Returns false
 * with a one-line reason for SYMMETRY on a dataset without symmetry ground truth, or when
 * there is no pair; plan is then unchanged.
 */
bool
planEvaluation (const DatasetDescription& dataset, EvaluationTask task, bool train_split, std::size_t pair_limit,
                EvaluationPlan& plan, std::string& error);

/** \brief How each shape's input is turned before the methods see it (EvaluationOptions::rotation).
 * \ingroup symmatch
 */
enum class InputRotation
{
  NONE,  //!< not moved
  YAW,   //!< about the library frame's up axis y, by an angle uniform in [0, 2 pi)
  SO3    //!< uniformly over all proper rotations (a uniformly random unit quaternion)
};

/** \brief "none", "yaw" or "so3". */
std::string
inputRotationName (InputRotation rotation);

/** \brief Reads a name of inputRotationName; false (rotation unchanged) for another. */
bool
parseInputRotation (const std::string& name, InputRotation& rotation);

/** \brief The most samples a shape's input may be resampled to: the pairs' nearest-row
 * search costs the square of it.
 */
constexpr std::size_t max_evaluation_samples = 1000000;

/** \brief How an evaluation runs: the methods, their options, the refinement, the noise and
 * the perturbations of the inputs (doc/evaluation.md, "Perturbed inputs").
 * \ingroup symmatch
 */
struct EvaluationOptions
{
  EvaluationTask task = EvaluationTask::MATCH;
  /** \brief The methods, each giving a variant (and a "+zo" variant with zoomout). */
  std::vector<DescriptorMethod> methods;
  /** \brief The descriptors' options; their radii are fractions of sqrt (surface area). */
  DescriptorOptions descriptors;
  /** \brief Also refine every method's map with ZoomOut. */
  bool zoomout = false;
  /** \brief The schedule of ZoomOut; its threads are the threads of each pair's refinement. */
  ZoomOutOptions zoomout_options;
  /** \brief ZoomOut on the mesh Laplacian (true) or on the cloud Laplacian of the input. */
  bool mesh_basis = true;
  /** \brief The inputs are the clouds with the FAUST-N noise (faustNoiseSigma, noiseSeed of
   * noise_seed and the shape's position); errors are still measured on the clean meshes.
   * Noisy inputs are refined on their cloud Laplacian whatever mesh_basis says.
   */
  bool noisy = false;
  std::uint64_t noise_seed = 0;
  /** \brief Each shape's input turned through its centroid by a rotation of its own and
   * moved by a translation of its own (a uniform direction, a length uniform up to twice the
   * input's RMS radius); errors are still measured on the unmoved meshes.
   */
  InputRotation rotation = InputRotation::NONE;
  /** \brief 0: the inputs are the meshes' vertices. Else each input is this many samples of
   * its mesh's surface (sampleSurface with density), each standing for the nearest corner of
   * its triangle, and the errors are measured at every sample of the source. At most
   * max_evaluation_samples. Resampled inputs are refined on their cloud Laplacian whatever
   * mesh_basis says.
   */
  std::size_t resample = 0;
  /** \brief How the samples are spread; uneven needs resample. */
  SurfaceDensity density;
  /** \brief Each source is partial (doc/evaluation.md, "Partial shapes"): only its points
   * that a region of drawPartialRegion of this kind keeps, drawn on its clean mesh; targets
   * stay whole. Errors are measured at the source's kept points, on the target's whole mesh.
   * With ZoomOut on the mesh Laplacian, a partial source's basis is that of the triangles
   * it keeps whole. For SYMMETRY the mirror image is of the partial shape, and errors are
   * measured at the kept points whose partner is kept too.
   */
  PartialKind partial = PartialKind::NONE;
  /** \brief Partial to partial: each target, too, is only the part a region of the same kind
   * keeps (drawn on its clean mesh from the fourth number of its motion generator). Errors
   * are measured at the source's points whose true match the target kept, and only pairs
   * whose overlap (the fraction of the source's measured points that have one) is within
   * [partial_min_overlap, partial_max_overlap] are evaluated. Needs partial.
   */
  bool partial_targets = false;
  /** \brief For a LEARNED method, the largest descriptor distance of a kept match (as
   * EmbeddingCorrespondenceEstimation::setMaxDescriptorDistance, whose correspondences carry
   * its square); a source point whose nearest target descriptor is farther is answered "no
   * match". Measured against which
   * points have a true match (EvaluationVariant::answers); the errors are those of the
   * nearest-descriptor map, every point answered. Infinity: no point is refused.
   */
  float learned_max_distance = std::numeric_limits<float>::infinity ();
  /** \brief The base seed of the rotations, translations, samples and partial regions: shape
   * k draws them from motionSeed (motion_seed, k), whichever pairs are evaluated.
   */
  std::uint64_t motion_seed = 0;
  /** \brief Keep each target's geodesic distances in this folder (empty: no cache). */
  std::string cache_folder;
  /** \brief Threads the pairs run on (0: all cores). */
  int threads = 0;
};

/** \brief The seed of the perturbations of shape shape_index (its position in
 * DatasetDescription::shapes): noiseSeed (base_seed, shape_index) with its bits flipped by
 * a constant, so that a shape's motion and noise of one base seed are different streams.
 */
inline std::uint64_t
motionSeed (std::uint64_t base_seed, std::size_t shape_index)
{
  return noiseSeed (base_seed, shape_index) ^ 0x6d6f74696f6e0000ull;
}

/** \brief False with a one-line reason for an uneven density without resampling, a
 * resampling beyond max_evaluation_samples, a density ratio below 1 or partial shapes for
 * the symmetry task.
 */
bool
checkPerturbation (const EvaluationOptions& options, std::string& error);

/** \brief What options perturb, for the label of a table: "" for nothing, else e.g.
 * " so3 resample 10000 uneven partial cuts", with " seed N" for a motion seed other than 0.
 */
std::string
perturbationLabel (const EvaluationOptions& options);

/** \brief A shape's input as an evaluation gives it to the methods, and what its points
 * stand for on the clean mesh.
 * \ingroup symmatch
 */
struct EvaluationInput
{
  /** \brief The points the methods see. */
  pcl::PointCloud<pcl::PointXYZ> points;
  /** \brief Per point, the mesh vertex it stands for: its own, or for a sample the nearest
   * corner of its triangle. A map's predicted point counts as this vertex.
   */
  std::vector<int> vertex;
  /** \brief The points whose errors are measured when the shape is a source: the vertex of
   * each ground-truth row, or every sample.
   */
  std::vector<int> measured;
  /** \brief Per measured point, its ground-truth row: row i for the i-th, for a sample the
   * row of its vertex (rowOfVertex).
   */
  std::vector<int> measured_rows;
  /** \brief The region the input was cut to (the whole space for a whole input), on the
   * clean mesh's coordinates.
   */
  PartialRegion region;
  /** \brief The rigid motion of the input: points = rotation * p + translation for the
   * unmoved p (the vertices or samples, noisy for faust_n); the identity without rotation.
   */
  Eigen::Matrix3f rotation = Eigen::Matrix3f::Identity ();
  /** \brief The translation of the motion (rotation's). */
  Eigen::Vector3f translation = Eigen::Vector3f::Zero ();
};

/** \brief The input of shape (position shape_index in the dataset) under options: its
 * vertices, or options.resample samples of its surface (drawn from a generator seeded by the
 * first number of Random (motionSeed (options.motion_seed, shape_index))); for a source
 * (as_source) with options.partial, only those of them that the partial region keeps (drawn
 * on the clean mesh from a generator seeded by the third number), and for a target with
 * options.partial_targets those that a region drawn from the fourth number keeps; then with options.noisy
 * the FAUST-N noise (of the mesh's height, noiseSeed (options.noise_seed, shape_index)); then
 * the motion of options.rotation about the centroid of those points (from a generator seeded
 * by the second number). Returns false with a one-line reason (checkPerturbation, a mesh that
 * cannot be sampled or cut, a cut that keeps no measured point); input is then unchanged.
 */
bool
makeEvaluationInput (const DatasetShape& shape, std::size_t shape_index, const EvaluationOptions& options,
                     EvaluationInput& input, std::string& error, bool as_source = false);

/** \brief The overlaps partial to partial pairs are evaluated within
 * (EvaluationOptions::partial_targets).
 */
constexpr double partial_min_overlap = 0.3;
constexpr double partial_max_overlap = 0.9;

/** \brief A method, raw or refined by ZoomOut, and what it measured.
 * \ingroup symmatch
 */
struct EvaluationVariant
{
  /** \brief The method's name, with "+zo" when refined. */
  std::string name;
  /** \brief Position in EvaluationOptions::methods. */
  std::size_t method = 0;
  bool zoomout = false;
  /** \brief Per pair (in the order of the plan): the mean and median error of its points. */
  std::vector<double> pair_means;
  std::vector<double> pair_medians;
  /** \brief The mean over the pairs of pair_means. */
  double mean = 0.0;
  /** \brief The median error over the points of all pairs. */
  double median = 0.0;
  /** \brief accuracyCurve of the errors of all pairs' points. */
  std::vector<double> curve;
  /** \brief Its answers against the truth of which measured points have a match, summed
   * over the pairs: every point is matched, but for a LEARNED method with a finite
   * EvaluationOptions::learned_max_distance.
   */
  MatchAnswers answers;
  /** \brief Seconds of matching (and refining), summed over the pairs. */
  double match_seconds = 0.0;
  /** \brief What a user waits for one pair: both shapes described (and their bases), then
   * matched (and refined).
   */
  double seconds_per_pair = 0.0;
};

/** \brief What an evaluation measured.
 * \ingroup symmatch
 */
struct EvaluationResult
{
  EvaluationTask task = EvaluationTask::MATCH;
  /** \brief The names of the plan's shapes. */
  std::vector<std::string> shape_names;
  /** \brief The pairs evaluated: the plan's, but for partial targets those within the
   * overlaps evaluated.
   */
  std::vector<EvaluationPair> pairs;
  /** \brief Per pair, the fraction of the source's measured points that have a true match
   * in the target's input (1 unless targets are partial).
   */
  std::vector<double> overlaps;
  /** \brief The pairs of the plan, before those outside the overlaps were left out. */
  std::size_t planned_pairs = 0;
  /** \brief Every method, and after each its "+zo" variant when refined. */
  std::vector<EvaluationVariant> variants;
  /** \brief Seconds of each method's descriptors, summed over the shapes. */
  std::vector<double> describe_seconds;
  /** \brief Seconds of the Laplacian bases, summed over the shapes. */
  double basis_seconds = 0.0;
  /** \brief Seconds of the geodesic distances (or of reading them), summed over the targets. */
  double geodesic_seconds = 0.0;
  /** \brief The targets, and how many of them had their distances read from the cache. */
  std::size_t targets = 0;
  std::size_t geodesics_loaded = 0;
};

/** \brief Progress of a stage ("shape descriptors", "mesh Laplacian bases", "pair maps", ...):
 * called with done = 0 when it starts, then as items finish. The calls never overlap, but
 * they may come from the threads that run the pairs.
 */
using EvaluationProgress = std::function<void (const std::string& stage, std::size_t done, std::size_t total)>;

/** \brief Errors of map (from the points of source to the vertices of target) at the
 * source's measured points: errors[i] measures map[source_rows[i]] against truth_rows[i]
 * with measure (the target's). Returns false with a one-line reason when a row is out of
 * range.
 */
bool
pairErrors (const GeodesicError& measure, const std::vector<int>& map, const std::vector<int>& source_rows,
            const std::vector<int>& truth_rows, std::vector<float>& errors, std::string& error);

/** \brief The mean of errors, accumulated in double; NaN for none. */
double
meanError (const std::vector<float>& errors);

/** \brief The median of errors (the upper one of an even count); 0 for none. */
double
medianError (std::vector<float> errors);

/** \brief The thresholds of the accuracy curves: t = 0, 0.0025, ..., 0.25 (101 of them). */
std::vector<double>
accuracyThresholds ();

/** \brief The fraction of errors at most t, for each t of accuracyThresholds (); NaN for no errors. */
std::vector<double>
accuracyCurve (std::vector<float> errors);

/** \brief Evaluates every method of options on the pairs of plan: loads the shapes and makes
 * their inputs (makeEvaluationInput), describes them (and their mirror images, for symmetry), computes their
 * bases when refining, then target by target computes the geodesic distances (so that one
 * shape's are in memory at a time) and measures every pair's maps into it, in parallel.
 * Returns false with a one-line reason naming the shape or pair at the first failure.
 */
bool
evaluateMatches (const DatasetDescription& dataset, const EvaluationPlan& plan, const EvaluationOptions& options,
                 EvaluationResult& result, std::string& error, const EvaluationProgress& progress = nullptr);

/** \brief The result table in Markdown, one row per variant, label naming the dataset: mean
 * error x100 and x1000 (the paper's unit), median x100, seconds per pair.
 */
std::string
evaluationTable (const EvaluationResult& result, const std::string& label);

/** \brief Every pair's mean and median error as CSV, label naming the dataset. */
std::string
evaluationCsv (const EvaluationResult& result, const std::string& label);

/** \brief The accuracy curves as CSV: a threshold and each variant's fraction per line. */
std::string
accuracyCurvesCsv (const EvaluationResult& result);

}  // namespace symmatch
}  // namespace pcl
