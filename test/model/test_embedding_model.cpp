#include "common/random.h"
#include <pcl/symmatch/data/synthetic_figure.h>
#include <pcl/symmatch/embedding_model.h>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <limits>
#include <vector>

using namespace pcl::symmatch;

namespace {

EmbeddingModel
smallModel ()
{
  const PointNetConfig config{{16, 32}, {16}, {32}, 8};
  EmbeddingModel model (config);
  model.getNetwork ().initialize (1);
  return model;
}

}  // namespace

TEST (InputNormalization, CentresAndScalesToTheTargetRms)
{
  const SyntheticFigure figure (FigureProportions (), 500, 2);
  const Eigen::MatrixXf points = figure.computePoints (FigurePose ());
  InputNormalization normalization;
  normalization.target_rms = 0.7f;
  Eigen::MatrixXf normalized;
  ASSERT_TRUE (normalization.apply (Eigen::MatrixXf ((points * 250.0f).rowwise () + Eigen::RowVector3f (9, -4, 30)),
                                    normalized));
  EXPECT_LT (normalized.colwise ().mean ().norm (), 1e-5);
  EXPECT_NEAR (std::sqrt (normalized.squaredNorm () / 500.0), 0.7, 1e-5);

  normalization.mode = InputNormalization::Mode::NONE;
  ASSERT_TRUE (normalization.apply (points, normalized));
  EXPECT_EQ (normalized, points);
}

TEST (InputNormalization, RejectsDegenerateInput)
{
  const InputNormalization normalization;
  Eigen::MatrixXf out;
  EXPECT_FALSE (normalization.apply (Eigen::MatrixXf (0, 3), out));
  EXPECT_FALSE (normalization.apply (Eigen::MatrixXf::Zero (4, 2), out));
  EXPECT_FALSE (normalization.apply (Eigen::MatrixXf::Constant (4, 3, 2.5f), out));  // no extent
  Eigen::MatrixXf nan_cloud = Eigen::MatrixXf::Random (4, 3);
  nan_cloud (1, 2) = std::numeric_limits<float>::quiet_NaN ();
  EXPECT_FALSE (normalization.apply (nan_cloud, out));

  std::string reason;
  InputNormalization bad;
  bad.target_rms = 0;
  EXPECT_FALSE (bad.isValid (reason));
  bad.target_rms = std::numeric_limits<float>::infinity ();
  EXPECT_FALSE (bad.isValid (reason));
  bad = InputNormalization ();
  bad.mode = InputNormalization::Mode (7);
  EXPECT_FALSE (bad.isValid (reason));
  EXPECT_NE (reason.find ("mode"), std::string::npos);
  EXPECT_TRUE (InputNormalization ().isValid (reason));
}

TEST (EmbeddingModel, DescriptorsIgnorePositionAndUnit)
{
  // The same figure in metres at the origin, in millimetres far from it: the same descriptors.
  const EmbeddingModel model = smallModel ();
  const SyntheticFigure figure (FigureProportions (), 400, 3);
  const Eigen::MatrixXf metres = figure.computePoints (FigurePose::randomPose (4));
  const Eigen::MatrixXf millimetres = (metres * 1000.0f).rowwise () + Eigen::RowVector3f (2500, -800, 100);
  Eigen::MatrixXf a, b;
  ASSERT_TRUE (model.embed (metres, a, 2));
  ASSERT_TRUE (model.embed (millimetres, b, 2));
  ASSERT_EQ (a.rows (), 400);
  ASSERT_EQ (a.cols (), 8);
  EXPECT_LT ((a - b).cwiseAbs ().maxCoeff (), 1e-4f);
  EXPECT_EQ (model.getEmbeddingSize (), 8);
}

