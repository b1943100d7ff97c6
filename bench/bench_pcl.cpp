// The learned descriptor next to PCL's own on one 5000-point cloud, descriptor matching, and
// two 5000-point clouds matched end to end, from their files, each way.
//
//   build/bench/bench_pcl --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <pcl/symmatch/data/synthetic_figure.h>
#include <pcl/symmatch/default_model.h>
#include <pcl/symmatch/embedding_correspondence_estimation.h>
#include <pcl/symmatch/embedding_estimation.h>
#include <pcl/symmatch/model_file.h>
#include <pcl/symmatch/point_types.h>
#include <pcl/symmatch/shape_io.h>

#include "pcl_reference.h"

#include <pcl/features/shot_omp.h>
#include <pcl/io/pcd_io.h>

#include <benchmark/benchmark.h>

#include <unistd.h>

#include <filesystem>

using namespace pcl::symmatch;

namespace {

constexpr int kThreads = 2;
constexpr int kPoints = 5000;

pcl::PointCloud<pcl::PointXYZ>::Ptr
figureCloud (std::uint64_t pose)
{
  static const SyntheticFigure figure (FigureProportions (), kPoints, 1);
  const auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  figure.computeCloud (FigurePose::randomPose (pose), *cloud);
  return cloud;
}

pcl::PointCloud<pcl::SymmatchSignature20>::Ptr
embed (const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud, const EmbeddingModel::ConstPtr& model,
       FrameChoice choice = FrameChoice::CHOOSE)
{
  EmbeddingEstimation<pcl::PointXYZ, pcl::SymmatchSignature20> estimation (kThreads);
  estimation.setModel (model);
  estimation.setFrameChoice (choice);
  estimation.setInputCloud (cloud);
  const auto out = std::make_shared<pcl::PointCloud<pcl::SymmatchSignature20>> ();
  estimation.compute (*out);
  return out;
}

EmbeddingModel::ConstPtr
defaultArchitecture ()
{
  const auto model = std::make_shared<EmbeddingModel> ();
  model->getNetwork ().initialize (1);
  return model;
}

/** \brief The default architecture normalising into the principal frame, with a reference and
 * a turned reference of the trained models' sizes (4096 rows, 7 x 4096) made of its own
 * embeddings of the cloud in one of its frames and in the others, so that, as with a trained
 * model, one turn stands out.
 */
EmbeddingModel::ConstPtr
principalFrameArchitecture (const pcl::PointCloud<pcl::PointXYZ>& cloud)
{
  const auto model = std::make_shared<EmbeddingModel> ();
  model->getNetwork ().initialize (1);
  InputNormalization normalization;
  normalization.mode = InputNormalization::Mode::PRINCIPAL_FRAME;
  model->setNormalization (normalization);
  const Eigen::MatrixXf points = cloud.getMatrixXfMap (3, 4, 0).transpose ();
  std::vector<InputTransform> candidates;
  if (!normalization.candidates (points, candidates))
    return nullptr;
  Eigen::MatrixXf reference, turned (7 * 4096, model->getEmbeddingSize ()), embedding;
  for (std::size_t c = 0, row = 0; c < candidates.size (); ++c) {
    if (!model->getNetwork ().embed (candidates[c].apply (points.topRows (4096)), embedding, kThreads))
      return nullptr;
    if (c == 3)
      reference = embedding;
    else {
      turned.middleRows (Eigen::Index (row), 4096) = embedding;
      row += 4096;
    }
  }
  model->setReference (reference);
  model->setTurnedReference (turned);
  return model;
}

void
BM_EmbeddingFeature (benchmark::State& state)
{
  const auto cloud = figureCloud (1);
  const EmbeddingModel::ConstPtr model = defaultArchitecture ();
  for (auto _ : state)
    benchmark::DoNotOptimize (embed (cloud, model)->data ());
}

/** \brief BM_EmbeddingFeature with the frame found and chosen among its turns. */
void
BM_EmbeddingFeaturePrincipalFrame (benchmark::State& state)
{
  const auto cloud = figureCloud (1);
  const EmbeddingModel::ConstPtr model = principalFrameArchitecture (*cloud);
  for (auto _ : state)
    benchmark::DoNotOptimize (embed (cloud, model)->data ());
}

/** \brief BM_EmbeddingFeaturePrincipalFrame for a model without a turned reference (format
 * version 2), which chooses by the distance to the reference.
 */
void
BM_EmbeddingFeaturePrincipalFrameDistance (benchmark::State& state)
{
  const auto cloud = figureCloud (1);
  const auto model = std::make_shared<EmbeddingModel> (*principalFrameArchitecture (*cloud));
  model->setTurnedReference (Eigen::MatrixXf ());
  for (auto _ : state)
    benchmark::DoNotOptimize (embed (cloud, model)->data ());
}

/** \brief BM_EmbeddingFeaturePrincipalFrame with the turn chosen by the vote on more points (-vote). */
void
BM_EmbeddingFeaturePrincipalFrameVote (benchmark::State& state)
{
  const auto cloud = figureCloud (1);
  const EmbeddingModel::ConstPtr model = principalFrameArchitecture (*cloud);
  for (auto _ : state)
    benchmark::DoNotOptimize (embed (cloud, model, FrameChoice::VOTE)->data ());
}

void
BM_Normals (benchmark::State& state)
{
  const auto cloud = figureCloud (1);
  for (auto _ : state)
    benchmark::DoNotOptimize (bench::normals (cloud, kThreads)->data ());
}

void
BM_NormalsAndFPFH (benchmark::State& state)
{
  const auto cloud = figureCloud (1);
  for (auto _ : state)
    benchmark::DoNotOptimize (bench::normalsAndFPFH (cloud, kThreads)->data ());
}

void
BM_NormalsAndSHOT (benchmark::State& state)
{
  const auto cloud = figureCloud (1);
  for (auto _ : state) {
    pcl::SHOTEstimationOMP<pcl::PointXYZ, pcl::Normal, pcl::SHOT352> shot (kThreads);
    shot.setInputCloud (cloud);
    shot.setInputNormals (bench::normals (cloud, kThreads));
    shot.setRadiusSearch (bench::radius (*cloud));
    pcl::PointCloud<pcl::SHOT352> out;
    shot.compute (out);
    benchmark::DoNotOptimize (out.data ());
  }
}

/** \brief Nearest descriptors of one cloud in another, by products (0) or by PCL's kd-tree (1). */
void
BM_DescriptorCorrespondences (benchmark::State& state)
{
  const EmbeddingModel::ConstPtr model = defaultArchitecture ();
  const auto source = embed (figureCloud (1), model), target = embed (figureCloud (2), model);
  EmbeddingCorrespondenceEstimation<pcl::PointXYZ> matcher;
  matcher.setNumberOfThreads (kThreads);
  matcher.setDescriptorSearch (state.range (0) == 0 ? DescriptorSearch::PRODUCTS : DescriptorSearch::KDTREE);
  for (auto _ : state) {
    pcl::Correspondences correspondences;
    matcher.matchDescriptors (source, target, correspondences);
    benchmark::DoNotOptimize (correspondences.data ());
  }
}

/** \brief Two figures in PCD files in a folder of their own, removed at exit. */
class FigureFiles
{
public:
  FigureFiles () : folder_ (std::filesystem::temp_directory_path () / ("bench_pcl_" + std::to_string (::getpid ())))
  {
    std::filesystem::create_directories (folder_);
    pcl::io::savePCDFileBinary (source (), *figureCloud (1));
    pcl::io::savePCDFileBinary (target (), *figureCloud (2));
  }
  ~FigureFiles () { std::filesystem::remove_all (folder_); }
  FigureFiles (const FigureFiles&) = delete;
  FigureFiles&
  operator= (const FigureFiles&) = delete;

