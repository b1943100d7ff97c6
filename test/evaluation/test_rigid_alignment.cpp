// The learned descriptor in PCL's rigid registration (SampleConsensusPrerejective), where
// FPFH serves: a body turned and moved is brought back.
#include "common/random.h"
#include "support/benchmark_data.h"
#include <pcl/symmatch/data/dataset.h>
#include <pcl/symmatch/data/synthetic_figure.h>
#include <pcl/symmatch/default_model.h>
#include <pcl/symmatch/embedding_estimation.h>
#include <pcl/symmatch/evaluation/rigid_alignment.h>
#include <pcl/symmatch/geometry/laplace_beltrami.h>
#include <pcl/symmatch/model_file.h>

#include <pcl/common/transforms.h>
#include <pcl/features/fpfh.h>
#include <pcl/features/normal_3d.h>

#include <gtest/gtest.h>

using namespace pcl::symmatch;

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

/** \brief cloud turned by a seeded rotation about its centroid and moved; the motion in motion. */
Cloud::Ptr
moved (const Cloud& cloud, std::uint64_t seed, Eigen::Matrix4f& motion)
{
  Random random (seed);
  const Eigen::Quaternionf turn (float (random.normal ()), float (random.normal ()), float (random.normal ()),
                                 float (random.normal ()));
  Eigen::Vector4f centroid;
  pcl::compute3DCentroid (cloud, centroid);
  motion.setIdentity ();
  motion.topLeftCorner<3, 3> () = turn.normalized ().toRotationMatrix ();
  motion.topRightCorner<3, 1> () =
      centroid.head<3> () - motion.topLeftCorner<3, 3> () * centroid.head<3> () + Eigen::Vector3f (0.3f, -0.2f, 0.5f);
  const auto out = std::make_shared<Cloud> ();
  pcl::transformPointCloud (cloud, *out, motion);
  return out;
}

pcl::PointCloud<pcl::SymmatchSignature20>::Ptr
learned (const Cloud::ConstPtr& cloud, const EmbeddingModel::ConstPtr& model)
{
  EmbeddingEstimation<pcl::PointXYZ, pcl::SymmatchSignature20> estimation (2);
  estimation.setModel (model);
  estimation.setInputCloud (cloud);
  const auto out = std::make_shared<pcl::PointCloud<pcl::SymmatchSignature20>> ();
  estimation.compute (*out);
  return out;
}

pcl::PointCloud<pcl::FPFHSignature33>::Ptr
fpfh (const Cloud::ConstPtr& cloud, float radius)
{
  const auto normals = std::make_shared<pcl::PointCloud<pcl::Normal>> ();
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> normal_estimation;
  normal_estimation.setInputCloud (cloud);
  normal_estimation.setRadiusSearch (0.3 * radius);
  normal_estimation.compute (*normals);
  pcl::FPFHEstimation<pcl::PointXYZ, pcl::Normal, pcl::FPFHSignature33> estimation;
  estimation.setInputCloud (cloud);
  estimation.setInputNormals (normals);
  estimation.setRadiusSearch (radius);
  const auto out = std::make_shared<pcl::PointCloud<pcl::FPFHSignature33>> ();
  estimation.compute (*out);
  return out;
}

/** \brief A principal-frame model whose reference is its own embedding of points in one frame. */
EmbeddingModel::Ptr
untrainedPrincipalModel (const Eigen::MatrixXf& points)
{
  const auto model = std::make_shared<EmbeddingModel> ();
  model->getNetwork ().initialize (3);
  InputNormalization normalization;
  normalization.mode = InputNormalization::Mode::PRINCIPAL_FRAME;
  model->setNormalization (normalization);
  std::vector<InputTransform> candidates;
  Eigen::MatrixXf reference;
  EXPECT_TRUE (normalization.candidates (points, candidates));
  EXPECT_TRUE (model->getNetwork ().embed (candidates[0].apply (points), reference, 1));
  model->setReference (reference);
  return model;
}

}  // namespace