TEST (EmbeddingModel, SubsetAveragingEmbedsRandomPartsAlwaysAlike)
{
  const EmbeddingModel model = smallModel ();
  const SyntheticFigure figure (FigureProportions (), 600, 3);
  const Eigen::MatrixXf points = figure.computePoints (FigurePose::randomPose (5));
  Eigen::MatrixXf plain, none, averaged, again, one_part, shifted;
  ASSERT_TRUE (model.embed (points, plain, 2));
  // No rounds: the whole cloud once, bit for bit.
  ASSERT_TRUE (model.embed (points, none, 2, nullptr, FrameChoice::CHOOSE, SubsetAveraging{0, 100}));
  EXPECT_EQ (none, plain);
  // Four rounds of six parts of 100 points: unit rows, the same on every call and for the
  // cloud moved and scaled, and not the whole cloud's embedding (each part is pooled alone).
  const SubsetAveraging averaging{4, 100};
  ASSERT_TRUE (model.embed (points, averaged, 2, nullptr, FrameChoice::CHOOSE, averaging));
  ASSERT_TRUE (model.embed (points, again, 1, nullptr, FrameChoice::CHOOSE, averaging));
  ASSERT_TRUE (model.embed ((points * 30.0f).rowwise () + Eigen::RowVector3f (5, 6, 7), shifted, 2, nullptr,
                            FrameChoice::CHOOSE, averaging));
  ASSERT_EQ (averaged.rows (), 600);
  ASSERT_EQ (averaged.cols (), 8);
  EXPECT_LT ((averaged.rowwise ().norm ().array () - 1.0f).abs ().maxCoeff (), 1e-5f);
  EXPECT_LT ((averaged - again).cwiseAbs ().maxCoeff (), 1e-5f);
  EXPECT_LT ((averaged - shifted).cwiseAbs ().maxCoeff (), 1e-4f);
  EXPECT_GT ((averaged - plain).cwiseAbs ().maxCoeff (), 1e-3f);
  // Fewer points than one and a half parts: one part, the whole cloud, once.
  ASSERT_TRUE (model.embed (points, one_part, 2, nullptr, FrameChoice::CHOOSE, SubsetAveraging{4, 500}));
  EXPECT_EQ (one_part, plain);
}

TEST (EmbeddingModel, SubsetAveragingIsTheMeanOfEachPartsEmbedding)
{
  // The averaging redone by hand: rounds of random permutations (Random of the averaging's
  // seed) cut into equal parts, each part embedded as a cloud of its own, the sums normalised.
  const EmbeddingModel model = smallModel ();
  const SyntheticFigure figure (FigureProportions (), 500, 3);
  const Eigen::MatrixXf points = figure.computePoints (FigurePose::randomPose (6));
  const SubsetAveraging averaging{3, 160};  // 500 / 160 rounds to 3 parts
  Eigen::MatrixXf averaged;
  ASSERT_TRUE (model.embed (points, averaged, 2, nullptr, FrameChoice::CHOOSE, averaging));
  std::vector<InputTransform> candidates;
  ASSERT_TRUE (model.getNormalization ().candidates (points, candidates));
  const Eigen::MatrixXf cloud = candidates.front ().apply (points);
  Random random (subset_averaging_seed);
  Eigen::MatrixXf sum = Eigen::MatrixXf::Zero (500, 8);
  for (int r = 0; r < 3; ++r) {
    const std::vector<int> order = random.sampleWithoutReplacement (500, 500);
    for (int p = 0; p < 3; ++p) {
      const int begin = p * 500 / 3, end = (p + 1) * 500 / 3;
      Eigen::MatrixXf part (end - begin, 3), part_embedding;
      for (int i = begin; i < end; ++i)
        part.row (i - begin) = cloud.row (order[std::size_t (i)]);
      ASSERT_TRUE (model.getNetwork ().embed (part, part_embedding, 1));
      for (int i = begin; i < end; ++i)
        sum.row (order[std::size_t (i)]) += part_embedding.row (i - begin);
    }
  }
  EXPECT_LT ((averaged - sum.rowwise ().normalized ()).cwiseAbs ().maxCoeff (), 1e-5f);
}

TEST (EmbeddingModel, SubsetAveragingRefusesNegativeRoundsAndEmptyParts)
{
  const EmbeddingModel model = smallModel ();
  const Eigen::MatrixXf points = SyntheticFigure (FigureProportions (), 300, 3).computePoints (FigurePose ());
  Eigen::MatrixXf embedding;
  EXPECT_FALSE (model.embed (points, embedding, 1, nullptr, FrameChoice::CHOOSE, SubsetAveraging{-1, 100}));
  EXPECT_FALSE (model.embed (points, embedding, 1, nullptr, FrameChoice::CHOOSE, SubsetAveraging{2, 0}));
}

