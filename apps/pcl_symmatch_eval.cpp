// Evaluates shape matching or self-symmetry on a benchmark: every test pair (or shape), one
// or more methods, mean area-normalised geodesic error, accuracy curves (doc/evaluation.md).
#include "support/inputs.h"
#include "support/options.h"
#include "support/outputs.h"
#include "support/point_descriptors.h"
#include "support/progress_bar.h"
#include "support/zoomout_refinement.h"

#include <pcl/symmatch/data/dataset.h>
#include <pcl/symmatch/default_model.h>
#include <pcl/symmatch/evaluation/geodesic_error.h>
#include <pcl/symmatch/geometry/laplace_beltrami.h>
#include <pcl/symmatch/matching/nearest_rows.h>
#include <pcl/symmatch/matching/zoomout.h>
#include <pcl/symmatch/visualization/svg_plot.h>

#include <pcl/console/parse.h>
#include <pcl/console/print.h>

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <numeric>
#include <sstream>

using namespace pcl::console;
using namespace pcl::symmatch;

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

// The accuracy curve: the fraction of points with error at most t, t = 0, 0.0025, ..., 0.25.
constexpr int kCurveSteps = 100;
constexpr double kCurveEnd = 0.25;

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

/** \brief One test shape as the methods see it (input, possibly noisy) and as the
 * measure sees it (the clean mesh and its ground-truth rows).
 */
struct Shape
{
  DatasetShape mesh;
  Cloud::Ptr input;
  double unit = 1.0;  // sqrt (surface area) of the clean mesh
  LaplacianBasis basis;
};

/** \brief A method, raw or refined by ZoomOut, and what it measured. */
struct Variant
{
  std::string name;
  std::size_t method;  // position in the method list
  bool zoomout;
  std::vector<float> errors;  // every evaluated point of every pair
  std::vector<double> pair_means, pair_medians;
  double seconds = 0.0;  // summed over pairs: matching (and refinement)
};

struct Job
{
  std::size_t source, target;  // positions in the shape list
};

double
median (std::vector<float> values)
{
  if (values.empty ())
    return 0.0;
  const auto middle = values.begin () + values.size () / 2;
  std::nth_element (values.begin (), middle, values.end ());
  return *middle;
}

double
surfaceArea (const DatasetShape& shape)
{
  double area = 0.0;
  for (const Eigen::Vector3i& t : shape.triangles) {
    const Eigen::Vector3f a = shape.vertices[t[0]].getVector3fMap (), b = shape.vertices[t[1]].getVector3fMap (),
                          c = shape.vertices[t[2]].getVector3fMap ();
    area += 0.5 * double ((b - a).cross (c - a).norm ());
  }
  return area;
}

