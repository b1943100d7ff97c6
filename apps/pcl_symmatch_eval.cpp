// Evaluates shape matching or self-symmetry on a benchmark: every test pair (or shape), one
// or more methods, mean area-normalised geodesic error, accuracy curves (doc/evaluation.md).
#include "support/inputs.h"
#include "support/options.h"
#include "support/outputs.h"
#include "support/progress_bar.h"
#include "support/zoomout_refinement.h"

#include <pcl/symmatch/data/dataset.h>
#include <pcl/symmatch/default_model.h>
#include <pcl/symmatch/evaluation/evaluation.h>
#include <pcl/symmatch/visualization/svg_plot.h>

#include <pcl/console/parse.h>
#include <pcl/console/print.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <numeric>

using namespace pcl::console;
using namespace pcl::symmatch;

namespace {

void
printUsage (const char* program)
{
  print_info ("Usage: %s [options]\n"
              "Measures the mean geodesic error of shape matching (every ordered pair of test shapes) or\n"
              "self-symmetry (every test shape) on a benchmark, for one or more methods.\n"
              "  -data DIR            folder holding faust_r/, faust_a/, scape_a/ (default: $SYMMATCH_DATA)\n"
              "  -dataset NAME        faust_r (default), faust_n (faust_r's test clouds with noise), faust_a,\n"
              "                       scape_a\n"
              "  -folder DIR          instead of -data/-dataset: your own data in the same form\n"
              "  -task T              match (default) or symmetry\n"
              "  -method LIST         comma-separated: learned (default), fpfh, shot, trivial\n"
              "  -model FILE          model of the learned method (default: %s;\n"
              "                       with -task symmetry, %s)\n"
              "  -aligned             the shapes stand as the model's training shapes did: the learned\n"
              "                       method keeps their axes (a -frame principal model otherwise\n"
              "                       finds each shape's frame itself)\n"
              "  -vote                the learned method chooses each shape's turn by the vote of 1024\n"
              "                       of its points rather than 512 (a model file of version 3;\n"
              "                       doc/training.md)\n"
              "%s"
              "  -normal_radius F     normal estimation radius for fpfh and shot, as a fraction of\n"
              "                       sqrt (surface area) (default 0.03)\n"
              "  -fpfh_radius F       FPFH radius, same unit (default 0.2)\n"
              "  -shot_radius F       SHOT radius, same unit (default 0.15)\n"
              "%s"
              "%s"
              "  -zoomout_basis B     mesh (default) or cloud: the Laplacian ZoomOut uses; faust_n and\n"
              "                       -resample are always refined on their clouds, a -partial source on\n"
              "                       the mesh it keeps\n"
              "  -noise_seed N        base seed of faust_n's noise (default 0)\n"
              "  -rotate R            none (default), yaw or so3: turn each input through its centroid about\n"
              "                       y (yaw) or uniformly (so3), and move it up to twice its RMS radius\n"
              "  -resample N          each input is N area-weighted random samples of its mesh (0, the\n"
              "                       default: the vertices); errors are measured at every source sample;\n"
              "                       ZoomOut refines resampled inputs on their cloud Laplacian\n"
              "  -density D           uniform (default) or uneven: with -resample, a density 10x higher one\n"
              "                       RMS radius ahead of the centroid than behind it, along a random direction\n"
              "  -partial P           none (default), cuts, two_cuts or holes: each source is only the part of\n"
              "                       it that one or two random planes keep (50-90 %% of its surface), or\n"
              "                       without 3 to 5 balls (10-40 %%); targets stay whole (symmetry: the\n"
              "                       mirror image is of the part, errors where the partner is kept)\n"
              "  -partial_targets     with -partial: partial to partial, each target cut too (by a region of\n"
              "                       its own); pairs of 30-90 %% overlap, errors where a true match is kept\n"
              "  -max_distance F      learned matches farther apart in descriptor space answer \"no match\";\n"
              "                       their precision and recall are reported (default: every point matched)\n"
              "  -no_match            -max_distance of the default model's measured threshold\n"
              "  -motion_seed N       base seed of the rotations, translations, samples and cuts (default 0)\n"
              "  -split S             test (default) or train: the shapes evaluated\n"
              "  -pairs N             only N of the pairs (or shapes), evenly spread over the list\n"
              "  -cache DIR           keep each test shape's geodesic distances in DIR\n"
              "  -csv FILE            per-pair errors\n"
              "  -curve FILE          accuracy curves (fraction of points with error <= t) as CSV\n"
              "  -svg FILE            the accuracy curves as an SVG plot\n"
              "  -threads N           threads (default: all cores)\n"
              "  -h                   this help\n"
              "Errors are geodesic distances on the target divided by sqrt (its area); the table gives\n"
              "them x100 and x1000 (the unit of the paper's tables).\n",
              program, program::defaultModelText (getDefaultModelPath ()).c_str (),
              program::defaultModelText (getDefaultSymmetryModelPath ()).c_str (), program::averaging_usage,
              program::zoomout_usage, program::zoomout_partial_usage);
}

/** \brief The items of a comma-separated list; false for an empty one. */
bool
splitList (const std::string& list, std::vector<std::string>& items)
{
  std::size_t start = 0;
  for (std::size_t comma = list.find (',');; comma = list.find (',', start)) {
    items.push_back (list.substr (start, comma == std::string::npos ? std::string::npos : comma - start));
    if (items.back ().empty ())
      return false;
    if (comma == std::string::npos)
      return true;
    start = comma + 1;
  }
}

/** \brief Reads -method's list into methods; false with a one-line error. */
bool
readMethods (const std::string& list, std::vector<DescriptorMethod>& methods)
{
  std::vector<std::string> names;
  if (!splitList (list, names)) {
    print_error ("-method wants a comma-separated list of learned, fpfh, shot, trivial\n");
    return false;
  }
  for (const std::string& name : names) {
    DescriptorMethod method;
    if (!parseDescriptorMethod (name, method)) {
      print_error ("unknown method '%s' (expected learned, fpfh, shot or trivial)\n", name.c_str ());
      return false;
    }
    methods.push_back (method);
  }
  return true;
}

/** \brief Reads -rotate, -resample, -density, -partial and -motion_seed into evaluation
 * (whose task is set); false with a one-line error.
 */
bool
readPerturbation (int argc, char** argv, EvaluationOptions& evaluation)
{
  std::string rotation = "none", density = "uniform", partial = "none";
  int resample = 0, motion_seed = 0;
  if (!program::readChoice (argc, argv, "-rotate", {"none", "yaw", "so3"}, rotation) ||
      !program::readChoice (argc, argv, "-density", {"uniform", "uneven"}, density) ||
      !program::readChoice (argc, argv, "-partial", {"none", "cuts", "two_cuts", "holes"}, partial) ||
      !program::readOption (argc, argv, "-resample", 0, int (max_evaluation_samples), resample) ||
      !program::readOption (argc, argv, "-motion_seed", 0, motion_seed))
    return false;
  if (find_argument (argc, argv, "-density") >= 0 && resample == 0) {
    print_error ("-density needs -resample N: without it the inputs are the meshes' own vertices\n");
    return false;
  }
  parseInputRotation (rotation, evaluation.rotation);
  parsePartialKind (partial, evaluation.partial);
  evaluation.partial_targets = find_switch (argc, argv, "-partial_targets");
  if (!program::readMaxDistance (argc, argv, evaluation.learned_max_distance))
    return false;
  evaluation.resample = std::size_t (resample);
  evaluation.density.uneven = density == "uneven";
  evaluation.motion_seed = std::uint64_t (motion_seed);
  std::string error;
  if (!checkPerturbation (evaluation, error)) {
    print_error ("%s\n", error.c_str ());
    return false;
  }
  return true;
}

/** \brief Writes the per-pair CSV, the curves and their plot where asked (empty path: not
 * asked); false with a one-line error.
 */
bool
writeFiles (const EvaluationResult& result, const std::string& label, const std::string& csv_path,
            const std::string& curve_path, const std::string& svg_path)
{
  for (const auto& [path, text] :
       {std::pair (csv_path, evaluationCsv (result, label)), std::pair (curve_path, accuracyCurvesCsv (result))}) {
    if (path.empty ())
      continue;
    if (!program::writeTextFile (path, text))
      return false;
    print_info ("wrote %s\n", path.c_str ());
  }
  if (svg_path.empty ())
    return true;
  SvgPlot plot (label + " " + evaluationTaskName (result.task) + ": accuracy", "geodesic error / sqrt (area)",
                "fraction of points");
  plot.setYRange (0.0, 1.0);
  const std::vector<double> thresholds = accuracyThresholds ();
  for (const EvaluationVariant& variant : result.variants)
    plot.addCurve (variant.name, thresholds, variant.curve);
  std::string error;
  if (!plot.save (svg_path, error)) {
    print_error ("%s\n", error.c_str ());
    return false;
  }
  print_info ("wrote %s\n", svg_path.c_str ());
  return true;
}

}  // namespace

