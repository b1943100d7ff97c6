#include <pcl/symmatch/data/synthetic_figure.h>
#include <pcl/symmatch/embedding_correspondence_estimation.h>
#include <pcl/symmatch/geometry/reflection.h>
#include <pcl/symmatch/symmetry_estimation.h>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numeric>
#include <thread>

using namespace pcl::symmatch;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

namespace {

EmbeddingModel::ConstPtr
smallModel (int k = 20)
{
  const PointNetConfig config{{16, 32}, {16}, {32}, k};
  const auto model = std::make_shared<EmbeddingModel> (config);
  model->getNetwork ().initialize (3);
  return model;
}

Cloud::Ptr
figure (std::uint64_t pose, int points = 600)
{
  const SyntheticFigure shape (FigureProportions (), std::size_t (points), 5);
  const auto cloud = std::make_shared<Cloud> ();
  shape.computeCloud (pose == 0 ? FigurePose () : FigurePose::randomPose (pose), *cloud);
  return cloud;
}

// The nearest target descriptor of each source descriptor, by brute force.
std::vector<int>
bruteForce (const pcl::PointCloud<pcl::SymmatchSignature20>& source,
            const pcl::PointCloud<pcl::SymmatchSignature20>& target)
{
  const auto map = [] (const pcl::SymmatchSignature20& p) {
    return Eigen::Map<const Eigen::Matrix<float, 20, 1>> (p.descriptor);
  };
  std::vector<int> nearest (source.size ());
  for (std::size_t i = 0; i < source.size (); ++i) {
    float best = std::numeric_limits<float>::max ();
    for (std::size_t j = 0; j < target.size (); ++j) {
      const float d = (map (source[i]) - map (target[j])).squaredNorm ();
      if (d < best) {
        best = d;
        nearest[i] = int (j);
      }
    }
  }
  return nearest;
}

// The threads of this process now (Linux: its tasks); 0 where that cannot be read.
int
processThreads ()
{
  std::error_code error;
  int count = 0;
  for (std::filesystem::directory_iterator it ("/proc/self/task", error), end; !error && it != end;
       it.increment (error))
    ++count;
  return error ? 0 : count;
}

}  // namespace

// Each search, exact either way, must give the same answers.
class EmbeddingSearch : public ::testing::TestWithParam<DescriptorSearch>
{};

TEST_P (EmbeddingSearch, MatchesAreNearestDescriptors)
{
  EmbeddingCorrespondenceEstimation<pcl::PointXYZ> matcher;
  ASSERT_TRUE (matcher.setModel (smallModel ()));
  matcher.setDescriptorSearch (GetParam ());
  matcher.setNumberOfThreads (2);
  matcher.setInputSource (figure (1));
  matcher.setInputTarget (figure (2));
  pcl::Correspondences correspondences;
  ASSERT_TRUE (matcher.compute (correspondences));
  ASSERT_EQ (correspondences.size (), 600u);
  const std::vector<int> expected = bruteForce (matcher.getSourceDescriptors (), matcher.getTargetDescriptors ());
  const std::vector<int> map = toIndexMap (correspondences, 600);
  int agree = 0;
  for (int i = 0; i < 600; ++i)
    agree += map[i] == expected[i];
  EXPECT_GE (agree, 598);  // exact ties may resolve either way
  for (const auto& c : correspondences) {
    const auto difference = Eigen::Map<const Eigen::Matrix<float, 20, 1>> (
                                matcher.getSourceDescriptors ()[std::size_t (c.index_query)].descriptor) -
                            Eigen::Map<const Eigen::Matrix<float, 20, 1>> (
                                matcher.getTargetDescriptors ()[std::size_t (c.index_match)].descriptor);
    EXPECT_NEAR (c.distance, difference.squaredNorm (), 1e-5f * (1 + difference.squaredNorm ()));
  }
}

