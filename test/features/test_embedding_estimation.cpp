#include <pcl/symmatch/data/synthetic_figure.h>
#include <pcl/symmatch/embedding_correspondence_estimation.h>
#include <pcl/symmatch/embedding_estimation.h>
#include <pcl/symmatch/model_file.h>
#include <pcl/symmatch/symmetry_estimation.h>

#include <pcl/common/io.h>
#include <pcl/registration/correspondence_estimation.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

using namespace pcl::symmatch;

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using Descriptors = pcl::PointCloud<pcl::SymmatchSignature20>;
using Estimation = EmbeddingEstimation<pcl::PointXYZ, pcl::SymmatchSignature20>;

constexpr int kThreads = 2;

EmbeddingModel::Ptr
smallModel (int k = 20)
{
  const PointNetConfig config{{16, 32}, {16}, {32}, k};
  auto model = std::make_shared<EmbeddingModel> (config);
  model->getNetwork ().initialize (1);
  return model;
}

Cloud::Ptr
figureCloud (std::size_t n, std::uint64_t pose_seed)
{
  const SyntheticFigure figure (FigureProportions (), n, 7);
  auto cloud = std::make_shared<Cloud> ();
  figure.computeCloud (FigurePose::randomPose (pose_seed), *cloud);
  return cloud;
}

Eigen::MatrixXf
toMatrix (const Cloud& cloud)
{
  Eigen::MatrixXf points (cloud.size (), 3);
  for (std::size_t i = 0; i < cloud.size (); ++i)
    points.row (i) = cloud[i].getVector3fMap ().transpose ();
  return points;
}

Eigen::MatrixXf
embed (const EmbeddingModel& model, const Cloud& cloud)
{
  Eigen::MatrixXf embedding;
  EXPECT_TRUE (model.embed (toMatrix (cloud), embedding, kThreads));
  return embedding;
}

template <typename PointInT = pcl::PointXYZ, typename PointOutT = pcl::SymmatchSignature20>
pcl::PointCloud<PointOutT>
compute (const EmbeddingModel::ConstPtr& model, const typename pcl::PointCloud<PointInT>::ConstPtr& cloud)
{
  EmbeddingEstimation<PointInT, PointOutT> estimation (kThreads);
  EXPECT_TRUE (estimation.setModel (model));
  estimation.setInputCloud (cloud);
  pcl::PointCloud<PointOutT> output;
  estimation.compute (output);
  return output;
}

template <typename PointOutT>
void
expectRow (const PointOutT& descriptor, const Eigen::MatrixXf& embedding, int row)
{
  ASSERT_EQ (embedding.cols (), PointOutT::descriptorSize ());
  for (int j = 0; j < PointOutT::descriptorSize (); ++j)
    ASSERT_EQ (descriptor.descriptor[j], embedding (row, j)) << "row " << row << ", value " << j;
}

template <typename PointOutT>
void
expectEqual (const PointOutT& a, const PointOutT& b)
{
  for (int j = 0; j < PointOutT::descriptorSize (); ++j)
    ASSERT_EQ (a.descriptor[j], b.descriptor[j]) << "value " << j;
}

template <typename PointOutT>
bool
isNanRow (const PointOutT& p)
{
  for (float v : p.descriptor)
    if (!std::isnan (v))
      return false;
  return true;
}

double
squaredDistance (const pcl::SymmatchSignature20& a, const pcl::SymmatchSignature20& b)
{
  double d = 0;
  for (int j = 0; j < 20; ++j)
    d += (double (a.descriptor[j]) - b.descriptor[j]) * (double (a.descriptor[j]) - b.descriptor[j]);
  return d;
}

int
bruteForceNearest (const Descriptors& cloud, const pcl::SymmatchSignature20& query)
{
  int best = 0;
  for (std::size_t i = 1; i < cloud.size (); ++i)
    if (squaredDistance (cloud[i], query) < squaredDistance (cloud[best], query))
      best = int (i);
  return best;
}

}  // namespace

