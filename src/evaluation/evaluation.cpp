#include "common/random.h"
#include <pcl/symmatch/evaluation/evaluation.h>
#include <pcl/symmatch/geometry/laplace_beltrami.h>
#include <pcl/symmatch/geometry/reflection.h>
#include <pcl/symmatch/matching/nearest_rows.h>
#include <pcl/symmatch/shape_io.h>

#include <Eigen/Geometry>

#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <numeric>

namespace pcl {
namespace symmatch {

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using Clock = std::chrono::steady_clock;

// The accuracy curve: the fraction of points with error at most t, t = 0, 0.0025, ..., 0.25.
constexpr int curve_steps = 100;
constexpr double curve_end = 0.25;

/** \brief One shape as the methods see it (its input, perturbed as asked) and as the
 * measure sees it (the clean mesh and its ground-truth rows).
 */
struct Shape
{
  DatasetShape mesh;
  EvaluationInput input;
  Cloud::Ptr cloud;   // input.points, as the methods take them
  double unit = 1.0;  // sqrt (surface area) of the clean mesh
  LaplacianBasis basis;
  /** \brief With partial sources, the shape's input as a source: the part of it the region
   * keeps (partial_cloud empty when the shape is no source or sources are whole).
   */
  EvaluationInput partial_input;
  Cloud::Ptr partial_cloud;
  LaplacianBasis partial_basis;