int
main (int argc, char** argv)
{
  std::vector<std::string> files;
  const std::vector<std::string> options = {
      "-data",        "-dataset",     "-folder",        "-task",       "-method",        "-model",    "-normal_radius",
      "-fpfh_radius", "-shot_radius", "-zoomout_basis", "-noise_seed", "-rotate",        "-resample", "-density",
      "-motion_seed", "-split",       "-pairs",         "-cache",      "-csv",           "-curve",    "-svg",
      "-threads",     "-partial",     "-max_distance",  "-average",    "-average_points"};
  const int status = program::parseArguments (
      argc, argv, program::withZoomOutOptions (options),
      {"-zoomout", "-zoomout_both_ways", "-zoomout_partial", "-aligned", "-vote", "-partial_targets", "-no_match"}, 0,
      "no file arguments", printUsage, files);
  if (status >= 0)
    return status;

  std::string task = "match", split = "test", method_list = "learned", basis_kind = "mesh";
  std::string csv_path, curve_path, svg_path;
  EvaluationOptions evaluation;
  if (!program::readChoice (argc, argv, "-task", {"match", "symmetry"}, task) ||
      !program::readChoice (argc, argv, "-split", {"test", "train"}, split) ||
      !program::readChoice (argc, argv, "-zoomout_basis", {"mesh", "cloud"}, basis_kind))
    return 1;
  evaluation.task = task == "symmetry" ? EvaluationTask::SYMMETRY : EvaluationTask::MATCH;
  std::string model_path = task == "symmetry" ? getDefaultSymmetryModelPath () : getDefaultModelPath ();
  parse_argument (argc, argv, "-method", method_list);
  parse_argument (argc, argv, "-model", model_path);
  parse_argument (argc, argv, "-cache", evaluation.cache_folder);
  parse_argument (argc, argv, "-csv", csv_path);
  parse_argument (argc, argv, "-curve", curve_path);
  parse_argument (argc, argv, "-svg", svg_path);
  DescriptorOptions& descriptor_options = evaluation.descriptors;
  int noise_seed = 0, pair_limit = 0, threads;
  if (!program::readOption (argc, argv, "-normal_radius", 0.0, descriptor_options.normal_radius) ||
      !program::readOption (argc, argv, "-fpfh_radius", 0.0, descriptor_options.fpfh_radius) ||
      !program::readOption (argc, argv, "-shot_radius", 0.0, descriptor_options.shot_radius) ||
      !program::readOption (argc, argv, "-noise_seed", 0, noise_seed) ||
      !program::readOption (argc, argv, "-pairs", 0, pair_limit) || !program::readThreads (argc, argv, threads) ||
      !readPerturbation (argc, argv, evaluation))
    return 1;
  descriptor_options.threads = evaluation.threads = threads;
  if (!program::readFrameChoice (argc, argv, descriptor_options.frame_choice) ||
      !program::readSubsetAveraging (argc, argv, descriptor_options.averaging))
    return 1;
  if (!program::readZoomOut (argc, argv, threads, evaluation.zoomout, evaluation.zoomout_options))
    return 1;
  evaluation.zoomout_options.threads = 1;  // the pairs run in parallel instead

  if (!(descriptor_options.normal_radius > 0) || !(descriptor_options.fpfh_radius > 0) ||
      !(descriptor_options.shot_radius > 0)) {
    print_error ("-normal_radius, -fpfh_radius and -shot_radius must be positive\n");
    return 1;
  }
  if (!program::checkOutputFolder (csv_path) || !program::checkOutputFolder (curve_path) ||
      !program::checkOutputFolder (svg_path))
    return 1;
  const std::string& cache_dir = evaluation.cache_folder;
  std::error_code code;
  if (!cache_dir.empty () && !std::filesystem::is_directory (cache_dir, code) &&
      !std::filesystem::create_directories (cache_dir, code)) {
    print_error ("cannot make the cache folder %s: %s\n", cache_dir.c_str (), code.message ().c_str ());
    return 1;
  }
  if (!readMethods (method_list, evaluation.methods))
    return 1;
  const auto& methods = evaluation.methods;
  if (std::find (methods.begin (), methods.end (), DescriptorMethod::LEARNED) != methods.end ()) {
    descriptor_options.model = program::loadDescriptorModel (model_path);
    if (!descriptor_options.model)
      return 1;
  }

  DatasetDescription dataset;
  std::string dataset_name, error;
  if (!program::readDataset (argc, argv, {{"faust_n", "faust_r"}}, dataset_name, dataset))
    return 1;
  evaluation.noisy = dataset_name == "faust_n";
  evaluation.noise_seed = std::uint64_t (noise_seed);
  evaluation.mesh_basis = basis_kind == "mesh";
  if ((evaluation.noisy || evaluation.resample > 0) && evaluation.zoomout &&
      find_argument (argc, argv, "-zoomout_basis") >= 0 && evaluation.mesh_basis) {
    print_error ("%s inputs are clouds: their ZoomOut uses the cloud Laplacian\n",
                 evaluation.noisy ? "faust_n's" : "resampled");
    return 1;
  }
  const bool symmetry = evaluation.task == EvaluationTask::SYMMETRY;
  EvaluationPlan plan;
  if (!planEvaluation (dataset, evaluation.task, split == "train", std::size_t (pair_limit), plan, error)) {
    print_error ("%s\n", error.c_str ());
    return 1;
  }
  const std::string label = (evaluation.noisy ? "faust_n" : dataset.name) + (split == "train" ? " train" : "") +
                            perturbationLabel (evaluation);
  print_info ("%s, %s, %s split: %zu %s of %zu shapes, methods %s%s\n", label.c_str (), task.c_str (), split.c_str (),
              plan.pairs.size (), symmetry ? "shapes" : "pairs", plan.shapes.size (), method_list.c_str (),
              evaluation.zoomout ? ", with ZoomOut" : "");

  std::unique_ptr<program::ProgressBar> bar;
  const auto progress = [&bar] (const std::string& stage, std::size_t done, std::size_t total) {
    if (done == 0)
      bar = std::make_unique<program::ProgressBar> (total, stage);
    else
      bar->update (done);
  };
  EvaluationResult result;
  if (!evaluateMatches (dataset, plan, evaluation, result, error, progress)) {
    print_error ("%s\n", error.c_str ());
    return 1;
  }
  print_info ("geodesic distances of %zu targets: %.1f s (%zu read from the cache)\n", result.targets,
              result.geodesic_seconds, result.geodesics_loaded);
  if (evaluation.partial_targets) {
    const double mean_overlap =
        std::accumulate (result.overlaps.begin (), result.overlaps.end (), 0.0) / double (result.overlaps.size ());
    print_info ("%zu of the %zu pairs overlap by %.0f-%.0f %% (mean %.1f %%): the pairs evaluated\n",
                result.pairs.size (), result.planned_pairs, 100.0 * partial_min_overlap, 100.0 * partial_max_overlap,
                100.0 * mean_overlap);
  }
  print_info ("%s\n", evaluationTable (result, label).c_str ());
  return writeFiles (result, label, csv_path, curve_path, svg_path) ? 0 : 1;
}