/** \brief The cloud reflected along x through its centroid: the same points, in the same order. */
Cloud::Ptr
mirrored (const Cloud& cloud)
{
  Eigen::Vector4f centroid;
  pcl::compute3DCentroid (cloud, centroid);
  const auto out = std::make_shared<Cloud> (cloud);
  for (pcl::PointXYZ& p : *out)
    p.x = 2.0f * centroid[0] - p.x;
  return out;
}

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
  std::string cache_dir, csv_path, curve_path, svg_path;
  parse_argument (argc, argv, "-task", task);
  std::string model_path = task == "symmetry" ? getDefaultSymmetryModelPath () : getDefaultModelPath ();
  parse_argument (argc, argv, "-split", split);
  parse_argument (argc, argv, "-method", method_list);
  parse_argument (argc, argv, "-model", model_path);
  parse_argument (argc, argv, "-zoomout_basis", basis_kind);
  parse_argument (argc, argv, "-cache", cache_dir);
  parse_argument (argc, argv, "-csv", csv_path);
  parse_argument (argc, argv, "-curve", curve_path);
  parse_argument (argc, argv, "-svg", svg_path);
  program::DescriptorOptions descriptor_options;
  int noise_seed = 0, pair_limit = 0, threads;
  if (!program::readOption (argc, argv, "-normal_radius", 0.0, descriptor_options.normal_radius) ||
      !program::readOption (argc, argv, "-fpfh_radius", 0.0, descriptor_options.fpfh_radius) ||
      !program::readOption (argc, argv, "-shot_radius", 0.0, descriptor_options.shot_radius) ||
      !program::readOption (argc, argv, "-noise_seed", 0, noise_seed) ||
      !program::readOption (argc, argv, "-pairs", 0, pair_limit) || !program::readThreads (argc, argv, threads))
    return 1;
  descriptor_options.threads = threads;
  bool zoomout;
  ZoomOutOptions zoomout_options;
  if (!program::readZoomOut (argc, argv, threads, zoomout, zoomout_options))
    return 1;
  zoomout_options.threads = 1;  // the pairs run in parallel instead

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
  std::error_code code;
  if (!cache_dir.empty () && !std::filesystem::is_directory (cache_dir, code) &&
      !std::filesystem::create_directories (cache_dir, code)) {
    print_error ("cannot make the cache folder %s: %s\n", cache_dir.c_str (), code.message ().c_str ());
    return 1;
  }
  std::vector<std::string> method_names;
  std::vector<program::DescriptorMethod> methods;
  if (!splitList (method_list, method_names)) {
    print_error ("-method wants a comma-separated list of learned, fpfh, shot, trivial\n");
    return 1;
  }
  for (const std::string& name : method_names) {
    program::DescriptorMethod method;
    if (!program::parseDescriptorMethod (name, method)) {
      print_error ("unknown method '%s' (expected learned, fpfh, shot or trivial)\n", name.c_str ());
      return 1;
    }
    methods.push_back (method);
  }
  if (std::find (methods.begin (), methods.end (), program::DescriptorMethod::LEARNED) != methods.end ()) {
    descriptor_options.model = program::loadDescriptorModel (model_path);
    if (!descriptor_options.model)
      return 1;
  }

  // The dataset.
  DatasetDescription dataset;
  std::string dataset_name, error;
  if (!program::readDataset (argc, argv, {{"faust_n", "faust_r"}}, dataset_name, dataset))
    return 1;
  const bool noisy = dataset_name == "faust_n";
  if (noisy && zoomout && find_argument (argc, argv, "-zoomout_basis") >= 0 && basis_kind == "mesh") {
    print_error ("faust_n's inputs are clouds: its ZoomOut uses the cloud Laplacian\n");
    return 1;
  }
  const bool symmetry = task == "symmetry";
  if (symmetry && !dataset.has_symmetry) {
    print_error ("%s has no symmetry ground truth (.sym.vts files)\n", dataset.name.c_str ());
    return 1;
  }
  const std::string label = (noisy ? "faust_n" : dataset.name) + (split == "train" ? " train" : "");

  // The test pairs, or the test shapes as pairs of a shape with itself.
  std::vector<Job> jobs;
  std::vector<std::size_t> shape_ids;  // dataset positions of the shapes the jobs use
  {
    // The pairs of a split are the test pairs of a description whose test shapes are that split.
    DatasetDescription evaluated = dataset;
    if (split == "train")
      evaluated.test = dataset.train;
    std::vector<std::pair<std::size_t, std::size_t>> pairs;
    if (symmetry)
      for (std::size_t s : evaluated.test)
        pairs.emplace_back (s, s);
    else
      pairs = testPairs (evaluated);
    if (pair_limit > 0 && pairs.size () > std::size_t (pair_limit)) {
      std::vector<std::pair<std::size_t, std::size_t>> spread;
      for (std::size_t k = 0; k < std::size_t (pair_limit); ++k)
        spread.push_back (pairs[k * pairs.size () / std::size_t (pair_limit)]);
      pairs = std::move (spread);
    }
    if (pairs.empty ()) {
      print_error ("%s has no %s %s\n", dataset.name.c_str (), split.c_str (), symmetry ? "shapes" : "pairs");
      return 1;
    }
    for (const auto& pair : pairs)
      for (std::size_t id : {pair.first, pair.second})
        if (std::find (shape_ids.begin (), shape_ids.end (), id) == shape_ids.end ())
          shape_ids.push_back (id);
    const auto position = [&] (std::size_t id) {
      return std::size_t (std::find (shape_ids.begin (), shape_ids.end (), id) - shape_ids.begin ());
    };
    for (const auto& pair : pairs)
      jobs.push_back ({position (pair.first), position (pair.second)});
  }
  print_info ("%s, %s, %s split: %zu %s of %zu shapes, methods %s%s\n", label.c_str (), task.c_str (), split.c_str (),
              jobs.size (), symmetry ? "shapes" : "pairs", shape_ids.size (), method_list.c_str (),
              zoomout ? ", with ZoomOut" : "");

  // The shapes, and what every method needs of each: descriptors (and a basis).
  using Clock = std::chrono::steady_clock;
  const auto seconds_since = [] (Clock::time_point start) {
    return std::chrono::duration<double> (Clock::now () - start).count ();
  };
  std::vector<Shape> shapes (shape_ids.size ());
  for (std::size_t i = 0; i < shapes.size (); ++i) {
    Shape& shape = shapes[i];
    if (!loadDatasetShape (dataset, shape_ids[i], shape.mesh, error)) {
      print_error ("%s\n", error.c_str ());
      return 1;
    }
    if (symmetry && shape.mesh.symmetry_rows.size () != shape.mesh.rows.size ()) {
      print_error ("shape %s has no symmetry rows\n", shape.mesh.name.c_str ());
      return 1;
    }
    shape.input = std::make_shared<Cloud> (shape.mesh.vertices);
    if (noisy)
      addGaussianNoise (*shape.input, faustNoiseSigma (*shape.input),
                        noiseSeed (std::uint64_t (noise_seed), shape_ids[i]));
    shape.unit = std::sqrt (surfaceArea (shape.mesh));
  }
  // descriptors[m][s]: method m on shape s; for symmetry, mirror_descriptors on its mirror.
  std::vector<std::vector<Eigen::MatrixXf>> descriptors (methods.size ()), mirror_descriptors (methods.size ());
  std::vector<double> describe_seconds (methods.size (), 0.0);
  {
    program::ProgressBar progress (methods.size () * shapes.size (), "shape descriptors");
    for (std::size_t m = 0; m < methods.size (); ++m) {
      descriptors[m].resize (shapes.size ());
      mirror_descriptors[m].resize (symmetry ? shapes.size () : 0);
      for (std::size_t s = 0; s < shapes.size (); ++s) {
        const Clock::time_point start = Clock::now ();
        if (!program::describePoints (methods[m], shapes[s].input, shapes[s].unit, descriptor_options,
                                      descriptors[m][s], error) ||
            (symmetry && !program::describePoints (methods[m], mirrored (*shapes[s].input), shapes[s].unit,
                                                   descriptor_options, mirror_descriptors[m][s], error))) {
          print_error ("%s, shape %s: %s\n", method_names[m].c_str (), shapes[s].mesh.name.c_str (), error.c_str ());
          return 1;
        }
        describe_seconds[m] += seconds_since (start);
        progress.update (m * shapes.size () + s + 1);
      }
    }
  }
  double basis_seconds = 0.0;
  if (zoomout) {
    const bool mesh_basis = basis_kind == "mesh" && !noisy;
    program::ProgressBar progress (shapes.size (), std::string (mesh_basis ? "mesh" : "cloud") + " Laplacian bases");
    for (std::size_t s = 0; s < shapes.size (); ++s) {
      const Clock::time_point start = Clock::now ();
      if (!computeShapeBasis (*shapes[s].input, mesh_basis ? shapes[s].mesh.triangles : std::vector<Eigen::Vector3i> (),
                              zoomout_options.k_end, shapes[s].basis, error)) {
        print_error ("shape %s: %s\n", shapes[s].mesh.name.c_str (), error.c_str ());
        return 1;
      }
      basis_seconds += seconds_since (start);
      progress.update (s + 1);
    }
  }

  std::vector<Variant> variants;
  for (std::size_t m = 0; m < methods.size (); ++m) {
    variants.push_back ({method_names[m], m, false, {}, {}, {}, 0.0});
    if (zoomout)
      variants.push_back ({method_names[m] + "+zo", m, true, {}, {}, {}, 0.0});
  }
  for (Variant& variant : variants) {
    variant.pair_means.assign (jobs.size (), 0.0);
    variant.pair_medians.assign (jobs.size (), 0.0);
  }

  // Target by target, so that one shape's distances are in memory at a time.
  const std::size_t row_count = shapes.front ().mesh.rows.size ();
  std::vector<std::vector<float>> job_errors (jobs.size () * variants.size ());
  program::ProgressBar progress (jobs.size () * methods.size (), symmetry ? "shape maps" : "pair maps");
  std::size_t done = 0;
  double geodesic_seconds = 0.0;
  std::size_t geodesics_loaded = 0, targets = 0;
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
        cache_dir.empty () ? ""
                           : (std::filesystem::path (cache_dir) /
                              (dataset.name + "_" + target.name + (symmetry ? "_symmetry" : "") + ".geodesics"))
                                 .string ();
    if (!measure.computeCached (target.vertices, target.triangles, truth_rows, cache_path, error)) {
      print_error ("shape %s: %s\n", target.name.c_str (), error.c_str ());
      return 1;
    }
    geodesic_seconds += seconds_since (start);
    geodesics_loaded += measure.wasLoaded ();
    ++targets;

    const int tasks = int (into.size () * methods.size ());
    bool failed = false;