TEST (EmbeddingEstimation, EqualsTheModelsEmbedding)
{
  const auto model = smallModel ();
  const auto cloud = figureCloud (500, 1);
  const Descriptors output = compute (model, cloud);
  ASSERT_EQ (output.size (), 500u);
  EXPECT_EQ (output.width, 500u);
  EXPECT_EQ (output.height, 1u);
  EXPECT_TRUE (output.is_dense);
  const Eigen::MatrixXf expected = embed (*model, *cloud);
  for (int i = 0; i < 500; ++i)
    expectRow (output[i], expected, i);
}

TEST (EmbeddingEstimation, AveragesAsTheModelDoes)
{
  // The estimator hands its averaging to the model; so does the matcher, to both clouds.
  const auto model = smallModel ();
  const auto cloud = figureCloud (500, 2), other = figureCloud (500, 3);
  const SubsetAveraging averaging{3, 150};
  Estimation estimation (kThreads);
  ASSERT_TRUE (estimation.setModel (model));
  estimation.setSubsetAveraging (averaging);
  EXPECT_EQ (estimation.getSubsetAveraging ().rounds, 3);
  estimation.setInputCloud (cloud);
  Descriptors output;
  estimation.compute (output);
  ASSERT_EQ (output.size (), 500u);
  Eigen::MatrixXf expected, plain, expected_other;
  ASSERT_TRUE (model->embed (toMatrix (*cloud), expected, kThreads, nullptr, FrameChoice::CHOOSE, averaging));
  ASSERT_TRUE (model->embed (toMatrix (*other), expected_other, kThreads, nullptr, FrameChoice::CHOOSE, averaging));
  plain = embed (*model, *cloud);
  EXPECT_GT ((expected - plain).cwiseAbs ().maxCoeff (), 1e-3f);
  for (int i = 0; i < 500; ++i)
    expectRow (output[i], expected, i);
  EmbeddingCorrespondenceEstimation<pcl::PointXYZ> matcher;
  ASSERT_TRUE (matcher.setModel (model));
  matcher.setNumberOfThreads (kThreads);
  matcher.setSubsetAveraging (averaging);
  matcher.setInputSource (cloud);
  matcher.setInputTarget (other);
  pcl::Correspondences correspondences;
  ASSERT_TRUE (matcher.compute (correspondences));
  for (int i = 0; i < 500; ++i) {
    expectRow (matcher.getSourceDescriptors ()[i], expected, i);
    expectRow (matcher.getTargetDescriptors ()[i], expected_other, i);
  }
  // Bad averaging: the estimator's empty output, as for any cloud the model cannot embed.
  estimation.setSubsetAveraging (SubsetAveraging{-2, 150});
  estimation.compute (output);
  EXPECT_TRUE (output.empty ());
}

TEST (EmbeddingEstimation, EveryInstantiationComputes)
{
  // Other input types give the same descriptors from their x, y, z; other k need their model.
  const auto cloud = figureCloud (300, 2);
  const auto model20 = smallModel (20);
  const Descriptors reference = compute (model20, cloud);
  const auto same = [&] (const auto& output) {
    ASSERT_EQ (output.size (), reference.size ());
    for (std::size_t i = 0; i < output.size (); ++i)
      expectEqual (output[i], reference[i]);
  };
  auto rgb = std::make_shared<pcl::PointCloud<pcl::PointXYZRGB>> ();
  auto intensity = std::make_shared<pcl::PointCloud<pcl::PointXYZI>> ();
  auto normal = std::make_shared<pcl::PointCloud<pcl::PointNormal>> ();
  pcl::copyPointCloud (*cloud, *rgb);
  pcl::copyPointCloud (*cloud, *intensity);
  pcl::copyPointCloud (*cloud, *normal);
  same (compute<pcl::PointXYZRGB> (model20, rgb));
  same (compute<pcl::PointXYZI> (model20, intensity));
  same (compute<pcl::PointNormal> (model20, normal));

  const auto model40 = smallModel (40), model60 = smallModel (60);
  const auto out40 = compute<pcl::PointXYZ, pcl::SymmatchSignature40> (model40, cloud);
  const auto out60 = compute<pcl::PointNormal, pcl::SymmatchSignature60> (model60, normal);
  const Eigen::MatrixXf expected40 = embed (*model40, *cloud), expected60 = embed (*model60, *cloud);
  ASSERT_EQ (out40.size (), 300u);
  ASSERT_EQ (out60.size (), 300u);
  for (int i = 0; i < 300; ++i) {
    expectRow (out40[i], expected40, i);
    expectRow (out60[i], expected60, i);
  }
}

