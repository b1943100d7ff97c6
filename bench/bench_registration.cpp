// Rigid registration of two poses of one body, the source turned in 3-D and moved, by PCL's
// SampleConsensusPrerejective on the learned descriptor and on PCL's own: success rate and
// rotation error beside the time of a registration (descriptors of both clouds and the
// alignment). FAUST-R's test pairs of one person, from SYMMATCH_DATA or ../shared/data.
//
//   build/bench/bench_registration
#include <pcl/symmatch/data/dataset.h>
#include <pcl/symmatch/default_model.h>
#include <pcl/symmatch/evaluation/evaluation.h>
#include <pcl/symmatch/evaluation/rigid_alignment.h>
#include <pcl/symmatch/geometry/laplace_beltrami.h>
#include <pcl/symmatch/model_file.h>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iostream>

using namespace pcl::symmatch;

namespace {

constexpr int kThreads = 2;
// Within this angle of the best rotation of one pose onto the other, a registration has the
// body the right way up and facing the right way, for a refinement to take over: a success.
// (Two poses have no one true rigid motion: the best rotation of all their true rows and
// the best of their torsos can differ by 20 degrees.)
constexpr double kSuccessDegrees = 30.0;

struct Pair
{
  pcl::PointCloud<pcl::PointXYZ>::Ptr source, target;
  Eigen::Matrix3f truth;  // the source's turn undone, then poseRotation
  double unit;
};

/** \brief Each FAUST-R test shape to the next pose of the same person (080-089, 090-099), the
 * source turned and moved as pcl_symmatch_eval -rotate so3 turns it (motion seed 0).
 */
const std::vector<Pair>&
pairs ()
{
  static const std::vector<Pair> all = [] {
    std::vector<Pair> out;
    const char* variable = std::getenv ("SYMMATCH_DATA");
    const std::string root = variable ? variable : SYMMATCH_BENCH_DATA;
    std::string error;
    DatasetDescription dataset;
    if (!describeDataset (root, "faust_r", dataset, error)) {
      std::cerr << "bench_registration: " << error << " (set SYMMATCH_DATA to the folder holding faust_r/)\n";
      return out;
    }
    EvaluationOptions moved;
    moved.rotation = InputRotation::SO3;
    for (std::size_t t = 0; t < dataset.test.size (); ++t) {
      const std::size_t s = dataset.test[t], next = dataset.test[t / 10 * 10 + (t + 1) % 10];
      DatasetShape source, target;
      EvaluationInput input;
      if (!loadDatasetShape (dataset, s, source, error) || !loadDatasetShape (dataset, next, target, error) ||
          !makeEvaluationInput (source, s, moved, input, error)) {
        std::cerr << "bench_registration: " << error << "\n";
        return std::vector<Pair> ();
      }
      out.push_back ({pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>> (input.points),
                      pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>> (target.vertices),
                      poseRotation (source, target) * input.rotation.transpose (), std::sqrt (surfaceArea (target.vertices, target.triangles))});
    }
    return out;
  }();
  return all;
}

/** \brief Aligns pair by descriptor rows, copied into PCL's Descriptor (Size values at values (d)). */
template <typename Descriptor, int Size, typename Values>
bool
alignRows (const Pair& pair, const Eigen::MatrixXf& source_rows, const Eigen::MatrixXf& target_rows,
           const RigidAlignmentOptions& settings, Values values, RigidAlignment& alignment, std::string& error)
{
  const auto cloud = [&values] (const Eigen::MatrixXf& rows) {
    pcl::PointCloud<Descriptor> out;
    out.resize (std::size_t (rows.rows ()));
    for (Eigen::Index i = 0; i < rows.rows (); ++i)
      Eigen::Map<Eigen::RowVectorXf> (values (out[std::size_t (i)]), Size) = rows.row (i);
    return out;
  };
  return alignRigidly (pair.source, pair.target, cloud (source_rows), cloud (target_rows), pair.unit, settings,
                       alignment, error);
}

/** \brief Describes both clouds of a pair with method (as pcl_symmatch_eval does) and aligns them. */
bool
registerPair (DescriptorMethod method, const Pair& pair, const DescriptorOptions& options,
              const RigidAlignmentOptions& settings, RigidAlignment& alignment, std::string& error)
{
  Eigen::MatrixXf source_rows, target_rows;
  if (!describePoints (method, pair.source, pair.unit, options, source_rows, error) ||
      !describePoints (method, pair.target, pair.unit, options, target_rows, error))
    return false;
  if (method == DescriptorMethod::LEARNED)
    return alignRows<pcl::SymmatchSignature20, 20> (
        pair, source_rows, target_rows, settings, [] (pcl::SymmatchSignature20& d) { return d.descriptor; },
        alignment, error);
  if (method == DescriptorMethod::FPFH)
    return alignRows<pcl::FPFHSignature33, 33> (
        pair, source_rows, target_rows, settings, [] (pcl::FPFHSignature33& d) { return d.histogram; }, alignment,
        error);
  return alignRows<pcl::SHOT352, 352> (pair, source_rows, target_rows, settings,
                                       [] (pcl::SHOT352& d) { return d.descriptor; }, alignment, error);
}

void
BM_Registration (benchmark::State& state, DescriptorMethod method)
{
  const std::vector<Pair>& all = pairs ();
  if (all.empty ()) {
    state.SkipWithError ("no FAUST-R data");
    return;
  }
  DescriptorOptions options;
  options.threads = kThreads;
  if (method == DescriptorMethod::LEARNED) {
    std::string error;
    options.model = loadModel (getDefaultModelPath (), error);
    if (!options.model) {
      state.SkipWithError (error.c_str ());
      return;
    }
  }
  RigidAlignmentOptions settings;
  settings.iterations = int (state.range (0));
  std::vector<double> angles;
  std::size_t next = 0;
  for (auto _ : state) {
    const Pair& pair = all[next++ % all.size ()];
    RigidAlignment alignment;
    std::string error;
    if (!registerPair (method, pair, options, settings, alignment, error)) {
      state.SkipWithError (error.c_str ());
      return;
    }
    angles.push_back (alignment.converged
                          ? rotationAngleDegrees (alignment.transformation.topLeftCorner<3, 3> (), pair.truth)
                          : 180.0);
  }
  std::sort (angles.begin (), angles.end ());
  state.counters["success"] =
      double (std::count_if (angles.begin (), angles.end (), [] (double a) { return a <= kSuccessDegrees; })) /
      double (angles.size ());
  state.counters["median_degrees"] = angles[angles.size () / 2];
}

}  // namespace

// One benchmark iteration per pair, so that the counters are over all 20; the argument is the
// sample consensus iterations (fewer find a pose only when more correspondences are right).
BENCHMARK_CAPTURE (BM_Registration, learned, DescriptorMethod::LEARNED)
    ->Arg (10000)->Arg (1000)->Arg (100)->Unit (benchmark::kMillisecond)->UseRealTime ()->Iterations (20);
BENCHMARK_CAPTURE (BM_Registration, fpfh, DescriptorMethod::FPFH)
    ->Arg (10000)->Arg (1000)->Arg (100)->Unit (benchmark::kMillisecond)->UseRealTime ()->Iterations (20);
BENCHMARK_CAPTURE (BM_Registration, shot, DescriptorMethod::SHOT)
    ->Arg (10000)->Arg (1000)->Arg (100)->Unit (benchmark::kMillisecond)->UseRealTime ()->Iterations (20);
BENCHMARK_MAIN ();