#pragma omp parallel for schedule(dynamic) num_threads(threads > 0 ? threads : omp_get_max_threads())
    for (int task_index = 0; task_index < tasks; ++task_index) {
      const std::size_t j = into[std::size_t (task_index) / methods.size ()];
      const std::size_t m = std::size_t (task_index) % methods.size ();
      const Shape& source = shapes[jobs[j].source];
      const std::vector<int>& source_rows = source.mesh.rows;
      std::string job_error;
      const Clock::time_point job_start = Clock::now ();
      std::vector<int> map;
      nearestRows (descriptors[m][jobs[j].source], symmetry ? mirror_descriptors[m][t] : descriptors[m][t], map);
      for (std::size_t v = 0; v < variants.size (); ++v) {
        if (variants[v].method != m)
          continue;
        if (variants[v].zoomout && !zoomOut (source.basis, shapes[t].basis, zoomout_options, map, job_error)) {
#pragma omp critical
          {
            if (!failed)
              print_error ("%s -> %s: %s\n", source.mesh.name.c_str (), target.name.c_str (), job_error.c_str ());
            failed = true;
          }
          continue;
        }
        const double job_seconds = seconds_since (job_start);
        std::vector<int> predicted (row_count);
        for (std::size_t i = 0; i < row_count; ++i)
          predicted[i] = map[source_rows[i]];
        std::vector<float>& errors = job_errors[j * variants.size () + v];
        if (!measure.evaluate (predicted, truth_rows, errors, job_error)) {
#pragma omp critical
          {
            if (!failed)
              print_error ("%s -> %s: %s\n", source.mesh.name.c_str (), target.name.c_str (), job_error.c_str ());
            failed = true;
          }
          continue;
        }
#pragma omp critical
        {
          variants[v].seconds += job_seconds;
          variants[v].pair_means[j] = std::accumulate (errors.begin (), errors.end (), 0.0) / double (errors.size ());
          variants[v].pair_medians[j] = median (errors);
        }
      }
#pragma omp critical
      progress.update (++done);
    }
    if (failed)
      return 1;
  }
  print_info ("geodesic distances of %zu targets: %.1f s (%zu read from the cache)\n", targets, geodesic_seconds,
              geodesics_loaded);

  // The table, the files.
  const double shapes_per_job = symmetry ? 1.0 : 2.0;
  print_info ("\n| dataset | task | method | %s | mean x100 | paper unit (x1000) | median x100 | s per %s |\n"
              "|---|---|---|---|---|---|---|---|\n",
              symmetry ? "shapes" : "pairs", symmetry ? "shape" : "pair");
  std::string csv = "dataset,task,method,source,target,mean_error,median_error\n";
  std::string curve = "threshold";
  std::vector<std::vector<double>> fractions;
  for (std::size_t v = 0; v < variants.size (); ++v) {
    Variant& variant = variants[v];
    for (std::size_t j = 0; j < jobs.size (); ++j) {
      const std::vector<float>& errors = job_errors[j * variants.size () + v];
      variant.errors.insert (variant.errors.end (), errors.begin (), errors.end ());
      csv += label + "," + task + "," + variant.name + "," + shapes[jobs[j].source].mesh.name + "," +
             shapes[jobs[j].target].mesh.name + "," + std::to_string (variant.pair_means[j]) + "," +
             std::to_string (variant.pair_medians[j]) + "\n";
    }
    const double mean =
        std::accumulate (variant.pair_means.begin (), variant.pair_means.end (), 0.0) / double (jobs.size ());
    // What a user waits for one pair: both shapes described (and their bases), then matched
    // (and refined); descriptors and bases use all threads, matching one.
    const double per_shape = describe_seconds[variant.method] / double (shapes.size ()) * (symmetry ? 2.0 : 1.0);
    const double per_job = shapes_per_job * per_shape + variant.seconds / double (jobs.size ()) +
                           (variant.zoomout ? shapes_per_job * basis_seconds / double (shapes.size ()) : 0.0);
    print_info ("| %s | %s | %s | %zu | %.2f | %.1f | %.2f | %.2f |\n", label.c_str (), task.c_str (),
                variant.name.c_str (), jobs.size (), 100.0 * mean, 1000.0 * mean, 100.0 * median (variant.errors),
                per_job);
    std::sort (variant.errors.begin (), variant.errors.end ());
    std::vector<double> fraction (kCurveSteps + 1);
    for (int k = 0; k <= kCurveSteps; ++k) {
      const float threshold = float (kCurveEnd * k / kCurveSteps);
      fraction[k] = double (std::upper_bound (variant.errors.begin (), variant.errors.end (), threshold) -
                            variant.errors.begin ()) /
                    double (variant.errors.size ());
    }
    fractions.push_back (std::move (fraction));
    curve += "," + variant.name;
  }
  curve += "\n";
  std::vector<double> thresholds (kCurveSteps + 1);
  for (int k = 0; k <= kCurveSteps; ++k) {
    thresholds[k] = kCurveEnd * k / kCurveSteps;
    curve += std::to_string (thresholds[k]);
    for (const std::vector<double>& fraction : fractions)
      curve += "," + std::to_string (fraction[k]);
    curve += "\n";
  }
  print_info ("\n");
  for (const auto& [path, text] : {std::pair (csv_path, csv), std::pair (curve_path, curve)}) {
    if (path.empty ())
      continue;
    if (!program::writeTextFile (path, text))
      return 1;
    print_info ("wrote %s\n", path.c_str ());
  }
  if (!svg_path.empty ()) {
    SvgPlot plot (label + " " + task + ": accuracy", "geodesic error / sqrt (area)", "fraction of points");
    plot.setYRange (0.0, 1.0);
    for (std::size_t v = 0; v < variants.size (); ++v)
      plot.addCurve (variants[v].name, thresholds, fractions[v]);
    if (!plot.save (svg_path, error)) {
      print_error ("%s\n", error.c_str ());
      return 1;
    }
    print_info ("wrote %s\n", svg_path.c_str ());
  }
  return 0;
}