TEST (EmbeddingEstimation, IndicesSelectRowsOfTheWholeCloud)
{
  const auto model = smallModel ();
  const auto cloud = figureCloud (400, 3);
  const Descriptors full = compute (model, cloud);

  Estimation estimation (kThreads);
  estimation.setModel (model);
  estimation.setInputCloud (cloud);
  const auto indices = std::make_shared<pcl::Indices> (pcl::Indices{399, 0, 17, 17, 250});
  estimation.setIndices (indices);
  Descriptors subset;
  estimation.compute (subset);
  ASSERT_EQ (subset.size (), indices->size ());
  EXPECT_EQ (subset.width, 5u);
  EXPECT_EQ (subset.height, 1u);
  for (std::size_t i = 0; i < indices->size (); ++i)
    expectEqual (subset[i], full[(*indices)[i]]);
}

TEST (EmbeddingEstimation, SearchSurface)
{
  const auto model = smallModel ();
  const auto surface = figureCloud (400, 4);
  const Eigen::MatrixXf surface_embedding = embed (*model, *surface);

  // Keypoints taken from the surface (a separate cloud): exactly the surface's descriptors.
  const pcl::Indices picked{5, 123, 399, 0, 123};
  const auto keypoints = std::make_shared<Cloud> (*surface, picked);
  Estimation estimation (kThreads);
  estimation.setModel (model);
  estimation.setInputCloud (keypoints);
  estimation.setSearchSurface (surface);
  Descriptors output;
  estimation.compute (output);
  ASSERT_EQ (output.size (), picked.size ());
  for (std::size_t i = 0; i < picked.size (); ++i)
    expectRow (output[i], surface_embedding, picked[i]);

  // Input points that are not surface points are appended to it (each distinct one once), and
  // described in that cloud; indices select among the input points.
  auto input = std::make_shared<Cloud> ();
  const Eigen::Vector3f midpoint = 0.5f * ((*surface)[10].getVector3fMap () + (*surface)[11].getVector3fMap ());
  input->push_back ((*surface)[42]);
  input->push_back (pcl::PointXYZ (midpoint.x (), midpoint.y (), midpoint.z ()));
  input->push_back (pcl::PointXYZ (0.01f, 2.0f, 0.0f));  // above the head
  input->push_back (input->points[1]);
  estimation.setInputCloud (input);
  estimation.setIndices (std::make_shared<pcl::Indices> (pcl::Indices{0, 1, 3}));
  estimation.compute (output);
  Cloud appended = *surface;
  appended.push_back (input->points[1]);
  const Eigen::MatrixXf appended_embedding = embed (*model, appended);
  ASSERT_EQ (output.size (), 3u);
  expectRow (output[0], appended_embedding, 42);
  expectRow (output[1], appended_embedding, 400);
  expectRow (output[2], appended_embedding, 400);

  // The input cloud as its own surface is the same as no surface.
  const auto cloud = figureCloud (300, 5);
  const Descriptors without = compute (model, cloud);
  Estimation self (kThreads);
  self.setModel (model);
  self.setInputCloud (cloud);
  self.setSearchSurface (cloud);
  self.compute (output);
  ASSERT_EQ (output.size (), without.size ());
  for (std::size_t i = 0; i < output.size (); ++i)
    expectEqual (output[i], without[i]);
}