  std::string
  source () const
  {
    return (folder_ / "source.pcd").string ();
  }
  std::string
  target () const
  {
    return (folder_ / "target.pcd").string ();
  }

private:
  std::filesystem::path folder_;
};

const FigureFiles&
figureFiles ()
{
  static const FigureFiles files;
  return files;
}

/** \brief What pcl_symmatch_match does: the installed default model and both files read,
 * both clouds embedded, each source point matched.
 */
void
BM_MatchLearnedFromFiles (benchmark::State& state)
{
  const std::string model_path = getDefaultModelPath ();
  if (model_path.empty ()) {
    state.SkipWithError ("no default model in the build or install tree");
    return;
  }
  const FigureFiles& files = figureFiles ();
  for (auto _ : state) {
    std::string error;
    const EmbeddingModel::Ptr model = loadModel (model_path, error);
    const auto source = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
    const auto target = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
    if (!model || !loadShape (files.source (), *source, error) || !loadShape (files.target (), *target, error)) {
      state.SkipWithError (error.c_str ());
      return;
    }
    EmbeddingCorrespondenceEstimation<pcl::PointXYZ> matcher;
    matcher.setModel (model);
    matcher.setNumberOfThreads (kThreads);
    matcher.setInputSource (source);
    matcher.setInputTarget (target);
    pcl::Correspondences correspondences;
    matcher.compute (correspondences);
    benchmark::DoNotOptimize (correspondences.data ());
  }
}

/** \brief The installed default model read and checked, the first step of BM_MatchLearnedFromFiles. */
void
BM_LoadDefaultModel (benchmark::State& state)
{
  const std::string model_path = getDefaultModelPath ();
  for (auto _ : state) {
    std::string error;
    if (!loadModel (model_path, error)) {
      state.SkipWithError (error.c_str ());
      return;
    }
  }
}

/** \brief A plain PCL program on the same files: normals and FPFH of both clouds, then each
 * source point matched to its nearest target FPFH by a kd-tree.
 */
void
BM_MatchFPFHFromFiles (benchmark::State& state)
{
  const FigureFiles& files = figureFiles ();
  for (auto _ : state) {
    pcl::PointCloud<pcl::FPFHSignature33>::Ptr descriptors[2];
    const std::string paths[2] = {files.source (), files.target ()};
    for (int c = 0; c < 2; ++c) {
      const auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
      if (pcl::io::loadPCDFile (paths[c], *cloud) != 0) {
        state.SkipWithError ("a figure file cannot be read");
        return;
      }
      descriptors[c] = bench::normalsAndFPFH (cloud, kThreads);
    }
    const pcl::Correspondences correspondences = bench::matchFPFH (descriptors[0], descriptors[1]);
    benchmark::DoNotOptimize (correspondences.data ());
  }
}

}  // namespace

