#include "common/random.h"
#include <pcl/symmatch/evaluation/evaluation.h>

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <numeric>

// A shape's input as the methods see it: its vertices or samples, cut, noisy and moved as
// the options ask (makeEvaluationInput).

namespace pcl {
namespace symmatch {

namespace {

/** \brief A rotation of kind (not NONE) drawn from random: for SO3 Shoemake's uniformly
 * random unit quaternion, which is never a reflection.
 */
Eigen::Matrix3d
randomRotation (InputRotation kind, Random& random)
{
  if (kind == InputRotation::YAW)
    return Eigen::AngleAxisd (random.uniform (0.0, 2.0 * M_PI), Eigen::Vector3d::UnitY ()).toRotationMatrix ();
  const double u = random.uniform (), first = random.uniform (0.0, 2.0 * M_PI),
               second = random.uniform (0.0, 2.0 * M_PI);
  const Eigen::Quaterniond q (std::sqrt (u) * std::cos (second), std::sqrt (1.0 - u) * std::sin (first),
                              std::sqrt (1.0 - u) * std::cos (first), std::sqrt (u) * std::sin (second));
  return q.normalized ().toRotationMatrix ();
}

/** \brief Turns points through their centroid and moves them, as makeEvaluationInput says;
 * input gets the motion.
 */
void
moveInput (InputRotation kind, Random& random, EvaluationInput& input)
{
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero ();
  for (const pcl::PointXYZ& point : input.points)
    centroid += point.getVector3fMap ().cast<double> ();
  centroid /= double (input.points.size ());
  double second_moment = 0.0;
  for (const pcl::PointXYZ& point : input.points)
    second_moment += (point.getVector3fMap ().cast<double> () - centroid).squaredNorm ();
  const double rms_radius = std::sqrt (second_moment / double (input.points.size ()));
  const Eigen::Matrix3d rotation = randomRotation (kind, random);
  const std::array<double, 3> direction = random.unitVector ();
  const Eigen::Vector3d shift =
      random.uniform (0.0, 2.0 * rms_radius) * Eigen::Vector3d (direction[0], direction[1], direction[2]);
  const Eigen::Vector3d translation = centroid - rotation * centroid + shift;
  for (pcl::PointXYZ& point : input.points)
    point.getVector3fMap () = (rotation * point.getVector3fMap ().cast<double> () + translation).cast<float> ();
  input.rotation = rotation.cast<float> ();
  input.translation = translation.cast<float> ();
}

/** \brief input without the points region does not contain (by their positions before
 * noise and motion, which come after), its measured points renumbered.
 */
bool
keepRegion (const PartialRegion& region, EvaluationInput& input, std::string& error)
{
  EvaluationInput out;
  std::vector<int> position (input.points.size (), -1);
  for (std::size_t i = 0; i < input.points.size (); ++i)
    if (region.contains (input.points[i].getVector3fMap ())) {
      position[i] = int (out.points.size ());
      out.points.push_back (input.points[i]);
      out.vertex.push_back (input.vertex[i]);
    }
  for (std::size_t k = 0; k < input.measured.size (); ++k)
    if (position[input.measured[k]] >= 0) {
      out.measured.push_back (position[input.measured[k]]);
      out.measured_rows.push_back (input.measured_rows[k]);
    }
  if (out.measured.empty ()) {
    error = "the partial region keeps no measured point";
    return false;
  }
  input = std::move (out);
  return true;
}

}  // namespace

std::string
inputRotationName (InputRotation rotation)
{
  return rotation == InputRotation::YAW ? "yaw" : rotation == InputRotation::SO3 ? "so3" : "none";
}

bool
parseInputRotation (const std::string& name, InputRotation& rotation)
{
  for (InputRotation kind : {InputRotation::NONE, InputRotation::YAW, InputRotation::SO3})
    if (name == inputRotationName (kind)) {
      rotation = kind;
      return true;
    }
  return false;
}

bool
checkPerturbation (const EvaluationOptions& options, std::string& error)
{
  if (options.density.uneven && options.resample == 0)
    error = "an uneven density needs resampled inputs";
  else if (options.resample > max_evaluation_samples)
    error = "resampling to " + std::to_string (options.resample) + " points is beyond the " +
            std::to_string (max_evaluation_samples) + " an evaluation takes";
  else if (!(options.density.ratio >= 1.0) || !std::isfinite (options.density.ratio))
    error = "the density ratio must be a finite number of at least 1";
  else if (options.partial_targets && options.task == EvaluationTask::SYMMETRY)
    error = "a symmetry map's target is its source's mirror image: it has no partial target of its own";
  else if (options.partial_targets && options.partial == PartialKind::NONE)
    error = "partial targets need partial sources (a partial kind)";
  else if (std::isnan (options.learned_max_distance) || options.learned_max_distance < 0.0f)
    error = "the largest descriptor distance of a kept match must be a number of at least 0";
  else
    return true;
  return false;
}

std::string
perturbationLabel (const EvaluationOptions& options)
{
  std::string label;
  if (options.rotation != InputRotation::NONE)
    label += " " + inputRotationName (options.rotation);
  if (options.resample > 0)
    label += " resample " + std::to_string (options.resample) + (options.density.uneven ? " uneven" : "");
  if (options.partial != PartialKind::NONE)
    label += std::string (options.partial_targets ? " partial to partial " : " partial ") +
             partialKindName (options.partial);
  if (!label.empty () && options.motion_seed != 0)
    label += " seed " + std::to_string (options.motion_seed);
  return label;
}

bool
makeEvaluationInput (const DatasetShape& shape, std::size_t shape_index, const EvaluationOptions& options,
                     EvaluationInput& input, std::string& error, bool as_source)
{
  if (!checkPerturbation (options, error))
    return false;
  // One stream each for the samples, the motion and the partial region, so that each stays
  // the same whatever the other options are.
  Random shape_random (motionSeed (options.motion_seed, shape_index));
  Random sampling_random (shape_random.next ()), motion_random (shape_random.next ()),
      partial_random (shape_random.next ()), target_random (shape_random.next ());
  EvaluationInput out;
  if (options.resample > 0) {
    const std::vector<int> row_of_vertex = rowOfVertex (shape);
    if (row_of_vertex.empty ()) {
      error = "its rows or vertices give no row to every vertex";
      return false;
    }
    SurfaceSamples samples;
    if (!sampleSurface (shape.vertices, shape.triangles, options.resample, options.density, sampling_random, samples,
                        error))
      return false;
    out.points = std::move (samples.points);
    out.vertex = std::move (samples.nearest_vertex);
    out.measured.resize (out.vertex.size ());
    std::iota (out.measured.begin (), out.measured.end (), 0);
    for (int vertex : out.vertex)
      out.measured_rows.push_back (row_of_vertex[vertex]);
  }
  else {
    out.points = shape.vertices;
    out.vertex.resize (shape.vertices.size ());
    std::iota (out.vertex.begin (), out.vertex.end (), 0);
    out.measured = shape.rows;
    out.measured_rows.resize (shape.rows.size ());
    std::iota (out.measured_rows.begin (), out.measured_rows.end (), 0);
  }
  if (out.points.empty ()) {
    error = "no points to give the methods";
    return false;
  }
  if (options.partial != PartialKind::NONE && (as_source || options.partial_targets)) {
    PartialRegion region;
    if (!drawPartialRegion (shape.vertices, shape.triangles, options.partial,
                            as_source ? partial_random : target_random, region, error) ||
        !keepRegion (region, out, error))
      return false;
    out.region = std::move (region);
  }
  if (options.noisy)
    addGaussianNoise (out.points, faustNoiseSigma (shape.vertices), noiseSeed (options.noise_seed, shape_index));
  if (options.rotation != InputRotation::NONE)
    moveInput (options.rotation, motion_random, out);
  input = std::move (out);
  return true;
}

}  // namespace symmatch
}  // namespace pcl
