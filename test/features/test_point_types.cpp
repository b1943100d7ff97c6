#include <pcl/symmatch/point_types.h>

#include <pcl/common/io.h>
#include <pcl/io/pcd_io.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/registration/correspondence_estimation.h>
#include <pcl/search/kdtree.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

template <typename PointT>
class SignatureTest : public ::testing::Test
{};

using SignatureTypes = ::testing::Types<pcl::SymmatchSignature20, pcl::SymmatchSignature40, pcl::SymmatchSignature60>;
TYPED_TEST_SUITE (SignatureTest, SignatureTypes);

/** \brief n points with values uniform in [-1, 1], optionally rounded to 1/1000 so that the
 * 8 significant digits of an ASCII PCD file hold them exactly.
 */
template <typename PointT>
pcl::PointCloud<PointT>
randomCloud (std::size_t n, unsigned seed, bool round = false)
{
  std::mt19937 rng (seed);
  std::uniform_real_distribution<float> uniform (-1.0f, 1.0f);
  pcl::PointCloud<PointT> cloud;
  cloud.resize (n);
  for (auto& p : cloud)
    for (float& v : p.descriptor)
      v = round ? std::round (uniform (rng) * 1000.0f) / 1000.0f : uniform (rng);
  return cloud;
}

template <typename PointT>
double
squaredDistance (const PointT& a, const PointT& b)
{
  double d = 0;
  for (int i = 0; i < PointT::descriptorSize (); ++i)
    d += (double (a.descriptor[i]) - b.descriptor[i]) * (double (a.descriptor[i]) - b.descriptor[i]);
  return d;
}

/** \brief Index of the point of cloud nearest to query in all k dimensions; skips non-finite points. */
template <typename PointT>
int
bruteForceNearest (const pcl::PointCloud<PointT>& cloud, const PointT& query)
{
  int best = -1;
  double best_distance = std::numeric_limits<double>::infinity ();
  for (std::size_t i = 0; i < cloud.size (); ++i) {
    const double d = squaredDistance (cloud[i], query);
    if (pcl::isFinite (cloud[i]) && d < best_distance) {
      best_distance = d;
      best = int (i);
    }
  }
  return best;
}

template <typename PointT>
void
expectEqualClouds (const pcl::PointCloud<PointT>& a, const pcl::PointCloud<PointT>& b)
{
  ASSERT_EQ (a.size (), b.size ());
  for (std::size_t i = 0; i < a.size (); ++i)
    for (int j = 0; j < PointT::descriptorSize (); ++j)
      ASSERT_EQ (a[i].descriptor[j], b[i].descriptor[j]) << "point " << i << ", value " << j;
}

/** \brief A file name in the temporary directory, removed when the object goes. */
struct TemporaryFile
{
  std::string path;
  explicit TemporaryFile (const std::string& name)
  : path ("/tmp/test_point_types_" + std::to_string (getpid ()) + "_" + name)
  {}
  ~TemporaryFile () { std::remove (path.c_str ()); }
};

}  // namespace

TYPED_TEST (SignatureTest, DescribesItsSize)
{
  constexpr int k = TypeParam::descriptorSize ();
  EXPECT_EQ (sizeof (TypeParam), k * sizeof (float));
  EXPECT_EQ (pcl::DefaultPointRepresentation<TypeParam> ().getNumberOfDimensions (), k);
  EXPECT_EQ (pcl::getFieldsList (pcl::PointCloud<TypeParam> ()), "descriptor");
  const TypeParam zero;
  for (float v : zero.descriptor)
    EXPECT_EQ (v, 0.0f);
  TypeParam p;
  EXPECT_TRUE (pcl::isFinite (p));
  p.descriptor[k - 1] = std::numeric_limits<float>::quiet_NaN ();
  EXPECT_FALSE (pcl::isFinite (p));
}

TYPED_TEST (SignatureTest, KdTreesSearchAllDimensions)
{
  // The target points agree in every value but the last, which is 0, 1, 2, ...; queries differ
  // from each other in the last value only. Trees that saw 3 values would find one neighbour.
  constexpr int k = TypeParam::descriptorSize ();
  pcl::PointCloud<TypeParam> last_only = randomCloud<TypeParam> (1, 3);
  last_only.resize (10, last_only[0]);
  for (int i = 0; i < 10; ++i)
    last_only[i].descriptor[k - 1] = float (i);
  const auto target = last_only.makeShared ();

  pcl::KdTreeFLANN<TypeParam> flann;
  flann.setInputCloud (target);
  pcl::search::KdTree<TypeParam> search;
  search.setInputCloud (target);
  pcl::Indices index;
  std::vector<float> distance;
  for (int i = 0; i < 10; ++i) {
    TypeParam query = last_only[0];
    query.descriptor[k - 1] = float (9 - i) + 0.2f;
    ASSERT_EQ (flann.nearestKSearch (query, 1, index, distance), 1);
    EXPECT_EQ (index[0], 9 - i);
    EXPECT_NEAR (distance[0], 0.04f, 1e-5f);
    ASSERT_EQ (search.nearestKSearch (query, 1, index, distance), 1);
    EXPECT_EQ (index[0], 9 - i);
  }

  // Random clouds, with a NaN point that a non-dense cloud's tree must skip: the neighbour is
  // the brute-force nearest in all k values.
  auto random_target = randomCloud<TypeParam> (300, 4).makeShared ();
  (*random_target)[17].descriptor[k / 2] = std::numeric_limits<float>::quiet_NaN ();
  random_target->is_dense = false;
  const auto queries = randomCloud<TypeParam> (100, 5);
  flann.setInputCloud (random_target);
  search.setInputCloud (random_target);
  for (const auto& query : queries) {
    const int expected = bruteForceNearest (*random_target, query);
    ASSERT_EQ (flann.nearestKSearch (query, 1, index, distance), 1);
    EXPECT_EQ (index[0], expected);
    EXPECT_NEAR (distance[0], squaredDistance ((*random_target)[expected], query), 1e-4);
    ASSERT_EQ (search.nearestKSearch (query, 1, index, distance), 1);
    EXPECT_EQ (index[0], expected);
  }
}