TEST (RigidAlignment, LearnedAndFpfhDescriptorsBringATurnedCloudBack)
{
  const SyntheticFigure figure (FigureProportions (), 1500, 4);
  const auto target = std::make_shared<Cloud> ();
  figure.computeCloud (FigurePose::randomPose (5), *target);
  Eigen::Matrix4f motion;
  const Cloud::Ptr source = moved (*target, 6, motion);
  const Eigen::Matrix3f truth = motion.topLeftCorner<3, 3> ().transpose ();
  // The same points turned: descriptors that ignore the frame match every point exactly.
  const EmbeddingModel::Ptr model = untrainedPrincipalModel (target->getMatrixXfMap (3, 4, 0).transpose ());
  const double unit = 1.0;
  RigidAlignmentOptions options;
  options.iterations = 500;
  std::string error;
  RigidAlignment by_learned, by_fpfh;
  ASSERT_TRUE (alignRigidly (source, target, *learned (source, model), *learned (target, model), unit, options,
                             by_learned, error))
      << error;
  ASSERT_TRUE (alignRigidly (source, target, *fpfh (source, 0.1f), *fpfh (target, 0.1f), unit, options, by_fpfh, error))
      << error;
  for (const RigidAlignment* alignment : {&by_learned, &by_fpfh}) {
    EXPECT_TRUE (alignment->converged);
    EXPECT_LT (rotationAngleDegrees (alignment->transformation.topLeftCorner<3, 3> (), truth), 2.0);
    EXPECT_GT (alignment->inlier_fraction, 0.9f);
  }
}

TEST (RigidAlignment, RejectsMismatchedInput)
{
  const auto cloud = std::make_shared<Cloud> ();
  cloud->push_back (pcl::PointXYZ (0, 0, 0));
  const pcl::PointCloud<pcl::SymmatchSignature20> none, one (1, 1);
  RigidAlignment alignment;
  std::string error;
  EXPECT_FALSE (alignRigidly (cloud, cloud, none, none, 1.0, RigidAlignmentOptions (), alignment, error));
  EXPECT_NE (error.find ("one descriptor per point"), std::string::npos) << error;
  EXPECT_FALSE (alignRigidly (cloud, cloud, one, one, 0.0, RigidAlignmentOptions (), alignment, error));
  EXPECT_FALSE (alignRigidly (std::make_shared<Cloud> (), cloud, one, one, 1.0, RigidAlignmentOptions (), alignment,
                              error));
  RigidAlignmentOptions two_points;
  two_points.source_points = 2;
  EXPECT_FALSE (alignRigidly (cloud, cloud, one, one, 1.0, two_points, alignment, error));
  EXPECT_NE (error.find ("at least 3 source points"), std::string::npos) << error;
}

TEST (RigidAlignmentRealData, InstalledModelAlignsAnotherPoseOfABodyTurnedIn3D)
{
  const std::string data = benchmarkData ();
  if (data.empty ())
    GTEST_SKIP () << "no FAUST-R data (SYMMATCH_DATA or ../shared/data)";
  std::string error;
  DatasetDescription dataset;
  ASSERT_TRUE (describeDataset (data, "faust_r", dataset, error)) << error;
  DatasetShape a, b;
  ASSERT_TRUE (loadDatasetShape (dataset, 80, a, error)) << error;
  ASSERT_TRUE (loadDatasetShape (dataset, 81, b, error)) << error;
  const auto target = std::make_shared<Cloud> (b.vertices);
  const auto model = loadModel (getDefaultModelPath (), error);
  ASSERT_TRUE (model) << error;
  const Eigen::Matrix3f pose = poseRotation (a, b);
  const double unit = std::sqrt (surfaceArea (b.vertices, b.triangles));
  // A fifth of the default iterations: descriptors this good need few (bench_registration).
  RigidAlignmentOptions options;
  options.iterations = 2000;
  int aligned = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    Eigen::Matrix4f motion;
    const Cloud::Ptr source = moved (a.vertices, seed, motion);
    RigidAlignment alignment;
    ASSERT_TRUE (alignRigidly (source, target, *learned (source, model), *learned (target, model), unit, options,
                               alignment, error))
        << error;
    const double angle = rotationAngleDegrees (alignment.transformation.topLeftCorner<3, 3> (),
                                               pose * motion.topLeftCorner<3, 3> ().transpose ());
    // bench_registration's success: the body the right way up and facing the right way.
    aligned += alignment.converged && angle < 30.0;
  }
  EXPECT_EQ (aligned, 3);
}