  const EvaluationInput&
  sourceInput () const
  {
    return partial_cloud ? partial_input : input;
  }
  const LaplacianBasis&
  sourceBasis () const
  {
    return partial_cloud ? partial_basis : basis;
  }
};

double
secondsSince (Clock::time_point start)
{
  return std::chrono::duration<double> (Clock::now () - start).count ();
}

/** \brief Loads the plan's shapes and makes their inputs. */
bool
loadShapes (const DatasetDescription& dataset, const EvaluationPlan& plan, const EvaluationOptions& options,
            std::vector<Shape>& shapes, std::string& error)
{
  shapes.resize (plan.shapes.size ());
  for (std::size_t i = 0; i < shapes.size (); ++i) {
    Shape& shape = shapes[i];
    if (!loadDatasetShape (dataset, plan.shapes[i], shape.mesh, error))
      return false;
    if (options.task == EvaluationTask::SYMMETRY && shape.mesh.symmetry_rows.size () != shape.mesh.rows.size ()) {
      error = "shape " + shape.mesh.name + " has no symmetry rows";
      return false;
    }
    if (!makeEvaluationInput (shape.mesh, plan.shapes[i], options, shape.input, error)) {
      error = "shape " + shape.mesh.name + ": " + error;
      return false;
    }
    shape.cloud = std::make_shared<Cloud> (shape.input.points);
    shape.unit = std::sqrt (surfaceArea (shape.mesh.vertices, shape.mesh.triangles));
    const bool source = std::any_of (plan.pairs.begin (), plan.pairs.end (),
                                     [i] (const EvaluationPair& pair) { return pair.source == i; });
    if (options.partial != PartialKind::NONE && source) {
      if (!makeEvaluationInput (shape.mesh, plan.shapes[i], options, shape.partial_input, error, true)) {
        error = "shape " + shape.mesh.name + " (partial): " + error;
        return false;
      }
      shape.partial_cloud = std::make_shared<Cloud> (shape.partial_input.points);
    }
  }
  return true;
}

/** \brief The descriptors of a shape's input (its partial one, with partial), or of its
 * mirror image. Descriptor radii are of the whole shape's size: the baselines are given what
 * a partial input alone would not tell them.
 */
bool
describeShape (DescriptorMethod method, const Shape& shape, bool mirror, bool partial, const DescriptorOptions& options,
               Eigen::MatrixXf& rows, std::string& error)
{
  const Cloud::Ptr& cloud = partial ? shape.partial_cloud : shape.cloud;
  if (!mirror)
    return describePoints (method, cloud, shape.unit, options, rows, error);
  const auto reflected = std::make_shared<Cloud> ();
  if (!reflectThroughCentroid (*cloud, 0, *reflected)) {
    error = "the cloud has no finite point";
    return false;
  }
  return describePoints (method, reflected, shape.unit, options, rows, error);
}

/** \brief The Laplacian basis of the part of mesh that a partial input keeps, its points being
 * mesh vertices: of the triangles whose three corners are kept. A kept vertex in no such
 * triangle (a corner whose triangles the cut all crosses) stands for no surface: it takes the
 * basis row of the nearest vertex that is in one, and a mass of 1e-6 of the mean, so that it
 * is matched but does not weigh in the spectral fit.
 */
bool
keptMeshBasis (const DatasetShape& mesh, const EvaluationInput& input, int count, LaplacianBasis& basis,
               std::string& error)
{
  std::vector<int> point_of_vertex (mesh.vertices.size (), -1);
  for (std::size_t i = 0; i < input.vertex.size (); ++i)
    point_of_vertex[std::size_t (input.vertex[i])] = int (i);
  std::vector<int> local (input.points.size (), -1);
  Cloud kept;
  std::vector<Eigen::Vector3i> triangles;
  for (const Eigen::Vector3i& triangle : mesh.triangles) {
    Eigen::Vector3i corners;
    for (int c = 0; c < 3; ++c)
      corners[c] = point_of_vertex[std::size_t (triangle[c])];
    if ((corners.array () < 0).any ())
      continue;
    for (int c = 0; c < 3; ++c) {
      int& index = local[std::size_t (corners[c])];
      if (index < 0) {
        index = int (kept.size ());
        kept.push_back (input.points[std::size_t (corners[c])]);
      }
      corners[c] = index;
    }
    triangles.push_back (corners);
  }
  LaplacianBasis part;
  if (!computeShapeBasis (kept, triangles, count, part, error))
    return false;
  const Eigen::Index n = Eigen::Index (input.points.size ());
  basis.eigenvalues = part.eigenvalues;
  basis.eigenvectors.resize (n, part.eigenvectors.cols ());
  basis.mass.resize (n);
  const double negligible = 1e-6 * part.mass.mean ();
  for (Eigen::Index i = 0; i < n; ++i) {
    int row = local[std::size_t (i)];
    double mass = row >= 0 ? part.mass[row] : negligible;
    if (row < 0) {
      float nearest = std::numeric_limits<float>::infinity ();
      for (std::size_t k = 0; k < kept.size (); ++k) {
        const float d = (kept[k].getVector3fMap () - input.points[std::size_t (i)].getVector3fMap ()).squaredNorm ();
        if (d < nearest) {
          nearest = d;
          row = int (k);
        }
      }
    }
    basis.eigenvectors.row (i) = part.eigenvectors.row (row);
    basis.mass[i] = mass;
  }
  return true;
}

/** \brief The errors of map (from source's input points to target's) at source's measured
 * points, against the target's truth_rows: the predicted points as the vertices they stand
 * for, the truth of each measured point that of its row.
 */
bool
measurePair (const GeodesicError& measure, const std::vector<int>& map, const EvaluationInput& source,
             const EvaluationInput& target, const std::vector<int>& truth_rows, const std::vector<bool>& surviving,
             std::vector<float>& errors, std::string& error)
{
  // A point of the map outside the target stays so (-1), for the measure to refuse.
  std::vector<int> predicted (map.size (), -1);
  for (std::size_t i = 0; i < map.size (); ++i)
    if (map[i] >= 0 && std::size_t (map[i]) < target.vertex.size ())
      predicted[i] = target.vertex[map[i]];
  std::vector<int> measured, truth;
  for (std::size_t i = 0; i < source.measured.size (); ++i)
    if (surviving[i]) {
      measured.push_back (source.measured[i]);
      truth.push_back (truth_rows[source.measured_rows[i]]);
    }
  return pairErrors (measure, predicted, measured, truth, errors, error);
}

/** \brief Per measured point of source, whether its true match (the vertex of truth_rows of
 * its row on target_mesh) is in the target's input: whether the target's region contains it.
 */
std::vector<bool>
survivingPoints (const EvaluationInput& source, const EvaluationInput& target, const DatasetShape& target_mesh,
                 const std::vector<int>& truth_rows)
{
  std::vector<bool> surviving (source.measured.size (), true);
  if (target.region.planes.empty () && target.region.holes.empty ())
    return surviving;
  for (std::size_t i = 0; i < surviving.size (); ++i) {
    const int vertex = truth_rows[std::size_t (source.measured_rows[i])];
    surviving[i] = vertex >= 0 && std::size_t (vertex) < target_mesh.vertices.size () &&
                   target.region.contains (target_mesh.vertices[std::size_t (vertex)].getVector3fMap ());
  }
  return surviving;
}

/** \brief printf's text of format and its arguments. */
std::string
formatted (const char* format, ...)
{
  std::va_list arguments, again;
  va_start (arguments, format);
  va_copy (again, arguments);
  const int size = std::vsnprintf (nullptr, 0, format, arguments);
  va_end (arguments);
  std::string text (std::size_t (std::max (size, 0)) + 1, '\0');
  std::vsnprintf (&text[0], text.size (), format, again);
  va_end (again);
  text.pop_back ();
  return text;
}

}  // namespace

std::string
evaluationTaskName (EvaluationTask task)
{
  return task == EvaluationTask::SYMMETRY ? "symmetry" : "match";
}

std::vector<std::pair<std::size_t, std::size_t>>
spreadPairs (const std::vector<std::pair<std::size_t, std::size_t>>& pairs, std::size_t count)
{
  if (count == 0 || pairs.size () <= count)
    return pairs;
  std::vector<std::pair<std::size_t, std::size_t>> spread;
  for (std::size_t k = 0; k < count; ++k)
    spread.push_back (pairs[k * pairs.size () / count]);
  return spread;
}

bool
planEvaluation (const DatasetDescription& dataset, EvaluationTask task, bool train_split, std::size_t pair_limit,
                EvaluationPlan& plan, std::string& error)
{
  const bool symmetry = task == EvaluationTask::SYMMETRY;
  if (symmetry && !dataset.has_symmetry) {
    error = dataset.name + " has no symmetry ground truth (.sym.vts files)";
    return false;
  }
  // The pairs of a split are the test pairs of a description whose test shapes are that split.
  DatasetDescription evaluated = dataset;
  if (train_split)
    evaluated.test = dataset.train;
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  if (symmetry)
    for (std::size_t s : evaluated.test)
      pairs.emplace_back (s, s);
  else
    pairs = testPairs (evaluated);
  pairs = spreadPairs (pairs, pair_limit);
  if (pairs.empty ()) {
    error = dataset.name + " has no " + (train_split ? "train" : "test") + " " + (symmetry ? "shapes" : "pairs");
    return false;
  }
  EvaluationPlan out;
  for (const auto& pair : pairs)
    for (std::size_t id : {pair.first, pair.second})
      if (std::find (out.shapes.begin (), out.shapes.end (), id) == out.shapes.end ())
        out.shapes.push_back (id);
  const auto position = [&] (std::size_t id) {
    return std::size_t (std::find (out.shapes.begin (), out.shapes.end (), id) - out.shapes.begin ());
  };
  for (const auto& pair : pairs)
    out.pairs.push_back ({position (pair.first), position (pair.second)});
  plan = std::move (out);
  return true;
}

bool
pairErrors (const GeodesicError& measure, const std::vector<int>& map, const std::vector<int>& source_rows,
            const std::vector<int>& truth_rows, std::vector<float>& errors, std::string& error)
{
  std::vector<int> predicted (source_rows.size ());
  for (std::size_t i = 0; i < source_rows.size (); ++i) {
    if (source_rows[i] < 0 || std::size_t (source_rows[i]) >= map.size ()) {
      error = "source row " + std::to_string (i) + " names no point of the map (" + std::to_string (map.size ()) +
              " points)";
      return false;
    }
    predicted[i] = map[source_rows[i]];
  }
  return measure.evaluate (predicted, truth_rows, errors, error);
}

double
meanError (const std::vector<float>& errors)
{
  return std::accumulate (errors.begin (), errors.end (), 0.0) / double (errors.size ());
}

double
medianError (std::vector<float> errors)
{
  if (errors.empty ())
    return 0.0;
  const auto middle = errors.begin () + errors.size () / 2;
  std::nth_element (errors.begin (), middle, errors.end ());
  return *middle;
}

std::vector<double>
accuracyThresholds ()
{
  std::vector<double> thresholds (curve_steps + 1);
  for (int k = 0; k <= curve_steps; ++k)
    thresholds[k] = curve_end * k / curve_steps;
  return thresholds;
}

std::vector<double>
accuracyCurve (std::vector<float> errors)
{
  std::sort (errors.begin (), errors.end ());
  std::vector<double> fraction (curve_steps + 1);
  for (int k = 0; k <= curve_steps; ++k) {
    const float threshold = float (curve_end * k / curve_steps);
    fraction[k] = double (std::upper_bound (errors.begin (), errors.end (), threshold) - errors.begin ()) /
                  double (errors.size ());
  }
  return fraction;
}

bool
evaluateMatches (const DatasetDescription& dataset, const EvaluationPlan& plan, const EvaluationOptions& options,
                 EvaluationResult& result, std::string& error, const EvaluationProgress& progress)
{
  const auto report = [&] (const std::string& stage, std::size_t done, std::size_t total) {
    if (progress)
      progress (stage, done, total);
  };
  if (plan.pairs.empty () || options.methods.empty ()) {
    error = plan.pairs.empty () ? "no pairs to evaluate" : "no methods to evaluate";
    return false;
  }
  for (const EvaluationPair& pair : plan.pairs)
    if (pair.source >= plan.shapes.size () || pair.target >= plan.shapes.size ()) {
      error = "a pair names no shape of the plan";
      return false;
    }
  if (!checkPerturbation (options, error))
    return false;
  const bool symmetry = options.task == EvaluationTask::SYMMETRY;
  const std::vector<DescriptorMethod>& methods = options.methods;
  std::vector<Shape> shapes;
  if (!loadShapes (dataset, plan, options, shapes, error))
    return false;
  EvaluationResult out;
  out.task = options.task;
  out.planned_pairs = plan.pairs.size ();
  // Per pair, which of the source's measured points have a true match in the target's
  // input; partial to partial, the pairs of too little or too much overlap are left out.
  std::vector<EvaluationPair> jobs;
  std::vector<std::vector<bool>> surviving;
  for (const EvaluationPair& pair : plan.pairs) {
    const Shape& source = shapes[pair.source];
    const Shape& target = shapes[pair.target];
    // A symmetry map's target is the source's own mirror image: its partner must be kept.
    std::vector<bool> kept = survivingPoints (source.sourceInput (), symmetry ? source.sourceInput () : target.input,
                                              target.mesh, symmetry ? target.mesh.symmetry_rows : target.mesh.rows);
    const double overlap =
        kept.empty () ? 0.0 : double (std::count (kept.begin (), kept.end (), true)) / double (kept.size ());
    if (options.partial_targets && !(overlap >= partial_min_overlap && overlap <= partial_max_overlap))
      continue;
    jobs.push_back (pair);
    surviving.push_back (std::move (kept));
    out.overlaps.push_back (overlap);
  }
  if (jobs.empty ()) {
    error = "no pair has an overlap within [" + formatted ("%.1f", partial_min_overlap) + ", " +
            formatted ("%.1f", partial_max_overlap) + "]";
    return false;
  }
  out.pairs = jobs;
  for (const Shape& shape : shapes)
    out.shape_names.push_back (shape.mesh.name);

  // What every method needs of each shape: descriptors (and a basis). descriptors[m][s]:
  // method m on shape s; for symmetry, mirror_descriptors on its mirror.
  std::vector<std::vector<Eigen::MatrixXf>> descriptors (methods.size ()), mirror_descriptors (methods.size ()),
      partial_descriptors (methods.size ());
  out.describe_seconds.assign (methods.size (), 0.0);
  report ("shape descriptors", 0, methods.size () * shapes.size ());
  for (std::size_t m = 0; m < methods.size (); ++m) {
    descriptors[m].resize (shapes.size ());
    mirror_descriptors[m].resize (symmetry ? shapes.size () : 0);
    partial_descriptors[m].resize (shapes.size ());
    for (std::size_t s = 0; s < shapes.size (); ++s) {
      const Clock::time_point start = Clock::now ();
      if (!describeShape (methods[m], shapes[s], false, false, options.descriptors, descriptors[m][s], error) ||
          (symmetry && !describeShape (methods[m], shapes[s], true, bool (shapes[s].partial_cloud), options.descriptors,
                                       mirror_descriptors[m][s], error)) ||
          (shapes[s].partial_cloud && !describeShape (methods[m], shapes[s], false, true, options.descriptors,
                                                      partial_descriptors[m][s], error))) {
        error = descriptorMethodName (methods[m]) + ", shape " + shapes[s].mesh.name + ": " + error;
        return false;
      }
      out.describe_seconds[m] += secondsSince (start);
      report ("shape descriptors", m * shapes.size () + s + 1, methods.size () * shapes.size ());
    }
  }
  if (options.zoomout) {
    // A rigid motion keeps the mesh Laplacian, and a partial source has the part of the mesh
    // it keeps; noisy or resampled inputs are clouds.
    const bool mesh_basis = options.mesh_basis && !options.noisy && options.resample == 0;
    const std::string stage = std::string (mesh_basis ? "mesh" : "cloud") + " Laplacian bases";
    const int count = options.zoomout_options.k_end;
    report (stage, 0, shapes.size ());
    for (std::size_t s = 0; s < shapes.size (); ++s) {
      const Clock::time_point start = Clock::now ();
      Shape& shape = shapes[s];
      const bool whole = !options.partial_targets;
      if (!(mesh_basis && !whole
                ? keptMeshBasis (shape.mesh, shape.input, count, shape.basis, error)
                : computeShapeBasis (*shape.cloud, mesh_basis ? shape.mesh.triangles : std::vector<Eigen::Vector3i> (),
                                     count, shape.basis, error)) ||
          (shape.partial_cloud &&
           !(mesh_basis ? keptMeshBasis (shape.mesh, shape.partial_input, count, shape.partial_basis, error)
                        : computeShapeBasis (*shape.partial_cloud, {}, count, shape.partial_basis, error)))) {
        error = "shape " + shapes[s].mesh.name + ": " + error;
        return false;
      }
      out.basis_seconds += secondsSince (start);
      report (stage, s + 1, shapes.size ());
    }
  }

  std::vector<EvaluationVariant>& variants = out.variants;
  for (std::size_t m = 0; m < methods.size (); ++m)
    for (bool zoomout : {false, true})
      if (!zoomout || options.zoomout) {
        EvaluationVariant variant;
        variant.name = descriptorMethodName (methods[m]) + (zoomout ? "+zo" : "");
        variant.method = m;
        variant.zoomout = zoomout;
        variant.pair_means.assign (jobs.size (), 0.0);
        variant.pair_medians.assign (jobs.size (), 0.0);
        variants.push_back (std::move (variant));
      }

  // Target by target, so that one shape's distances are in memory at a time.
  std::vector<std::vector<float>> job_errors (jobs.size () * variants.size ());
  const std::string stage = symmetry ? "shape maps" : "pair maps";
  const std::size_t tasks_total = jobs.size () * methods.size ();
  report (stage, 0, tasks_total);
  std::size_t done = 0;
  for (std::size_t t = 0; t < shapes.size (); ++t) {
    std::vector<std::size_t> into;
    for (std::size_t j = 0; j < jobs.size (); ++j)
      if (jobs[j].target == t)
        into.push_back (j);
    if (into.empty ())
      continue;
    const DatasetShape& target = shapes[t].mesh;
    const std::vector<int>& truth_rows = symmetry ? target.symmetry_rows : target.rows;
    const Clock::time_point start = Clock::now ();
    GeodesicError measure;
    const std::string cache_path =
        options.cache_folder.empty ()
            ? ""
            : (std::filesystem::path (options.cache_folder) /
               (dataset.name + "_" + target.name + (symmetry ? "_symmetry" : "") + ".geodesics"))
                  .string ();
    if (!measure.computeCached (target.vertices, target.triangles, truth_rows, cache_path, error)) {
      error = "shape " + target.name + ": " + error;
      return false;
    }
    out.geodesic_seconds += secondsSince (start);
    out.geodesics_loaded += measure.wasLoaded ();
    ++out.targets;

    const int tasks = int (into.size () * methods.size ());
    std::string failure;
    const int threads = options.threads;
#pragma omp parallel for schedule(dynamic) num_threads(threads > 0 ? threads : omp_get_max_threads())
    for (int task_index = 0; task_index < tasks; ++task_index) {
      const std::size_t j = into[std::size_t (task_index) / methods.size ()];
      const std::size_t m = std::size_t (task_index) % methods.size ();
      const Shape& source = shapes[jobs[j].source];
      std::string job_error;
      const Clock::time_point job_start = Clock::now ();
      std::vector<int> map;
      const Eigen::MatrixXf& from =
          source.partial_cloud ? partial_descriptors[m][jobs[j].source] : descriptors[m][jobs[j].source];
      const Eigen::MatrixXf& to = symmetry ? mirror_descriptors[m][t] : descriptors[m][t];
      nearestRows (from, to, map);
      // The answers: a learned match farther than the largest distance is "no match".
      std::vector<int> answered (source.sourceInput ().measured.size ()), partner (answered.size ());
      const bool refuses = methods[m] == DescriptorMethod::LEARNED && std::isfinite (options.learned_max_distance);
      for (std::size_t i = 0; i < answered.size (); ++i) {
        const int point = source.sourceInput ().measured[i];
        const int match = map[std::size_t (point)];
        answered[i] =
            refuses && (from.row (point) - to.row (match)).norm () > options.learned_max_distance ? no_match : match;
        partner[i] = surviving[j][i] ? 0 : no_match;
      }
      const MatchAnswers answers = countMatchAnswers (answered, partner);
      for (std::size_t v = 0; v < variants.size (); ++v) {
        if (variants[v].method != m)
          continue;
        std::vector<float>& errors = job_errors[j * variants.size () + v];
        // The refined variant follows the raw one: it refines the map the raw one measured.
        const bool refined =
            !variants[v].zoomout || zoomOut (source.sourceBasis (), symmetry ? source.sourceBasis () : shapes[t].basis,
                                             options.zoomout_options, map, job_error);
        const double job_seconds = secondsSince (job_start);
        if (!refined ||
            !measurePair (measure, map, source.sourceInput (), symmetry ? source.sourceInput () : shapes[t].input,
                          truth_rows, surviving[j], errors, job_error)) {
#pragma omp critical
          if (failure.empty ())
            failure = source.mesh.name + " -> " + target.name + ": " + job_error;
          continue;
        }
#pragma omp critical
        {
          variants[v].match_seconds += job_seconds;
          MatchAnswers& sum = variants[v].answers;
          sum.matched_with_partner += answers.matched_with_partner;
          sum.unmatched_with_partner += answers.unmatched_with_partner;
          sum.matched_without_partner += answers.matched_without_partner;
          sum.unmatched_without_partner += answers.unmatched_without_partner;
          variants[v].pair_means[j] = meanError (errors);
          variants[v].pair_medians[j] = medianError (errors);
        }
      }
#pragma omp critical
      report (stage, ++done, tasks_total);
    }
    if (!failure.empty ()) {
      error = failure;
      return false;
    }
  }

  // What a user waits for one pair: both shapes described (and their bases), then matched
  // (and refined); descriptors and bases use all threads, matching one.
  // With partial sources every shape was described whole and partial: one of each per pair.
  const double shapes_per_job = symmetry || options.partial != PartialKind::NONE ? 1.0 : 2.0;
  for (std::size_t v = 0; v < variants.size (); ++v) {
    EvaluationVariant& variant = variants[v];
    std::vector<float> errors;
    for (std::size_t j = 0; j < jobs.size (); ++j) {
      std::vector<float>& pair_errors = job_errors[j * variants.size () + v];
      errors.insert (errors.end (), pair_errors.begin (), pair_errors.end ());
      std::vector<float> ().swap (pair_errors);
    }
    variant.mean =
        std::accumulate (variant.pair_means.begin (), variant.pair_means.end (), 0.0) / double (jobs.size ());
    variant.median = medianError (errors);
    variant.curve = accuracyCurve (std::move (errors));
    const double per_shape = out.describe_seconds[variant.method] / double (shapes.size ()) * (symmetry ? 2.0 : 1.0);
    variant.seconds_per_pair = shapes_per_job * per_shape + variant.match_seconds / double (jobs.size ()) +
                               (variant.zoomout ? shapes_per_job * out.basis_seconds / double (shapes.size ()) : 0.0);
  }
  result = std::move (out);
  return true;
}

std::string
evaluationTable (const EvaluationResult& result, const std::string& label)
{
  const bool symmetry = result.task == EvaluationTask::SYMMETRY;
  const std::string task = evaluationTaskName (result.task);
  // Where some points have no true match, how the methods' answers fare against that truth.
  const bool answers = std::any_of (result.variants.begin (), result.variants.end (), [] (const EvaluationVariant& v) {
    return v.answers.matched_without_partner + v.answers.unmatched_without_partner > 0;
  });
  std::string table = std::string ("\n| dataset | task | method | ") + (symmetry ? "shapes" : "pairs") +
                      " | mean x100 | paper unit (x1000) | median x100 | s per " + (symmetry ? "shape" : "pair") +
                      (answers ? " | matches kept | precision | recall" : "") +
                      " |\n|---|---|---|---|---|---|---|---|" + (answers ? "---|---|---|" : "") + "\n";
  for (const EvaluationVariant& variant : result.variants) {
    table += formatted ("| %s | %s | %s | %zu | %.2f | %.1f | %.2f | %.2f |", label.c_str (), task.c_str (),
                        variant.name.c_str (), result.pairs.size (), 100.0 * variant.mean, 1000.0 * variant.mean,
                        100.0 * variant.median, variant.seconds_per_pair);
    const MatchAnswers& a = variant.answers;
    const std::size_t all =
        a.matched_with_partner + a.matched_without_partner + a.unmatched_with_partner + a.unmatched_without_partner;
    if (answers)
      table += formatted (" %.3f | %.3f | %.3f |",
                          all ? double (a.matched_with_partner + a.matched_without_partner) / double (all) : 0.0,
                          a.precision (), a.recall ());
    table += "\n";
  }
  return table;
}

std::string
evaluationCsv (const EvaluationResult& result, const std::string& label)
{
  const std::string task = evaluationTaskName (result.task);
  std::string csv = "dataset,task,method,source,target,mean_error,median_error\n";
  for (const EvaluationVariant& variant : result.variants)
    for (std::size_t j = 0; j < result.pairs.size (); ++j)
      csv += label + "," + task + "," + variant.name + "," + result.shape_names[result.pairs[j].source] + "," +
             result.shape_names[result.pairs[j].target] + "," + std::to_string (variant.pair_means[j]) + "," +
             std::to_string (variant.pair_medians[j]) + "\n";
  return csv;
}

std::string
accuracyCurvesCsv (const EvaluationResult& result)
{
  std::string curve = "threshold";
  for (const EvaluationVariant& variant : result.variants)
    curve += "," + variant.name;
  curve += "\n";
  const std::vector<double> thresholds = accuracyThresholds ();
  for (std::size_t k = 0; k < thresholds.size (); ++k) {
    curve += std::to_string (thresholds[k]);
    for (const EvaluationVariant& variant : result.variants)
      curve += "," + std::to_string (variant.curve[k]);
    curve += "\n";
  }
  return curve;
}

}  // namespace symmatch
}  // namespace pcl