TEST_P (EmbeddingSearch, ReciprocalAndDistanceLimit)
{
  EmbeddingCorrespondenceEstimation<pcl::PointXYZ> matcher;
  ASSERT_TRUE (matcher.setModel (smallModel ()));
  matcher.setDescriptorSearch (GetParam ());
  matcher.setInputSource (figure (1));
  matcher.setInputTarget (figure (2));
  pcl::Correspondences all, mutual, near;
  ASSERT_TRUE (matcher.compute (all));
  matcher.setReciprocal (true);
  ASSERT_TRUE (matcher.compute (mutual));
  EXPECT_LT (mutual.size (), all.size ());
  const std::vector<int> backward = bruteForce (matcher.getTargetDescriptors (), matcher.getSourceDescriptors ());
  for (const auto& c : mutual)
    EXPECT_EQ (backward[c.index_match], c.index_query);

  matcher.setReciprocal (false);
  std::vector<float> distances;
  for (const auto& c : all)
    distances.push_back (c.distance);
  std::nth_element (distances.begin (), distances.begin () + 300, distances.end ());
  const float limit = std::sqrt (distances[300]);  // distances are squared
  matcher.setMaxDescriptorDistance (limit);
  ASSERT_TRUE (matcher.compute (near));
  EXPECT_GT (near.size (), 250u);
  EXPECT_LT (near.size (), 350u);
  for (const auto& c : near)
    EXPECT_LE (c.distance, limit * limit * 1.0001f);
}

TEST_P (EmbeddingSearch, NonFinitePointsGetNoMatchAndAreNoMatch)
{
  const auto source = figure (1), target = figure (2);
  (*source)[7].x = std::numeric_limits<float>::quiet_NaN ();
  EmbeddingCorrespondenceEstimation<pcl::PointXYZ> matcher;
  ASSERT_TRUE (matcher.setModel (smallModel ()));
  matcher.setDescriptorSearch (GetParam ());
  matcher.setInputSource (source);
  matcher.setInputTarget (target);
  pcl::Correspondences correspondences;
  ASSERT_TRUE (matcher.compute (correspondences));
  EXPECT_EQ (correspondences.size (), 599u);
  EXPECT_EQ (toIndexMap (correspondences, 600)[7], -1);

  // A target point that a source point matches, made non-finite, is matched by none.
  const int taken = correspondences.front ().index_match;
  (*target)[std::size_t (taken)].z = std::numeric_limits<float>::infinity ();
  matcher.setInputTarget (target);
  ASSERT_TRUE (matcher.compute (correspondences));
  EXPECT_EQ (correspondences.size (), 599u);
  for (const auto& c : correspondences)
    EXPECT_NE (c.index_match, taken);
}

INSTANTIATE_TEST_SUITE_P (EmbeddingCorrespondenceEstimation, EmbeddingSearch,
                          ::testing::Values (DescriptorSearch::PRODUCTS, DescriptorSearch::KDTREE),
                          [] (const ::testing::TestParamInfo<DescriptorSearch>& info) {
                            return info.param == DescriptorSearch::PRODUCTS ? "Products" : "Tree";
                          });

TEST (EmbeddingCorrespondenceEstimation, RefusesWhatItCannotUse)
{
  EmbeddingCorrespondenceEstimation<pcl::PointXYZ> matcher;
  pcl::Correspondences correspondences;
  EXPECT_FALSE (matcher.compute (correspondences));  // no model
  EXPECT_FALSE (matcher.setModel (smallModel (8)));  // 8-d model, 20-d descriptor
  EXPECT_FALSE (matcher.loadModel ("/nonexistent/model.bin"));
  ASSERT_TRUE (matcher.setModel (smallModel ()));
  EXPECT_FALSE (matcher.compute (correspondences));  // no clouds
  matcher.setInputSource (figure (1));
  matcher.setInputTarget (std::make_shared<Cloud> ());
  EXPECT_FALSE (matcher.compute (correspondences));  // an empty target
  EXPECT_TRUE (correspondences.empty ());
}

