#include "common/random.h"
#include <pcl/symmatch/model_file.h>

#include "support/fifo.h"
#include "support/temporary_directory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include <sys/resource.h>
#include <sys/stat.h>

using namespace pcl::symmatch;
using pcl::symmatch::test::TemporaryDirectory;
namespace fs = std::filesystem;

namespace {

// Offsets in the file of the small model below (see doc/model_format.md).
constexpr std::size_t kVersionAt = 8, kHeaderSizeAt = 12, kPointCountAt = 16, kPointWidthsAt = 20, kGlobalWidthsAt = 32,
                      kHeadWidthsAt = 40, kEmbeddingAt = 48, kModeAt = 52, kRmsAt = 56, kParameterCountAt = 60,
                      kParametersAt = 68;

/** \brief Bitwise CRC-32 (IEEE), written independently of the library's table version. */
std::uint32_t
referenceCrc32 (const std::string& bytes, std::size_t size)
{
  std::uint32_t crc = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < size; ++i) {
    crc ^= static_cast<unsigned char> (bytes[i]);
    for (int bit = 0; bit < 8; ++bit)
      crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

std::uint32_t
getU32 (const std::string& bytes, std::size_t at)
{
  std::uint32_t value = 0;
  for (int i = 0; i < 4; ++i)
    value |= std::uint32_t (static_cast<unsigned char> (bytes[at + i])) << (8 * i);
  return value;
}

std::uint64_t
getU64 (const std::string& bytes, std::size_t at)
{
  return getU32 (bytes, at) | (std::uint64_t (getU32 (bytes, at + 4)) << 32);
}

void
putU32 (std::string& bytes, std::size_t at, std::uint32_t value)
{
  for (int i = 0; i < 4; ++i)
    bytes[at + i] = static_cast<char> (value >> (8 * i));
}

void
putF32 (std::string& bytes, std::size_t at, float value)
{
  std::uint32_t bits;
  std::memcpy (&bits, &value, sizeof bits);
  putU32 (bytes, at, bits);
}

/** \brief Recomputes the trailing CRC so that a deliberate edit reaches the later checks. */
void
fixChecksum (std::string& bytes)
{
  putU32 (bytes, bytes.size () - 4, referenceCrc32 (bytes, bytes.size () - 4));
}

std::string
readFile (const std::string& path)
{
  std::ifstream in (path, std::ios::binary);
  return std::string (std::istreambuf_iterator<char> (in), std::istreambuf_iterator<char> ());
}

void
writeFile (const std::string& path, const std::string& bytes)
{
  std::ofstream (path, std::ios::binary).write (bytes.data (), std::streamsize (bytes.size ()));
}

Eigen::MatrixXf
randomCloud (Random& random, int points, float offset)
{
  Eigen::MatrixXf cloud (points, 3);
  for (int i = 0; i < points; ++i)
    for (int c = 0; c < 3; ++c)
      cloud (i, c) = float (random.uniform (-1.0, 1.0)) + offset;
  return cloud;
}

void
expectSameModel (const EmbeddingModel& a, const EmbeddingModel& b)
{
  EXPECT_EQ (a.getNetwork ().getConfig (), b.getNetwork ().getConfig ());
  EXPECT_EQ (a.getNormalization (), b.getNormalization ());
  const auto& pa = a.getNetwork ().getParameters ();
  const auto& pb = b.getNetwork ().getParameters ();
  const auto& ba = a.getNetwork ().getBuffers ();
  const auto& bb = b.getNetwork ().getBuffers ();
  ASSERT_EQ (pa.size (), pb.size ());
  ASSERT_EQ (ba.size (), bb.size ());
  EXPECT_EQ (0, std::memcmp (pa.data (), pb.data (), pa.size () * sizeof (float)));
  EXPECT_EQ (0, std::memcmp (ba.data (), bb.data (), ba.size () * sizeof (float)));
}

class ModelFileTest : public ::testing::Test
{
protected:
  void
  SetUp () override
  {
    dir_ = directory_.path ();
    ASSERT_FALSE (dir_.empty ());
    path_ = dir_ + "/model.bin";

    const PointNetConfig config{{8, 16}, {8}, {16, 8}, 4};
    InputNormalization normalization;
    normalization.target_rms = 0.75f;
    model_ = std::make_shared<EmbeddingModel> (config, normalization);
    model_->getNetwork ().initialize (42);
    // A training pass makes the running statistics differ from their initial 0 and 1.
    Random random (7);
    const Eigen::MatrixXf batch = randomCloud (random, 40, 0.0f);
    PointNet<float>::Tape tape;
    ASSERT_TRUE (model_->getNetwork ().forward (batch, {0, 17, 40}, tape));
    bytes_ = serializeModel (*model_);
    parameters_ = model_->getNetwork ().getParameters ().size ();
    buffers_at_ = kParametersAt + 4 * parameters_ + 8;
  }

  /** \brief deserializeModel must fail with a one-line reason; returns it. */
  std::string
  rejection (const std::string& bytes)
  {
    std::string error;
    EXPECT_EQ (nullptr, deserializeModel (bytes, error));
    EXPECT_FALSE (error.empty ());
    EXPECT_EQ (std::string::npos, error.find ('\n'));
    return error;
  }

  TemporaryDirectory directory_{"test_model_file"};
  std::string dir_, path_;
  EmbeddingModel::Ptr model_;
  std::string bytes_;
  std::size_t parameters_ = 0, buffers_at_ = 0;
};

}  // namespace

TEST_F (ModelFileTest, RoundTripIsBitExact)
{
  const PointNet<float> fresh (model_->getNetwork ().getConfig ());
  ASSERT_NE (fresh.getBuffers (), model_->getNetwork ().getBuffers ()) << "running statistics were not updated";

  std::string error;
  ASSERT_TRUE (saveModel (*model_, path_, error)) << error;
  EXPECT_EQ (bytes_, readFile (path_));
  const EmbeddingModel::Ptr loaded = loadModel (path_, error);
  ASSERT_NE (nullptr, loaded) << error;
  expectSameModel (*model_, *loaded);

  Random random (11);
  const Eigen::MatrixXf cloud = randomCloud (random, 30, 5.0f);
  Eigen::MatrixXf expected, actual;
  ASSERT_TRUE (model_->embed (cloud, expected));
  ASSERT_TRUE (loaded->embed (cloud, actual));
  ASSERT_EQ (expected.rows (), actual.rows ());
  ASSERT_EQ (expected.cols (), actual.cols ());
  EXPECT_EQ (0, std::memcmp (expected.data (), actual.data (), std::size_t (expected.size ()) * sizeof (float)));
}

TEST_F (ModelFileTest, DefaultArchitectureRoundTrips)
{
  EmbeddingModel model;
  model.getNetwork ().initialize (3);
  model.setNormalization ({InputNormalization::Mode::NONE, 2.5f});
  std::string error;
  ASSERT_TRUE (saveModel (model, path_, error)) << error;
  const EmbeddingModel::Ptr loaded = loadModel (path_, error);
  ASSERT_NE (nullptr, loaded) << error;
  EXPECT_EQ (PointNetConfig (), loaded->getNetwork ().getConfig ());
  expectSameModel (model, *loaded);
}

TEST_F (ModelFileTest, LayoutMatchesTheDocumentation)
{
  ASSERT_EQ (0xCBF43926u, referenceCrc32 ("123456789", 9));  // the CRC-32 check value
  const std::size_t buffers = model_->getNetwork ().getBuffers ().size ();
  ASSERT_EQ (60 + 20 + 4 * parameters_ + 4 * buffers, bytes_.size ());
  EXPECT_EQ ("SYMMATCH", bytes_.substr (0, 8));
  EXPECT_EQ (1u, getU32 (bytes_, kVersionAt));
  EXPECT_EQ (60u, getU32 (bytes_, kHeaderSizeAt));
  EXPECT_EQ (2u, getU32 (bytes_, kPointCountAt));
  EXPECT_EQ (8u, getU32 (bytes_, kPointWidthsAt));
  EXPECT_EQ (16u, getU32 (bytes_, kPointWidthsAt + 4));
  EXPECT_EQ (1u, getU32 (bytes_, kGlobalWidthsAt - 4));
  EXPECT_EQ (8u, getU32 (bytes_, kGlobalWidthsAt));
  EXPECT_EQ (2u, getU32 (bytes_, kHeadWidthsAt - 4));
  EXPECT_EQ (16u, getU32 (bytes_, kHeadWidthsAt));
  EXPECT_EQ (8u, getU32 (bytes_, kHeadWidthsAt + 4));
  EXPECT_EQ (4u, getU32 (bytes_, kEmbeddingAt));
  EXPECT_EQ (1u, getU32 (bytes_, kModeAt));
  EXPECT_EQ (0x3F400000u, getU32 (bytes_, kRmsAt));  // 0.75f
  EXPECT_EQ (parameters_, getU64 (bytes_, kParameterCountAt));
  std::uint32_t first_bits;
  std::memcpy (&first_bits, model_->getNetwork ().getParameters ().data (), 4);
  EXPECT_EQ (first_bits, getU32 (bytes_, kParametersAt));
  EXPECT_EQ (buffers, getU64 (bytes_, buffers_at_ - 8));
  EXPECT_EQ (referenceCrc32 (bytes_, bytes_.size () - 4), getU32 (bytes_, bytes_.size () - 4));
}

TEST_F (ModelFileTest, MissingFileIsRejected)
{
  std::string error;
  EXPECT_EQ (nullptr, loadModel (dir_ + "/absent.bin", error));
  EXPECT_NE (std::string::npos, error.find ("No such file")) << error;
  EXPECT_NE (std::string::npos, error.find ("absent.bin")) << error;
}

TEST_F (ModelFileTest, DirectoryIsRejected)
{
  std::string error;
  EXPECT_EQ (nullptr, loadModel (dir_, error));
  EXPECT_NE (std::string::npos, error.find ("cannot read")) << error;
}

TEST_F (ModelFileTest, FifoIsRejectedWithoutWaitingForAWriter)
{
  const std::string fifo = dir_ + "/model.fifo";
  ASSERT_TRUE (test::makeFifo (fifo));
  std::string error;
  EmbeddingModel::Ptr model;
  EXPECT_TRUE (test::returnsWithoutAWriter (fifo, [&] { model = loadModel (fifo, error); }));
  EXPECT_EQ (nullptr, model);
  EXPECT_NE (std::string::npos, error.find ("not a regular file")) << error;
  EXPECT_NE (std::string::npos, error.find ("model.fifo")) << error;
}

TEST_F (ModelFileTest, EmptyFileIsRejected)
{
  writeFile (path_, "");
  std::string error;
  EXPECT_EQ (nullptr, loadModel (path_, error));
  EXPECT_NE (std::string::npos, error.find ("empty")) << error;
}

TEST_F (ModelFileTest, EveryTruncationIsRejected)
{
  for (std::size_t size = 1; size < bytes_.size (); ++size) {
    const std::string error = rejection (bytes_.substr (0, size));
    EXPECT_NE (std::string::npos, error.find ("truncated")) << "at " << size << ": " << error;
  }
  writeFile (path_, bytes_.substr (0, bytes_.size () - 1));
  std::string error;
  EXPECT_EQ (nullptr, loadModel (path_, error));
  EXPECT_NE (std::string::npos, error.find ("truncated")) << error;
}

TEST_F (ModelFileTest, EveryFlippedByteIsRejected)
{
  for (unsigned char mask : {0x01, 0x80, 0xFF})
    for (std::size_t at = 0; at < bytes_.size (); ++at) {
      std::string bytes = bytes_;
      bytes[at] = static_cast<char> (bytes[at] ^ mask);
      const std::string error = rejection (bytes);
      if (at < kVersionAt) {
        EXPECT_NE (std::string::npos, error.find ("not a pcl_symmatch model file")) << at << ": " << error;
      }
      else if (at < kHeaderSizeAt) {
        EXPECT_NE (std::string::npos, error.find ("version")) << at << ": " << error;
      }
      else if (at >= kParametersAt && at < buffers_at_ - 8) {
        // Value fields fail the checksum; length fields may fail the structure first.
        EXPECT_NE (std::string::npos, error.find ("checksum")) << at << ": " << error;
      }
    }
}

TEST_F (ModelFileTest, WrongMagicIsRejected)
{
  std::string bytes = bytes_;
  bytes[3] = 'X';
  EXPECT_NE (std::string::npos, rejection (bytes).find ("not a pcl_symmatch model file"));
  writeFile (path_, "ply\nformat ascii 1.0\n");
  std::string error;
  EXPECT_EQ (nullptr, loadModel (path_, error));
  EXPECT_NE (std::string::npos, error.find ("not a pcl_symmatch model file")) << error;
}

TEST_F (ModelFileTest, NewerVersionIsRejected)
{
  std::string bytes = bytes_;
  putU32 (bytes, kVersionAt, 5);
  fixChecksum (bytes);
  const std::string error = rejection (bytes);
  EXPECT_NE (std::string::npos, error.find ("model format version 5, this build reads 1 to 4")) << error;
}

namespace {

/** \brief The test's model normalising into the principal frame, with rows reference rows. */
EmbeddingModel::Ptr
principalFrameModel (const EmbeddingModel& base, int rows)
{
  auto model = std::make_shared<EmbeddingModel> (base);
  model->setNormalization ({InputNormalization::Mode::PRINCIPAL_FRAME, 0.5f});
  Random random (19);
  Eigen::MatrixXf reference = randomCloud (random, rows, 0.0f).leftCols (base.getEmbeddingSize () - 1);
  reference.conservativeResize (rows, base.getEmbeddingSize ());
  reference.col (base.getEmbeddingSize () - 1).setOnes ();
  reference.rowwise ().normalize ();
  model->setReference (reference);
  return model;
}

}  // namespace

TEST_F (ModelFileTest, APrincipalFrameModelKeepsItsReferenceInVersionTwo)
{
  const EmbeddingModel::Ptr model = principalFrameModel (*model_, 12);
  const std::string bytes = serializeModel (*model);
  EXPECT_EQ (getU32 (bytes, kVersionAt), 2u);
  EXPECT_EQ (getU32 (bytes_, kVersionAt), 1u);  // without a reference, the version-1 bytes
  // The reference follows the buffers: its count, then the values row after row.
  const std::size_t reference_at = buffers_at_ + 4 * model_->getNetwork ().getBuffers ().size ();
  EXPECT_EQ (getU64 (bytes, reference_at), 12u * 4u);
  EXPECT_EQ (bytes.size (), reference_at + 8 + 4 * 48 + 4);
  std::string error;
  ASSERT_TRUE (saveModel (*model, path_, error)) << error;
  EXPECT_EQ (bytes, readFile (path_));
  const EmbeddingModel::Ptr loaded = loadModel (path_, error);
  ASSERT_NE (nullptr, loaded) << error;
  expectSameModel (*model, *loaded);
  EXPECT_TRUE (loaded->getReference ().cwiseEqual (model->getReference ()).all ());
  EXPECT_EQ (serializeModel (*loaded), bytes);

  for (std::size_t size = 1; size < bytes.size (); ++size)
    EXPECT_NE (std::string::npos, rejection (bytes.substr (0, size)).find ("truncated")) << "at " << size;
  for (std::size_t at = reference_at + 8; at < bytes.size () - 4; ++at) {
    std::string flipped = bytes;
    flipped[at] = static_cast<char> (flipped[at] ^ 0x01);
    EXPECT_NE (std::string::npos, rejection (flipped).find ("checksum")) << at;
  }
}

TEST_F (ModelFileTest, AReferenceGoesWithThePrincipalFrameOnly)
{
  std::string error;
  EmbeddingModel::Ptr model = principalFrameModel (*model_, 3);
  model->setReference (Eigen::MatrixXf ());
  EXPECT_FALSE (saveModel (*model, path_, error));
  EXPECT_NE (std::string::npos, error.find ("no reference embeddings")) << error;
  EXPECT_FALSE (fs::exists (path_));

  model = principalFrameModel (*model_, 3);
  model->setNormalization ({InputNormalization::Mode::CENTROID_RMS, 0.5f});
  EXPECT_FALSE (saveModel (*model, path_, error));
  EXPECT_NE (std::string::npos, error.find ("does not normalise into the principal frame")) << error;

  model = principalFrameModel (*model_, 3);
  Eigen::MatrixXf reference = model->getReference ();
  reference (1, 2) = std::numeric_limits<float>::quiet_NaN ();
  model->setReference (reference);
  EXPECT_FALSE (saveModel (*model, path_, error));
  EXPECT_NE (std::string::npos, error.find ("reference value 6 is not finite")) << error;

  model = principalFrameModel (*model_, 3);
  model->setReference (Eigen::MatrixXf::Ones (2, 6));  // 12 values, but rows of 6, not 4
  EXPECT_FALSE (saveModel (*model, path_, error));
  EXPECT_NE (std::string::npos, error.find ("not the embedding size 4")) << error;

  // A version-2 file whose reference is no whole number of rows, or empty.
  const std::string bytes = serializeModel (*principalFrameModel (*model_, 3));
  const std::size_t reference_at = buffers_at_ + 4 * model_->getNetwork ().getBuffers ().size ();
  std::string cut = bytes.substr (0, reference_at);
  cut += std::string ("\x0b\0\0\0\0\0\0\0", 8) + bytes.substr (reference_at + 8, 44) + std::string (4, '\0');
  fixChecksum (cut);
  EXPECT_NE (std::string::npos, rejection (cut).find ("not rows of 4"));
  std::string empty = bytes.substr (0, reference_at) + std::string (8, '\0') + std::string (4, '\0');
  fixChecksum (empty);
  EXPECT_NE (std::string::npos, rejection (empty).find ("without reference embeddings"));
  // A version-1 file cannot say it normalises into the principal frame.
  std::string v1 = bytes_;
  putU32 (v1, kModeAt, 2);
  fixChecksum (v1);
  EXPECT_NE (std::string::npos, rejection (v1).find ("no reference embeddings"));
}

TEST_F (ModelFileTest, TurnedReferenceFollowsTheReferenceInVersionThree)
{
  const EmbeddingModel::Ptr model = principalFrameModel (*model_, 3);
  const Eigen::MatrixXf turned = principalFrameModel (*model_, 21)->getReference ();  // 7 turns of 3 rows
  model->setTurnedReference (turned);
  const std::string bytes = serializeModel (*model);
  EXPECT_EQ (getU32 (bytes, kVersionAt), 3u);
  const std::size_t reference_at = buffers_at_ + 4 * model_->getNetwork ().getBuffers ().size ();
  const std::size_t turned_at = reference_at + 8 + 4 * 12;
  EXPECT_EQ (getU64 (bytes, turned_at), 21u * 4u);
  EXPECT_EQ (bytes.size (), turned_at + 8 + 4 * 84 + 4);
  std::string error;
  ASSERT_TRUE (saveModel (*model, path_, error)) << error;
  const EmbeddingModel::Ptr loaded = loadModel (path_, error);
  ASSERT_NE (nullptr, loaded) << error;
  EXPECT_TRUE (loaded->getReference ().cwiseEqual (model->getReference ()).all ());
  EXPECT_TRUE (loaded->getTurnedReference ().cwiseEqual (turned).all ());
  EXPECT_EQ (serializeModel (*loaded), bytes);
  for (std::size_t size = turned_at; size < bytes.size (); ++size)
    EXPECT_NE (std::string::npos, rejection (bytes.substr (0, size)).find ("truncated")) << "at " << size;

  // Not seven turns of the reference's rows, a value that is not finite, or none at all.
  model->setTurnedReference (turned.topRows (20));
  EXPECT_FALSE (saveModel (*model, path_, error));
  EXPECT_NE (std::string::npos, error.find ("not 7 times the reference's 12")) << error;
  Eigen::MatrixXf bad = turned;
  bad (2, 1) = std::numeric_limits<float>::infinity ();
  model->setTurnedReference (bad);
  EXPECT_FALSE (saveModel (*model, path_, error));
  EXPECT_NE (std::string::npos, error.find ("turned reference value 9 is not finite")) << error;
  std::string empty = bytes.substr (0, turned_at) + std::string (8, '\0') + std::string (4, '\0');
  fixChecksum (empty);
  EXPECT_NE (std::string::npos, rejection (empty).find ("a version 3 model file without turned reference embeddings"));
}

TEST_F (ModelFileTest, ALocalSupportModelIsVersionFourWithItsRadius)
{
  PointNetConfig config = model_->getNetwork ().getConfig ();
  config.local_radius = 0.25f;
  for (const bool principal : {false, true}) {
    EmbeddingModel::Ptr model = std::make_shared<EmbeddingModel> (config, model_->getNormalization ());
    model->getNetwork ().initialize (43);
    if (principal) {
      model->setNormalization ({InputNormalization::Mode::PRINCIPAL_FRAME, 0.5f});
      model->setReference (principalFrameModel (*model_, 3)->getReference ());
    }
    const std::string bytes = serializeModel (*model);
    EXPECT_EQ (getU32 (bytes, kVersionAt), 4u);
    // The radius ends the header; both reference sections follow the buffers, empty or not.
    EXPECT_EQ (getU32 (bytes, kHeaderSizeAt), kParameterCountAt + 4);
    EXPECT_EQ (getU32 (bytes, kParameterCountAt), 0x3E800000u);                      // 0.25f
    EXPECT_EQ (model->getNetwork ().getParameters ().size (), parameters_ + 3 * 8);  // the first layer's 8 directions
    const std::size_t reference_at = buffers_at_ + 4 + 4 * 3 * 8 + 4 * model_->getNetwork ().getBuffers ().size ();
    const std::size_t reference_values = principal ? 12 : 0;  // 3 rows of 4
    EXPECT_EQ (getU64 (bytes, reference_at), reference_values);
    EXPECT_EQ (getU64 (bytes, reference_at + 8 + 4 * reference_values), 0u);
    EXPECT_EQ (bytes.size (), reference_at + 8 + 4 * reference_values + 8 + 4);
    std::string error;
    const EmbeddingModel::Ptr loaded = deserializeModel (bytes, error);
    ASSERT_NE (nullptr, loaded) << error;
    expectSameModel (*model, *loaded);
    EXPECT_EQ (serializeModel (*loaded), bytes);
    for (std::size_t size = 1; size < bytes.size (); ++size)
      EXPECT_NE (std::string::npos, rejection (bytes.substr (0, size)).find ("truncated")) << "at " << size;
    // A radius that is not positive, or not a number, describes no network with local support.
    for (const float bad : {0.0f, -1.0f, std::numeric_limits<float>::quiet_NaN ()}) {
      std::string edited = bytes;
      putF32 (edited, kParameterCountAt, bad);
      fixChecksum (edited);
      EXPECT_NE (std::string::npos, rejection (edited).find ("local radius")) << bad;
    }
  }
}

TEST_F (ModelFileTest, ChecksumMismatchIsReported)
{
  std::string bytes = bytes_;
  putU32 (bytes, bytes.size () - 4, getU32 (bytes, bytes.size () - 4) + 1);
  EXPECT_NE (std::string::npos, rejection (bytes).find ("corrupted (checksum mismatch)"));
}

TEST_F (ModelFileTest, InvalidArchitectureIsRejected)
{
  const struct
  {
    std::size_t at;
    std::uint32_t value;
    const char* reason;
  } cases[] = {{kPointWidthsAt, 0, "per-point width 0 is outside"},
               {kPointWidthsAt + 4, 100000, "per-point width 100000 is outside"},
               {kGlobalWidthsAt, 0xFFFFFFFFu, "global width 4294967295 is outside"},
               {kHeadWidthsAt, 65537, "head width 65537 is outside"},
               {kEmbeddingAt, 0, "embedding size 0 is outside"},
               {kPointCountAt, 65, "at most 64"},
               {kPointCountAt, 0xFFFFFFFFu, "at most 64"}};
  for (const auto& c : cases) {
    std::string bytes = bytes_;
    putU32 (bytes, c.at, c.value);
    fixChecksum (bytes);
    const std::string error = rejection (bytes);
    EXPECT_NE (std::string::npos, error.find (c.reason)) << error;
  }
}

TEST_F (ModelFileTest, HugeValidArchitectureIsRejectedBeforeAllocating)
{
  // Valid widths whose network would need hundreds of gigabytes: the counts give it away.
  std::string bytes = bytes_;
  for (std::size_t at :
       {kPointWidthsAt, kPointWidthsAt + 4, kGlobalWidthsAt, kHeadWidthsAt, kHeadWidthsAt + 4, kEmbeddingAt})
    putU32 (bytes, at, 65536);
  fixChecksum (bytes);
  const std::string error = rejection (bytes);
  EXPECT_NE (std::string::npos, error.find ("parameter count")) << error;
}

TEST_F (ModelFileTest, CountsNotMatchingTheArchitectureAreRejected)
{
  std::string bytes = bytes_;
  putU32 (bytes, kEmbeddingAt, 5);
  fixChecksum (bytes);
  EXPECT_NE (std::string::npos, rejection (bytes).find ("parameter count"));

  // One parameter fewer: the file stays self-consistent, the architecture does not.
  bytes = bytes_;
  bytes.erase (kParametersAt, 4);
  putU32 (bytes, kParameterCountAt, std::uint32_t (parameters_ - 1));
  fixChecksum (bytes);
  EXPECT_NE (std::string::npos, rejection (bytes).find ("parameter count"));

  bytes = bytes_;
  putU32 (bytes, kParameterCountAt, std::uint32_t (parameters_ + 1000));
  fixChecksum (bytes);
  EXPECT_NE (std::string::npos, rejection (bytes).find ("truncated"));

  bytes = bytes_;
  putU32 (bytes, kHeaderSizeAt, 64);
  fixChecksum (bytes);
  EXPECT_NE (std::string::npos, rejection (bytes).find ("header size"));
}

TEST_F (ModelFileTest, NonFiniteValuesAreRejected)
{
  std::string bytes = bytes_;
  putF32 (bytes, kParametersAt + 4 * 10, std::numeric_limits<float>::quiet_NaN ());
  fixChecksum (bytes);
  EXPECT_NE (std::string::npos, rejection (bytes).find ("parameter 10 is not finite"));

  bytes = bytes_;
  putF32 (bytes, buffers_at_ + 4 * 3, std::numeric_limits<float>::infinity ());
  fixChecksum (bytes);
  EXPECT_NE (std::string::npos, rejection (bytes).find ("not finite"));
}

TEST_F (ModelFileTest, NegativeRunningVarianceIsRejected)
{
  // The first layer (width 8) stores 8 means, then 8 variances.
  std::string bytes = bytes_;
  putF32 (bytes, buffers_at_ + 4 * 8, -1.0f);
  fixChecksum (bytes);
  EXPECT_NE (std::string::npos, rejection (bytes).find ("variance 8 is negative"));

  // A negative mean is fine.
  bytes = bytes_;
  putF32 (bytes, buffers_at_, -1.0f);
  fixChecksum (bytes);
  std::string error;
  EXPECT_NE (nullptr, deserializeModel (bytes, error)) << error;
}

TEST_F (ModelFileTest, InvalidNormalizationIsRejected)
{
  std::string bytes = bytes_;
  putU32 (bytes, kModeAt, 7);
  fixChecksum (bytes);
  EXPECT_NE (std::string::npos, rejection (bytes).find ("mode 7"));
  for (float rms : {0.0f, -1.0f, std::numeric_limits<float>::quiet_NaN ()}) {
    bytes = bytes_;
    putF32 (bytes, kRmsAt, rms);
    fixChecksum (bytes);
    EXPECT_NE (std::string::npos, rejection (bytes).find ("scale"));
  }
}

TEST_F (ModelFileTest, TrailingBytesAreRejected)
{
  EXPECT_NE (std::string::npos, rejection (bytes_ + "junk").find ("4 trailing bytes"));
  writeFile (path_, bytes_ + std::string (1, '\0'));
  std::string error;
  EXPECT_EQ (nullptr, loadModel (path_, error));
  EXPECT_NE (std::string::npos, error.find ("trailing")) << error;
}

TEST_F (ModelFileTest, OverwriteLeavesNoTemporaryFiles)
{
  std::string error;
  ASSERT_TRUE (saveModel (*model_, path_, error)) << error;
  struct stat st;
  ASSERT_EQ (0, ::stat (path_.c_str (), &st));
  EXPECT_EQ (0644u, st.st_mode & 07777u);

  ASSERT_EQ (0, ::chmod (path_.c_str (), 0640));
  EmbeddingModel other (model_->getNetwork ().getConfig ());
  other.getNetwork ().initialize (99);
  ASSERT_TRUE (saveModel (other, path_, error)) << error;
  ASSERT_EQ (0, ::stat (path_.c_str (), &st));
  EXPECT_EQ (0640u, st.st_mode & 07777u);
  EXPECT_FALSE (directory_.hasTemporaryFiles ());
  const EmbeddingModel::Ptr loaded = loadModel (path_, error);
  ASSERT_NE (nullptr, loaded) << error;
  expectSameModel (other, *loaded);
}

TEST_F (ModelFileTest, SaveIntoMissingDirectoryFails)
{
  std::string error;
  EXPECT_FALSE (saveModel (*model_, dir_ + "/missing/model.bin", error));
  EXPECT_NE (std::string::npos, error.find ("No such file")) << error;
  EXPECT_FALSE (fs::exists (dir_ + "/missing"));
}

TEST_F (ModelFileTest, SaveOverADirectoryFailsAndCleansUp)
{
  ASSERT_TRUE (fs::create_directory (path_));
  std::string error;
  EXPECT_FALSE (saveModel (*model_, path_, error));
  EXPECT_NE (std::string::npos, error.find ("cannot replace")) << error;
  EXPECT_TRUE (fs::is_directory (path_));
  EXPECT_FALSE (directory_.hasTemporaryFiles ());
}

TEST_F (ModelFileTest, FailedWriteKeepsThePreviousFile)
{
  std::string error;
  ASSERT_TRUE (saveModel (*model_, path_, error)) << error;
  EmbeddingModel other (model_->getNetwork ().getConfig ());
  other.getNetwork ().initialize (99);

  // A file size limit makes the write itself fail, even as root.
  rlimit saved;
  ASSERT_EQ (0, ::getrlimit (RLIMIT_FSIZE, &saved));
  rlimit limited = saved;
  limited.rlim_cur = 1024;
  const auto previous_handler = std::signal (SIGXFSZ, SIG_IGN);
  ASSERT_EQ (0, ::setrlimit (RLIMIT_FSIZE, &limited));
  const bool saved_ok = saveModel (other, path_, error);
  ASSERT_EQ (0, ::setrlimit (RLIMIT_FSIZE, &saved));
  std::signal (SIGXFSZ, previous_handler);

  EXPECT_FALSE (saved_ok);
  EXPECT_NE (std::string::npos, error.find ("cannot write")) << error;
  EXPECT_FALSE (directory_.hasTemporaryFiles ());
  const EmbeddingModel::Ptr loaded = loadModel (path_, error);
  ASSERT_NE (nullptr, loaded) << error;
  expectSameModel (*model_, *loaded);
}

TEST_F (ModelFileTest, UnloadableModelIsNotSaved)
{
  std::string error;
  ASSERT_TRUE (saveModel (*model_, path_, error)) << error;
  EmbeddingModel broken (model_->getNetwork ().getConfig ());
  broken.getNetwork ().getParameters ()[5] = std::numeric_limits<float>::quiet_NaN ();
  EXPECT_FALSE (saveModel (broken, path_, error));
  EXPECT_NE (std::string::npos, error.find ("not finite")) << error;

  EmbeddingModel bad_scale (model_->getNetwork ().getConfig (), {InputNormalization::Mode::NONE, 0.0f});
  EXPECT_FALSE (saveModel (bad_scale, path_, error));
  EXPECT_NE (std::string::npos, error.find ("scale")) << error;

  const EmbeddingModel::Ptr loaded = loadModel (path_, error);
  ASSERT_NE (nullptr, loaded) << error;
  expectSameModel (*model_, *loaded);
  EXPECT_FALSE (directory_.hasTemporaryFiles ());
}

TEST_F (ModelFileTest, EveryShippedModelReadsAndWritesBackBitForBit)
{
  // The format and its reader and writer are one: a shipped model written back is the file
  // it was read from, byte for byte.
  std::size_t models = 0;
  for (const fs::directory_entry& entry : fs::directory_iterator (SYMMATCH_MODELS_DIR)) {
    if (entry.path ().extension () != ".model")
      continue;
    SCOPED_TRACE (entry.path ().string ());
    std::string error;
    const EmbeddingModel::Ptr model = loadModel (entry.path ().string (), error);
    ASSERT_NE (nullptr, model) << error;
    ASSERT_TRUE (saveModel (*model, path_, error)) << error;
    EXPECT_EQ (readFile (entry.path ().string ()), readFile (path_));
    ++models;
  }
  EXPECT_GE (models, 2u);
}