TYPED_TEST (SignatureTest, PrintsEveryValue)
{
  TypeParam p;
  for (int i = 0; i < TypeParam::descriptorSize (); ++i)
    p.descriptor[i] = 0.25f * float (i) - 3.0f;
  std::ostringstream out;
  out << p;
  const std::string text = out.str ();
  ASSERT_GE (text.size (), 2u);
  EXPECT_EQ (text.front (), '(');
  EXPECT_EQ (text.back (), ')');
  std::istringstream in (text.substr (1, text.size () - 2));
  std::vector<float> values;
  for (std::string item; std::getline (in, item, ',');)
    values.push_back (std::stof (item));
  ASSERT_EQ (values.size (), std::size_t (TypeParam::descriptorSize ()));
  for (int i = 0; i < TypeParam::descriptorSize (); ++i)
    EXPECT_EQ (values[i], p.descriptor[i]);
}

TYPED_TEST (SignatureTest, CopiesAndConcatenates)
{
  const auto a = randomCloud<TypeParam> (40, 6);
  const auto b = randomCloud<TypeParam> (25, 7);
  pcl::PointCloud<TypeParam> copy;
  pcl::copyPointCloud (a, copy);
  expectEqualClouds (a, copy);

  pcl::PointCloud<TypeParam> subset;
  pcl::copyPointCloud (a, pcl::Indices{3, 0, 39}, subset);
  ASSERT_EQ (subset.size (), 3u);
  expectEqualClouds (subset, pcl::PointCloud<TypeParam> (a, pcl::Indices{3, 0, 39}));

  pcl::PointCloud<TypeParam> both;
  ASSERT_TRUE (pcl::concatenate (a, b, both));
  ASSERT_EQ (both.size (), 65u);
  pcl::PointCloud<TypeParam> sum = a;
  sum += b;
  expectEqualClouds (both, sum);
  expectEqualClouds (pcl::PointCloud<TypeParam> (both, pcl::Indices{40, 64}),
                     pcl::PointCloud<TypeParam> (b, pcl::Indices{0, 24}));
}

TYPED_TEST (SignatureTest, PcdRoundTrip)
{
  const auto cloud = randomCloud<TypeParam> (50, 8, true);
  for (const bool binary : {true, false}) {
    const TemporaryFile file (std::to_string (TypeParam::descriptorSize ()) + (binary ? ".bin.pcd" : ".ascii.pcd"));
    ASSERT_EQ (pcl::io::savePCDFile (file.path, cloud, binary), 0);
    pcl::PointCloud<TypeParam> loaded;
    ASSERT_EQ (pcl::io::loadPCDFile (file.path, loaded), 0);
    expectEqualClouds (cloud, loaded);

    pcl::PCLPointCloud2 blob;
    ASSERT_EQ (pcl::io::loadPCDFile (file.path, blob), 0);
    ASSERT_EQ (blob.fields.size (), 1u);
    EXPECT_EQ (blob.fields[0].name, "descriptor");
    EXPECT_EQ (blob.fields[0].count, std::uint32_t (TypeParam::descriptorSize ()));
    EXPECT_EQ (blob.fields[0].datatype, pcl::PCLPointField::FLOAT32);
  }
}

TYPED_TEST (SignatureTest, CorrespondenceEstimationIsNearestNeighbourInAllDimensions)
{
  const auto source = randomCloud<TypeParam> (150, 9).makeShared ();
  const auto target = randomCloud<TypeParam> (200, 10).makeShared ();
  pcl::registration::CorrespondenceEstimation<TypeParam, TypeParam> estimation;
  estimation.setInputSource (source);
  estimation.setInputTarget (target);

  pcl::Correspondences correspondences;
  estimation.determineCorrespondences (correspondences);
  ASSERT_EQ (correspondences.size (), source->size ());
  std::vector<int> forward (source->size ());
  for (std::size_t i = 0; i < source->size (); ++i) {
    forward[i] = bruteForceNearest (*target, (*source)[i]);
    EXPECT_EQ (correspondences[i].index_query, int (i));
    EXPECT_EQ (correspondences[i].index_match, forward[i]);
    EXPECT_NEAR (correspondences[i].distance, squaredDistance ((*source)[i], (*target)[forward[i]]), 1e-4);
  }

  pcl::Correspondences reciprocal;
  estimation.determineReciprocalCorrespondences (reciprocal);
  std::vector<std::pair<int, int>> expected, found;
  for (std::size_t i = 0; i < source->size (); ++i)
    if (bruteForceNearest (*source, (*target)[forward[i]]) == int (i))
      expected.emplace_back (int (i), forward[i]);
  for (const auto& c : reciprocal)
    found.emplace_back (c.index_query, c.index_match);
  EXPECT_FALSE (expected.empty ());
  EXPECT_EQ (found, expected);
}
