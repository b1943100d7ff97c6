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
              "  -normal_radius F     normal estimation radius for fpfh and shot, as a fraction of\n"
              "                       sqrt (surface area) (default 0.03)\n"
              "  -fpfh_radius F       FPFH radius, same unit (default 0.2)\n"
              "  -shot_radius F       SHOT radius, same unit (default 0.15)\n"
              "%s"
              "  -zoomout_basis B     mesh (default) or cloud: the Laplacian ZoomOut uses; faust_n is always\n"
              "                       refined on its noisy clouds\n"
              "  -noise_seed N        base seed of faust_n's noise (default 0)\n"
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
              program::defaultModelText (getDefaultSymmetryModelPath ()).c_str (), program::zoomout_usage);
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
      "-data",          "-dataset",     "-folder",      "-task",          "-method",     "-model",
      "-normal_radius", "-fpfh_radius", "-shot_radius", "-zoomout_basis", "-noise_seed", "-split",
      "-pairs",         "-cache",       "-csv",         "-curve",         "-svg",        "-threads"};
  const int status = program::parseArguments (argc, argv, program::withZoomOutOptions (options), {"-zoomout"}, 0,
                                              "no file arguments", printUsage, files);
  if (status >= 0)
    return status;

  std::string task = "match", split = "test", method_list = "learned", basis_kind = "mesh";
  std::string csv_path, curve_path, svg_path;
  EvaluationOptions evaluation;
  parse_argument (argc, argv, "-task", task);
  std::string model_path = task == "symmetry" ? getDefaultSymmetryModelPath () : getDefaultModelPath ();
  parse_argument (argc, argv, "-split", split);
  parse_argument (argc, argv, "-method", method_list);
  parse_argument (argc, argv, "-model", model_path);
  parse_argument (argc, argv, "-zoomout_basis", basis_kind);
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
      !program::readOption (argc, argv, "-pairs", 0, pair_limit) || !program::readThreads (argc, argv, threads))
    return 1;
  descriptor_options.threads = evaluation.threads = threads;
  if (!program::readZoomOut (argc, argv, threads, evaluation.zoomout, evaluation.zoomout_options))
    return 1;
  evaluation.zoomout_options.threads = 1;  // the pairs run in parallel instead

  if (task != "match" && task != "symmetry") {
    print_error ("-task must be match or symmetry, not '%s'\n", task.c_str ());
    return 1;
  }
  if (split != "test" && split != "train") {
    print_error ("-split must be test or train, not '%s'\n", split.c_str ());
    return 1;
  }
  if (basis_kind != "mesh" && basis_kind != "cloud") {
    print_error ("-zoomout_basis must be mesh or cloud, not '%s'\n", basis_kind.c_str ());
    return 1;
  }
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
  if (evaluation.noisy && evaluation.zoomout && find_argument (argc, argv, "-zoomout_basis") >= 0 &&
      evaluation.mesh_basis) {
    print_error ("faust_n's inputs are clouds: its ZoomOut uses the cloud Laplacian\n");
    return 1;
  }
  evaluation.task = task == "symmetry" ? EvaluationTask::SYMMETRY : EvaluationTask::MATCH;
  const bool symmetry = evaluation.task == EvaluationTask::SYMMETRY;
  EvaluationPlan plan;
  if (!planEvaluation (dataset, evaluation.task, split == "train", std::size_t (pair_limit), plan, error)) {
    print_error ("%s\n", error.c_str ());
    return 1;
  }
  const std::string label = (evaluation.noisy ? "faust_n" : dataset.name) + (split == "train" ? " train" : "");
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
  print_info ("%s\n", evaluationTable (result, label).c_str ());
  return writeFiles (result, label, csv_path, curve_path, svg_path) ? 0 : 1;
}