BENCHMARK (BM_EmbeddingFeature)->Unit (benchmark::kMillisecond)->UseRealTime ();
BENCHMARK (BM_EmbeddingFeaturePrincipalFrame)->Unit (benchmark::kMillisecond)->UseRealTime ();
BENCHMARK (BM_EmbeddingFeaturePrincipalFrameDistance)->Unit (benchmark::kMillisecond)->UseRealTime ();
BENCHMARK (BM_EmbeddingFeaturePrincipalFrameVote)->Unit (benchmark::kMillisecond)->UseRealTime ();
BENCHMARK (BM_Normals)->Unit (benchmark::kMillisecond)->UseRealTime ();
BENCHMARK (BM_NormalsAndFPFH)->Unit (benchmark::kMillisecond)->UseRealTime ();
BENCHMARK (BM_NormalsAndSHOT)->Unit (benchmark::kMillisecond)->UseRealTime ();
BENCHMARK (BM_DescriptorCorrespondences)->Arg (0)->Arg (1)->Unit (benchmark::kMillisecond)->UseRealTime ();
BENCHMARK (BM_MatchLearnedFromFiles)->Unit (benchmark::kMillisecond)->UseRealTime ();
BENCHMARK (BM_LoadDefaultModel)->Unit (benchmark::kMillisecond)->UseRealTime ();
BENCHMARK (BM_MatchFPFHFromFiles)->Unit (benchmark::kMillisecond)->UseRealTime ();
BENCHMARK_MAIN ();