TEST (EmbeddingModel, RejectsBadClouds)
{
  const EmbeddingModel model = smallModel ();
  Eigen::MatrixXf out;
  EXPECT_FALSE (model.embed (Eigen::MatrixXf (0, 3), out));
  EXPECT_FALSE (model.embed (Eigen::MatrixXf::Constant (3, 3, 1.0f), out));
  Eigen::MatrixXf inf_cloud = Eigen::MatrixXf::Random (5, 3);
  inf_cloud (0, 0) = std::numeric_limits<float>::infinity ();
  EXPECT_FALSE (model.embed (inf_cloud, out));
  EXPECT_TRUE (model.embed (Eigen::MatrixXf::Random (2, 3), out));  // two distinct points are enough
}

namespace {

/** \brief smallModel normalising into the principal frame, with the embeddings of points in
 * the frame of turn `turn` as its reference.
 */
EmbeddingModel
principalModel (const Eigen::MatrixXf& points, std::size_t turn, bool turned = false)
{
  EmbeddingModel model = smallModel ();
  InputNormalization normalization;
  normalization.mode = InputNormalization::Mode::PRINCIPAL_FRAME;
  model.setNormalization (normalization);
  std::vector<InputTransform> candidates;
  EXPECT_TRUE (normalization.candidates (points, candidates));
  Eigen::MatrixXf reference, others (0, model.getEmbeddingSize ());
  for (std::size_t c = 0; c < candidates.size (); ++c) {
    Eigen::MatrixXf embedding;
    EXPECT_TRUE (model.getNetwork ().embed (candidates[c].apply (points), embedding, 1));
    if (c == turn)
      reference = embedding;
    else {
      others.conservativeResize (others.rows () + embedding.rows (), Eigen::NoChange);
      others.bottomRows (embedding.rows ()) = embedding;
    }
  }
  model.setReference (reference);
  if (turned)
    model.setTurnedReference (others);
  return model;
}

Eigen::Matrix3f
turnedBy (double angle, const Eigen::Vector3d& axis)
{
  return Eigen::AngleAxisd (angle, axis.normalized ()).toRotationMatrix ().cast<float> ();
}

}  // namespace

TEST (InputNormalization, CentroidRmsIsTheCentredCloudScaled)
{
  // The same bits as centring and scaling in double: models trained before candidates ()
  // existed see the inputs they were trained on.
  const SyntheticFigure figure (FigureProportions (), 700, 8);
  const Eigen::MatrixXf points =
      (figure.computePoints (FigurePose ()) * 3.0f).rowwise () + Eigen::RowVector3f (1, 2, 3);
  InputNormalization normalization;
  normalization.target_rms = 0.3229708f;
  Eigen::MatrixXf normalized;
  ASSERT_TRUE (normalization.apply (points, normalized));
  const Eigen::MatrixXd p = points.cast<double> ();
  const Eigen::MatrixXd centred = p.rowwise () - p.colwise ().mean ();
  const double rms = std::sqrt (centred.squaredNorm () / double (p.rows ()));
  const Eigen::MatrixXf expected = (centred * (double (normalization.target_rms) / rms)).cast<float> ();
  EXPECT_TRUE (normalized.cwiseEqual (expected).all ());
}

TEST (InputNormalization, OnlyThePrincipalFrameHasCandidates)
{
  const SyntheticFigure figure (FigureProportions (), 300, 9);
  const Eigen::MatrixXf points = figure.computePoints (FigurePose ());
  std::vector<InputTransform> candidates;
  InputNormalization normalization;
  for (const auto mode : {InputNormalization::Mode::NONE, InputNormalization::Mode::CENTROID_RMS}) {
    normalization.mode = mode;
    ASSERT_TRUE (normalization.candidates (points, candidates));
    EXPECT_EQ (candidates.size (), 1u);
    EXPECT_EQ (candidates[0].rotation, Eigen::Matrix3d::Identity ());
  }
  normalization.mode = InputNormalization::Mode::PRINCIPAL_FRAME;
  ASSERT_TRUE (normalization.candidates (points, candidates));
  ASSERT_EQ (candidates.size (), 8u);
  for (const InputTransform& candidate : candidates) {
    EXPECT_NEAR (candidate.rotation.determinant (), 1.0, 1e-9);
    const Eigen::MatrixXf normalized = candidate.apply (points);
    EXPECT_LT (normalized.colwise ().mean ().norm (), 0.05);
    EXPECT_NEAR (std::sqrt (normalized.squaredNorm () / 300.0), 1.0, 0.1);  // weighted, so near
  }
  std::string reason;
  EXPECT_TRUE (normalization.isValid (reason));
}

