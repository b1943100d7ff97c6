#include "common/random.h"
#include <pcl/symmatch/data/synthetic_figure.h>
#include <pcl/symmatch/embedding_model.h>

#include <gtest/gtest.h>

#include <limits>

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