TEST (EmbeddingEstimation, IgnoresPositionAndScale)
{
  const auto model = smallModel ();
  const auto cloud = figureCloud (500, 6);
  auto moved = std::make_shared<Cloud> (*cloud);
  for (auto& p : *moved)
    p.getVector3fMap () = p.getVector3fMap () * 1000.0f + Eigen::Vector3f (1000.0f, -50.0f, 3.0f);
  const Descriptors a = compute (model, cloud), b = compute (model, moved);
  ASSERT_EQ (a.size (), b.size ());
  float max_difference = 0;
  for (std::size_t i = 0; i < a.size (); ++i)
    for (int j = 0; j < 20; ++j)
      max_difference = std::max (max_difference, std::abs (a[i].descriptor[j] - b[i].descriptor[j]));
  EXPECT_LT (max_difference, 1e-3f);
}

TEST (EmbeddingEstimation, NonFinitePointsGetNanRowsAndChangeNothingElse)
{
  const auto model = smallModel ();
  const auto clean = figureCloud (300, 7);
  const Descriptors expected = compute (model, clean);

  // The same points with three invalid ones inserted at 0, 101 and the end.
  const float nan = std::numeric_limits<float>::quiet_NaN (), inf = std::numeric_limits<float>::infinity ();
  auto dirty = std::make_shared<Cloud> ();
  for (std::size_t i = 0; i < clean->size (); ++i) {
    if (i == 0)
      dirty->push_back (pcl::PointXYZ (nan, 0.0f, 0.0f));
    if (i == 100)
      dirty->push_back (pcl::PointXYZ (0.0f, inf, 0.0f));
    dirty->push_back ((*clean)[i]);
  }
  dirty->push_back (pcl::PointXYZ (nan, nan, nan));
  dirty->is_dense = false;

  const Descriptors output = compute (model, dirty);
  ASSERT_EQ (output.size (), dirty->size ());
  EXPECT_FALSE (output.is_dense);
  std::size_t next_clean = 0;
  for (std::size_t i = 0; i < dirty->size (); ++i) {
    if (!pcl::isXYZFinite ((*dirty)[i])) {
      EXPECT_TRUE (isNanRow (output[i])) << "point " << i;
      EXPECT_FALSE (pcl::isFinite (output[i]));
    }
    else
      expectEqual (output[i], expected[next_clean++]);
  }
  EXPECT_EQ (next_clean, clean->size ());

  // A non-finite keypoint against a surface with non-finite points: a NaN row, the rest equal.
  Estimation estimation (kThreads);
  estimation.setModel (model);
  auto keypoints = std::make_shared<Cloud> ();
  keypoints->push_back ((*clean)[9]);
  keypoints->push_back ((*dirty)[0]);
  estimation.setInputCloud (keypoints);
  estimation.setSearchSurface (dirty);
  Descriptors keypoint_output;
  estimation.compute (keypoint_output);
  ASSERT_EQ (keypoint_output.size (), 2u);
  expectEqual (keypoint_output[0], expected[9]);
  EXPECT_TRUE (isNanRow (keypoint_output[1]));
  EXPECT_FALSE (keypoint_output.is_dense);
}

TEST (EmbeddingEstimation, RefusesAModelOfAnotherSize)
{
  Estimation estimation;
  testing::internal::CaptureStderr ();
  EXPECT_FALSE (estimation.setModel (smallModel (40)));
  const std::string error = testing::internal::GetCapturedStderr ();
  EXPECT_NE (error.find ("40"), std::string::npos) << error;
  EXPECT_NE (error.find ("20"), std::string::npos) << error;
  EXPECT_EQ (estimation.getModel (), nullptr);

  EXPECT_TRUE (estimation.setModel (smallModel (20)));
  EXPECT_NE (estimation.getModel (), nullptr);
  EXPECT_FALSE (estimation.setModel (smallModel (8)));
  EXPECT_EQ (estimation.getModel (), nullptr);

  estimation.setInputCloud (figureCloud (100, 8));
  Descriptors output;
  estimation.compute (output);
  EXPECT_TRUE (output.empty ());
}