TEST (SymmetryEstimation, MirrorSymmetricCloudGivesTheTrueSymmetry)
{
  // In the rest pose the figure is its own mirror image: the reflected cloud holds the same
  // points in another order, so with any model each point's descriptor reappears at its
  // mirror point, and the estimate is the true symmetry.
  const SyntheticFigure shape (FigureProportions (), 600, 5);
  const auto cloud = std::make_shared<Cloud> ();
  shape.computeCloud (FigurePose (), *cloud);
  SymmetryEstimation<pcl::PointXYZ> symmetry;
  ASSERT_TRUE (symmetry.setModel (smallModel ()));
  symmetry.setInputCloud (cloud);
  pcl::Correspondences correspondences;
  std::vector<int> self_map;
  ASSERT_TRUE (symmetry.compute (correspondences, self_map));
  ASSERT_EQ (self_map.size (), 600u);
  int right = 0;
  for (int i = 0; i < 600; ++i)
    right += self_map[i] == shape.getSymmetry ()[i];
  EXPECT_GE (right, 594);

  // The same figure lying along y, its mirror axis: reflect along y.
  const auto turned = std::make_shared<Cloud> (*cloud);
  for (auto& p : turned->points)
    std::swap (p.x, p.y);
  EXPECT_FALSE (symmetry.setAxis (3));
  ASSERT_TRUE (symmetry.setAxis (1));
  symmetry.setInputCloud (turned);
  ASSERT_TRUE (symmetry.compute (correspondences, self_map));
  right = 0;
  for (int i = 0; i < 600; ++i)
    right += self_map[i] == shape.getSymmetry ()[i];
  EXPECT_GE (right, 594);
}

TEST (SymmetryEstimation, RefusesWhatItCannotUse)
{
  SymmetryEstimation<pcl::PointXYZ> symmetry;
  pcl::Correspondences correspondences;
  std::vector<int> self_map;
  EXPECT_FALSE (symmetry.compute (correspondences, self_map));  // no cloud
  ASSERT_TRUE (symmetry.setModel (smallModel ()));
  const auto nan_cloud = std::make_shared<Cloud> (3, 1, pcl::PointXYZ (std::numeric_limits<float>::quiet_NaN (), 0, 0));
  symmetry.setInputCloud (nan_cloud);
  EXPECT_FALSE (symmetry.compute (correspondences, self_map));
  EXPECT_TRUE (self_map.empty ());
}

TEST (SymmetryEstimation, ReportsThePlaneOfItsMap)
{
  // The figure in its rest pose is symmetric about x = 0 (centroid at its x): the plane found
  // from the map is that one, turned and moved with the cloud.
  const SyntheticFigure shape (FigureProportions (), 600, 5);
  const auto cloud = std::make_shared<Cloud> ();
  shape.computeCloud (FigurePose (), *cloud);
  const Eigen::Matrix3f turn = Eigen::AngleAxisf (0.7f, Eigen::Vector3f (1, 2, 3).normalized ()).toRotationMatrix ();
  const Eigen::Vector3f shift (0.5f, -2.0f, 1.0f);
  const auto moved = std::make_shared<Cloud> (*cloud);
  for (auto& p : moved->points)
    p.getVector3fMap () = turn * p.getVector3fMap () + shift;
  SymmetryEstimation<pcl::PointXYZ> symmetry;
  ASSERT_TRUE (symmetry.setModel (smallModel ()));
  EXPECT_EQ (symmetry.getSymmetryPlane (), Eigen::Vector4f::Zero ());
  symmetry.setInputCloud (cloud);
  pcl::Correspondences correspondences;
  std::vector<int> self_map;
  ASSERT_TRUE (symmetry.compute (correspondences, self_map));
  Eigen::Vector4f expected;
  ASSERT_TRUE (fitSymmetryPlane (*cloud, shape.getSymmetry (), expected));
  EXPECT_NEAR (std::abs (expected[0]), 1.0f, 1e-4f);
  EXPECT_LT ((symmetry.getSymmetryPlane () - expected).norm (), 1e-3f);

  // The true map of the moved cloud gives the moved plane, whose normal is the turned x.
  Eigen::Vector4f plane;
  ASSERT_TRUE (fitSymmetryPlane (*moved, shape.getSymmetry (), plane));
  const Eigen::Vector3f normal = turn * expected.head<3> ();
  const float sign = plane.head<3> ().dot (normal) < 0 ? -1.0f : 1.0f;
  EXPECT_LT ((sign * plane.head<3> () - normal).norm (), 1e-4f);
  EXPECT_NEAR (sign * plane[3], expected[3] - normal.dot (shift), 1e-4f);
}