TEST (EmbeddingModel, PrincipalFrameDescriptorsIgnoreRotation)
{
  const SyntheticFigure figure (FigureProportions (), 400, 3);
  const Eigen::MatrixXf points = figure.computePoints (FigurePose::randomPose (4));
  // By the vote, and by the distance for a model without a turned reference.
  for (const bool turned : {true, false}) {
    const EmbeddingModel model = principalModel (points, 0, turned);
    Eigen::MatrixXf a;
    InputTransform used;
    ASSERT_TRUE (model.embed (points, a, 2, &used));
    for (const Eigen::Vector3d axis :
         {Eigen::Vector3d (0, 1, 0), Eigen::Vector3d (1, 2, 3), Eigen::Vector3d (-2, 0, 1)}) {
      const Eigen::Matrix3f rotation = turnedBy (2.0, axis);
      const Eigen::MatrixXf moved =
          ((points * rotation.transpose () * 40.0f).rowwise () + Eigen::RowVector3f (5, 6, -7));
      Eigen::MatrixXf b;
      InputTransform moved_used;
      ASSERT_TRUE (model.embed (moved, b, 2, &moved_used));
      EXPECT_LT ((a - b).cwiseAbs ().maxCoeff (), 1e-3f);
      // The frame used turned with the cloud: it brings both to the same coordinates.
      EXPECT_LT ((used.apply (points) - moved_used.apply (moved)).cwiseAbs ().maxCoeff (), 1e-3f);
      EXPECT_NEAR (moved_used.rotation.determinant (), 1.0, 1e-9);
    }
  }
}

TEST (EmbeddingModel, ChoosesTheFrameItsReferenceWasMadeIn)
{
  const SyntheticFigure figure (FigureProportions (), 600, 10);
  const Eigen::MatrixXf points = figure.computePoints (FigurePose ());
  InputNormalization normalization;
  normalization.mode = InputNormalization::Mode::PRINCIPAL_FRAME;
  std::vector<InputTransform> candidates;
  ASSERT_TRUE (normalization.candidates (points, candidates));
  // By the vote of the points between the reference and the turned one, on few points or
  // more, and for a model without a turned reference by the distance to the reference.
  for (const bool turned : {true, false})
    for (FrameChoice choice : {FrameChoice::CHOOSE, FrameChoice::VOTE})
      for (std::size_t turn : {0u, 3u, 6u}) {
        if (!turned && choice == FrameChoice::VOTE)
          continue;
        const EmbeddingModel model = principalModel (points, turn, turned);
        Eigen::MatrixXf embedding;
        InputTransform used;
        ASSERT_TRUE (model.embed (points, embedding, 1, &used, choice));
        EXPECT_EQ (used.rotation, candidates[turn].rotation)
            << "turn " << turn << (choice == FrameChoice::VOTE ? ", voting" : "") << (turned ? "" : ", by distance");
      }
  // A model without a turned reference (format version 2) cannot vote.
  Eigen::MatrixXf embedding;
  EXPECT_FALSE (principalModel (points, 0).embed (points, embedding, 1, nullptr, FrameChoice::VOTE));
}