TEST (EmbeddingEstimation, LoadsAModelFile)
{
  const auto model = smallModel ();
  const std::string path = "/tmp/test_embedding_estimation_" + std::to_string (getpid ()) + ".model";
  std::string error;
  ASSERT_TRUE (saveModel (*model, path, error)) << error;

  Estimation estimation (kThreads);
  EXPECT_TRUE (estimation.loadModel (path));
  std::remove (path.c_str ());
  ASSERT_NE (estimation.getModel (), nullptr);
  const auto cloud = figureCloud (200, 9);
  estimation.setInputCloud (cloud);
  Descriptors output;
  estimation.compute (output);
  const Descriptors expected = compute (model, cloud);
  ASSERT_EQ (output.size (), expected.size ());
  for (std::size_t i = 0; i < output.size (); ++i)
    expectEqual (output[i], expected[i]);

  testing::internal::CaptureStderr ();
  EXPECT_FALSE (estimation.loadModel (path));
  const std::string message = testing::internal::GetCapturedStderr ();
  EXPECT_NE (message.find (path), std::string::npos) << message;
  EXPECT_EQ (estimation.getModel (), nullptr);
}

TEST (EmbeddingEstimation, ReportsUnusableInput)
{
  const auto model = smallModel ();
  const auto fails = [] (Estimation& estimation, bool dense_matters) {
    Descriptors output = compute (smallModel (), figureCloud (10, 1));  // not empty beforehand
    testing::internal::CaptureStderr ();
    estimation.compute (output);
    const std::string error = testing::internal::GetCapturedStderr ();
    EXPECT_TRUE (output.empty ());
    EXPECT_EQ (output.width * output.height, 0u);
    if (dense_matters) {
      EXPECT_FALSE (output.is_dense);
    }
    EXPECT_NE (error.find ("EmbeddingEstimation"), std::string::npos) << error;
  };

  Estimation no_input;
  no_input.setModel (model);
  fails (no_input, false);

  Estimation no_model;
  no_model.setInputCloud (figureCloud (50, 1));
  fails (no_model, false);

  Estimation empty;
  empty.setModel (model);
  empty.setInputCloud (std::make_shared<Cloud> ());
  fails (empty, false);

  Estimation all_nan;
  all_nan.setModel (model);
  auto nan_cloud = std::make_shared<Cloud> ();
  nan_cloud->resize (20, pcl::PointXYZ (std::numeric_limits<float>::quiet_NaN (), 0.0f, 0.0f));
  nan_cloud->is_dense = false;
  all_nan.setInputCloud (nan_cloud);
  fails (all_nan, true);

  Estimation one_place;  // no extent: the input normalisation refuses it
  one_place.setModel (model);
  auto single = std::make_shared<Cloud> ();
  single->resize (5, pcl::PointXYZ (1.0f, 2.0f, 3.0f));
  one_place.setInputCloud (single);
  fails (one_place, true);

  Estimation bad_index;
  bad_index.setModel (model);
  bad_index.setInputCloud (figureCloud (50, 1));
  bad_index.setIndices (std::make_shared<pcl::Indices> (pcl::Indices{3, 50}));
  fails (bad_index, false);
}

TEST (EmbeddingEstimation, Threads)
{
  Estimation estimation (3);
  EXPECT_EQ (estimation.getNumberOfThreads (), 3u);
  estimation.setNumberOfThreads (0);
  EXPECT_GE (estimation.getNumberOfThreads (), 1u);
}