TEST (SymmetryEstimation, ThePlaneOfAMapWithAFewWrongPairsStays)
{
  // Points and their mirror images across a known plane; a tenth of the pairs wrong.
  const Eigen::Vector3f normal = Eigen::Vector3f (1.0f, 2.0f, -0.5f).normalized ();
  const float offset = 0.3f;
  Cloud cloud;
  std::vector<int> self_map;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3f p (std::sin (1.3f * i), std::cos (0.7f * i), std::sin (0.37f * i + 1.0f));
    const Eigen::Vector3f mirror = p - 2.0f * (normal.dot (p) + offset) * normal;
    cloud.push_back (pcl::PointXYZ (p.x (), p.y (), p.z ()));
    cloud.push_back (pcl::PointXYZ (mirror.x (), mirror.y (), mirror.z ()));
    self_map.push_back (2 * i + 1);
    self_map.push_back (2 * i);
  }
  for (int i = 0; i < 40; i += 2)
    self_map[std::size_t (i * 10)] = (i * 37 + 5) % 400;
  Eigen::Vector4f plane;
  ASSERT_TRUE (fitSymmetryPlane (cloud, self_map, plane));
  const float sign = plane.head<3> ().dot (normal) < 0 ? -1.0f : 1.0f;
  EXPECT_GT (sign * plane.head<3> ().dot (normal), 0.99f);
  EXPECT_NEAR (sign * plane[3], offset, 0.02f);
  // A map of no pairs (none, or each point to itself) has no plane.
  EXPECT_FALSE (fitSymmetryPlane (cloud, std::vector<int> (400, -1), plane));
  std::vector<int> identity (400);
  std::iota (identity.begin (), identity.end (), 0);
  EXPECT_FALSE (fitSymmetryPlane (cloud, identity, plane));
}

TEST (EmbeddingCorrespondenceEstimation, RunsOnNoMoreThreadsThanItIsGiven)
{
  if (processThreads () == 0)
    GTEST_SKIP () << "no /proc/self/task to count threads in";
  // A model that takes every path of the default one: the principal frame chosen by the
  // vote, local support, and the search by products.
  const PointNetConfig config{{16, 32}, {16}, {32}, 20, 0.1f};
  InputNormalization normalization;
  normalization.mode = InputNormalization::Mode::PRINCIPAL_FRAME;
  const auto model = std::make_shared<EmbeddingModel> (config, normalization);
  model->getNetwork ().initialize (3);
  const auto unitRows = [] (Eigen::Index rows, unsigned seed) {
    std::srand (seed);
    Eigen::MatrixXf out = Eigen::MatrixXf::Random (rows, 20);
    out.rowwise ().normalize ();
    return out;
  };
  model->setReference (unitRows (4096, 1));
  model->setTurnedReference (unitRows (7 * 4096, 2));
  for (const unsigned threads : {1u, 2u}) {
    EmbeddingCorrespondenceEstimation<pcl::PointXYZ> matcher;
    ASSERT_TRUE (matcher.setModel (model));
    matcher.setNumberOfThreads (threads);
    matcher.setInputSource (figure (1, 5000));
    matcher.setInputTarget (figure (2, 5000));
    // The match may use threads that already exist (the OpenMP pool of an earlier run in this
    // process) or add workers up to the count it was given, the calling thread one of them;
    // the watcher is one more.
    const int before = processThreads ();
    std::atomic<bool> done{false};
    std::atomic<int> peak{0};
    std::thread watcher ([&] {
      while (!done) {
        peak = std::max (peak.load (), processThreads ());
        std::this_thread::sleep_for (std::chrono::microseconds (200));
      }
    });
    pcl::Correspondences correspondences;
    const bool computed = matcher.compute (correspondences);
    done = true;
    watcher.join ();
    ASSERT_TRUE (computed);
    EXPECT_EQ (correspondences.size (), 5000u);
    EXPECT_LE (peak.load (), std::max (before, int (threads)) + 1)
        << threads << " threads asked for, " << before << " before the match";
  }
}