TEST (EmbeddingModel, FrameScoreIsTheShareOfPointsNearerATurnedReference)
{
  const SyntheticFigure figure (FigureProportions (), 300, 10);
  const EmbeddingModel model = principalModel (figure.computePoints (FigurePose ()), 2, true);
  const Eigen::MatrixXf& right = model.getReference ();
  const Eigen::MatrixXf& turned = model.getTurnedReference ();
  ASSERT_EQ (turned.rows (), 7 * right.rows ());
  EXPECT_EQ (model.frameVote (right), 0.0f);
  EXPECT_EQ (model.frameVote (turned), 1.0f);
  Eigen::MatrixXf mixed (4, right.cols ());
  mixed << right.row (0), right.row (1), right.row (2), turned.row (5);
  EXPECT_EQ (model.frameVote (mixed), 0.25f);
  // The score: the mean squared distance to the nearest reference row.
  EXPECT_NEAR (model.frameScore (right), 0.0f, 1e-5f);
  EXPECT_GT (model.frameScore (turned), 0.0f);
}

TEST (EmbeddingModel, FrameScoresAreThoseOfABruteForceSearchOnAnyThreadCount)
{
  // More rows than one block of embeddings and of the reference, so that both are split
  // and the blocks shared among threads.
  Random random (7);
  const auto unitRows = [&random] (Eigen::Index rows) {
    Eigen::MatrixXf out (rows, 8);
    for (Eigen::Index i = 0; i < out.size (); ++i)
      out.data ()[i] = float (random.uniform () - 0.5);
    out.rowwise ().normalize ();
    return out;
  };
  EmbeddingModel model = smallModel ();
  model.setReference (unitRows (2500));
  model.setTurnedReference (unitRows (7000));
  const Eigen::MatrixXf embeddings = unitRows (300);
  int turned_votes = 0;
  double distance = 0.0;
  for (Eigen::Index i = 0; i < embeddings.rows (); ++i) {
    const float right = (model.getReference () * embeddings.row (i).transpose ()).maxCoeff ();
    const float turned = (model.getTurnedReference () * embeddings.row (i).transpose ()).maxCoeff ();
    turned_votes += turned > right;
    distance += 2.0 - 2.0 * double (right);
  }
  for (const int threads : {1, 2, 3}) {
    EXPECT_FLOAT_EQ (model.frameVote (embeddings, threads), float (turned_votes) / 300.0f) << threads << " threads";
    EXPECT_NEAR (model.frameScore (embeddings, threads), distance / 300.0, 1e-5) << threads << " threads";
  }
}

TEST (EmbeddingModel, InputAxesKeepTheCloudsOwnFrame)
{
  const SyntheticFigure figure (FigureProportions (), 300, 11);
  const Eigen::MatrixXf points = figure.computePoints (FigurePose ());
  EmbeddingModel model = principalModel (points, 5);
  Eigen::MatrixXf embedding;
  InputTransform used;
  ASSERT_TRUE (model.embed (points, embedding, 1, &used, FrameChoice::INPUT_AXES));
  EXPECT_EQ (used.rotation, Eigen::Matrix3d::Identity ());
  // Without a reference the model cannot choose, but it can keep the input's axes.
  model.setReference (Eigen::MatrixXf ());
  EXPECT_FALSE (model.embed (points, embedding, 1));
  EXPECT_TRUE (model.embed (points, embedding, 1, nullptr, FrameChoice::INPUT_AXES));
}

TEST (EmbeddingModel, CloudsWithoutAFrameStillGetDescriptors)
{
  // On a line, a plane or a sphere the principal axes are not unique: still an answer.
  const SyntheticFigure figure (FigureProportions (), 300, 12);
  const EmbeddingModel model = principalModel (figure.computePoints (FigurePose ()), 0);
  Random random (13);
  Eigen::MatrixXf line (64, 3), plane (256, 3), sphere (512, 3), embedding;
  for (int i = 0; i < 64; ++i)
    line.row (i) << float (i), 2.0f * float (i), 0.5f;
  for (int i = 0; i < 256; ++i)
    plane.row (i) << float (random.uniform ()), 0.0f, float (random.uniform ());
  for (int i = 0; i < 512; ++i)
    sphere.row (i) =
        Eigen::Vector3d (random.normal (), random.normal (), random.normal ()).normalized ().cast<float> ();
  for (const Eigen::MatrixXf* cloud : {&line, &plane, &sphere}) {
    ASSERT_TRUE (model.embed (*cloud, embedding, 1));
    EXPECT_EQ (embedding.rows (), cloud->rows ());
    EXPECT_TRUE (embedding.allFinite ());
  }
}