TEST (EmbeddingEstimation, ManyEstimatorsSharingOneConstModelAgreeWithSerialRuns)
{
  // Eight threads, each with its own estimators of every kind over one const model (and,
  // for half of them, a second model that embeds in chunks of 64 points), repeat their work
  // and compare every repetition with what the same estimators computed one after another.
  const EmbeddingModel::ConstPtr whole = smallModel ();
  const auto chunked_model = std::make_shared<EmbeddingModel> (*smallModel ());
  chunked_model->getNetwork ().setInferenceChunk (64);
  const EmbeddingModel::ConstPtr chunked = chunked_model;
  struct Work
  {
    EmbeddingModel::ConstPtr model;
    Cloud::Ptr source, target;
    Descriptors descriptors;
    pcl::Correspondences matches, symmetry;
    std::vector<int> self_map;
  };
  const auto run = [] (Work& work, unsigned threads) {
    Estimation estimation (threads);
    estimation.setModel (work.model);
    estimation.setInputCloud (work.source);
    estimation.compute (work.descriptors);
    EmbeddingCorrespondenceEstimation<pcl::PointXYZ> matcher;
    matcher.setModel (work.model);
    matcher.setNumberOfThreads (threads);
    matcher.setInputSource (work.source);
    matcher.setInputTarget (work.target);
    EXPECT_TRUE (matcher.compute (work.matches));
    SymmetryEstimation<pcl::PointXYZ> symmetry;
    symmetry.setModel (work.model);
    symmetry.setNumberOfThreads (threads);
    symmetry.setInputCloud (work.source);
    EXPECT_TRUE (symmetry.compute (work.symmetry, work.self_map));
  };
  constexpr int kWorkers = 8, kRepeats = 4;
  std::vector<Work> serial (kWorkers);
  for (int w = 0; w < kWorkers; ++w) {
    serial[w].model = w % 2 == 0 ? whole : chunked;
    serial[w].source = figureCloud (200 + 40 * std::size_t (w), 20 + std::uint64_t (w));
    serial[w].target = figureCloud (260, 40 + std::uint64_t (w));
    run (serial[w], 1 + unsigned (w % 2));  // some estimators run OpenMP teams of their own
  }
  std::vector<int> mismatches (kWorkers, 0);
  std::vector<std::thread> threads;
  for (int w = 0; w < kWorkers; ++w)
    threads.emplace_back ([&, w] {
      for (int repeat = 0; repeat < kRepeats; ++repeat) {
        Work work = serial[w];
        work.descriptors.clear ();
        work.matches.clear ();
        work.symmetry.clear ();
        work.self_map.clear ();
        run (work, 1 + unsigned (w % 2));
        bool same = work.self_map == serial[w].self_map && work.matches.size () == serial[w].matches.size () &&
                    work.descriptors.size () == serial[w].descriptors.size ();
        for (std::size_t i = 0; same && i < work.matches.size (); ++i)
          same = work.matches[i].index_match == serial[w].matches[i].index_match &&
                 work.matches[i].distance == serial[w].matches[i].distance;
        for (std::size_t i = 0; same && i < work.descriptors.size (); ++i)
          same = std::equal (std::begin (work.descriptors[i].descriptor), std::end (work.descriptors[i].descriptor),
                             std::begin (serial[w].descriptors[i].descriptor));
        mismatches[w] += !same;
      }
    });
  for (auto& thread : threads)
    thread.join ();
  for (int w = 0; w < kWorkers; ++w)
    EXPECT_EQ (mismatches[w], 0) << "worker " << w << ": repetitions that differ from the serial run";
}

TEST (EmbeddingEstimation, CorrespondenceEstimationIsNearestNeighbourInDescriptorSpace)
{
  // Two poses of one figure: matches are the brute-force nearest descriptors in all 20 values.
  const auto model = smallModel ();
  const auto source = std::make_shared<Descriptors> (compute (model, figureCloud (400, 11)));
  const auto target = std::make_shared<Descriptors> (compute (model, figureCloud (400, 12)));
  pcl::registration::CorrespondenceEstimation<pcl::SymmatchSignature20, pcl::SymmatchSignature20> estimation;
  estimation.setInputSource (source);
  estimation.setInputTarget (target);
  pcl::Correspondences correspondences;
  estimation.determineCorrespondences (correspondences);
  ASSERT_EQ (correspondences.size (), source->size ());
  for (std::size_t i = 0; i < source->size (); ++i) {
    const int expected = bruteForceNearest (*target, (*source)[i]);
    EXPECT_EQ (correspondences[i].index_query, int (i));
    // Unit descriptors of one figure can lie very close together: allow a tie within rounding.
    if (correspondences[i].index_match != expected) {
      EXPECT_NEAR (squaredDistance ((*source)[i], (*target)[correspondences[i].index_match]),
                   squaredDistance ((*source)[i], (*target)[expected]), 1e-6);
    }
  }
}
