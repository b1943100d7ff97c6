#include <pcl/symmatch/evaluation/geodesic_error.h>

#include "support/fifo.h"
#include "support/temporary_directory.h"
#include "support/test_meshes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

using namespace pcl::symmatch;
using test::Cloud;
using test::Triangles;

namespace {

class GeodesicErrorTest : public ::testing::Test
{
protected:
  void
  SetUp () override
  {
    test::icosphere (3, cloud_, triangles_);
    for (int v = 0; v < static_cast<int> (cloud_.size ()); v += 7)
      truth_.push_back (v);
    truth_.push_back (truth_.front ());  // rows may repeat a vertex, as FAUST-R's do
    for (int v : truth_)
      opposite_.push_back (test::antipode (cloud_, v));
  }

  Cloud cloud_;
  Triangles triangles_;
  std::vector<int> truth_, opposite_;
  test::TemporaryDirectory directory_{"test_geodesic_error"};
};

}  // namespace

TEST_F (GeodesicErrorTest, MeasuresAreaNormalisedGeodesicDistance)
{
  GeodesicError measure;
  std::string error;
  ASSERT_TRUE (measure.compute (cloud_, triangles_, truth_, error)) << error;
  EXPECT_NEAR (measure.getArea (), 4.0 * M_PI, 0.01 * 4.0 * M_PI);  // inscribed: 0.5 % short at 642 vertices
  std::vector<float> errors;
  ASSERT_TRUE (measure.evaluate (truth_, truth_, errors, error)) << error;
  for (float e : errors)
    EXPECT_NEAR (e, 0.0f, 1e-3f);
  // Half a great circle over sqrt (4 pi).
  ASSERT_TRUE (measure.evaluate (opposite_, truth_, errors, error)) << error;
  ASSERT_EQ (errors.size (), truth_.size ());
  for (float e : errors)
    EXPECT_NEAR (e, M_PI / std::sqrt (4.0 * M_PI), 0.02);
}

TEST_F (GeodesicErrorTest, CacheIsReusedAndReplacedWhenStaleOrDamaged)
{
  const std::string path = directory_.path () + "/sphere.geodesics";
  std::string error;
  std::vector<float> computed, loaded;
  GeodesicError first;
  ASSERT_TRUE (first.computeCached (cloud_, triangles_, truth_, path, error)) << error;
  EXPECT_FALSE (first.wasLoaded ());
  ASSERT_TRUE (first.evaluate (opposite_, truth_, computed, error));

  GeodesicError second;
  ASSERT_TRUE (second.computeCached (cloud_, triangles_, truth_, path, error)) << error;
  EXPECT_TRUE (second.wasLoaded ());
  ASSERT_TRUE (second.evaluate (opposite_, truth_, loaded, error));
  EXPECT_EQ (loaded, computed);
  EXPECT_EQ (second.getArea (), first.getArea ());

  // One flipped byte in the distances: the file is not trusted, and is rewritten.
  {
    std::fstream file (path, std::ios::in | std::ios::out | std::ios::binary);
    file.seekg (1000);
    char c;
    file.get (c);
    file.seekp (1000);
    file.put (static_cast<char> (c ^ 0x10));
  }
  GeodesicError damaged;
  ASSERT_TRUE (damaged.computeCached (cloud_, triangles_, truth_, path, error)) << error;
  EXPECT_FALSE (damaged.wasLoaded ());
  ASSERT_TRUE (damaged.evaluate (opposite_, truth_, loaded, error));
  EXPECT_EQ (loaded, computed);

  // A truncated file, then a moved vertex: both computed again.
  std::filesystem::resize_file (path, 500);
  GeodesicError truncated;
  ASSERT_TRUE (truncated.computeCached (cloud_, triangles_, truth_, path, error)) << error;
  EXPECT_FALSE (truncated.wasLoaded ());
  Cloud moved = cloud_;
  moved[3].x += 0.01f;
  GeodesicError stale;
  ASSERT_TRUE (stale.computeCached (moved, triangles_, truth_, path, error)) << error;
  EXPECT_FALSE (stale.wasLoaded ());
  EXPECT_FALSE (directory_.hasTemporaryFiles ());
}

TEST_F (GeodesicErrorTest, AFifoInPlaceOfTheCacheIsReplacedWithoutWaitingForAWriter)
{
  const std::string path = directory_.path () + "/sphere.geodesics";
  ASSERT_TRUE (test::makeFifo (path));
  GeodesicError measure;
  std::string error;
  bool computed = false;
  EXPECT_TRUE (test::returnsWithoutAWriter (
      path, [&] { computed = measure.computeCached (cloud_, triangles_, truth_, path, error); }));
  ASSERT_TRUE (computed) << error;
  EXPECT_FALSE (measure.wasLoaded ());
  EXPECT_TRUE (std::filesystem::is_regular_file (path));
  GeodesicError again;
  ASSERT_TRUE (again.computeCached (cloud_, triangles_, truth_, path, error)) << error;
  EXPECT_TRUE (again.wasLoaded ());
}

TEST_F (GeodesicErrorTest, BadInputIsRefusedWithAReason)
{
  GeodesicError measure;
  std::string error;
  EXPECT_FALSE (measure.compute (cloud_, triangles_, {}, error));
  EXPECT_NE (error.find ("no ground-truth"), std::string::npos) << error;
  EXPECT_FALSE (measure.compute (cloud_, triangles_, {int (cloud_.size ())}, error));
  EXPECT_NE (error.find ("out of range"), std::string::npos) << error;
  EXPECT_FALSE (measure.compute (cloud_, {}, truth_, error));
  EXPECT_NE (error.find ("mesh: no triangles"), std::string::npos) << error;
  EXPECT_FALSE (measure.computeCached (cloud_, triangles_, truth_, directory_.path () + "/no/such/dir/file", error));
  EXPECT_FALSE (error.empty ());

  ASSERT_TRUE (measure.compute (cloud_, triangles_, truth_, error)) << error;
  std::vector<float> errors;
  EXPECT_FALSE (measure.evaluate ({0}, truth_, errors, error));
  EXPECT_NE (error.find ("predicted vertices for"), std::string::npos) << error;
  std::vector<int> predicted = truth_;
  predicted[0] = -1;
  EXPECT_FALSE (measure.evaluate (predicted, truth_, errors, error));
  EXPECT_NE (error.find ("predicted vertex -1 out of range"), std::string::npos) << error;
  std::vector<int> other_truth = truth_;
  other_truth[0] = 1;  // not a source
  EXPECT_FALSE (measure.evaluate (truth_, other_truth, errors, error));
  EXPECT_NE (error.find ("has no distances"), std::string::npos) << error;
}
