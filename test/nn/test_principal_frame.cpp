#include "common/random.h"
#include <pcl/symmatch/data/synthetic_figure.h>
#include <pcl/symmatch/nn/principal_frame.h>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <set>

using namespace pcl::symmatch;

namespace {

/** \brief A proper rotation drawn uniformly (a normalised Gaussian quaternion). */
Eigen::Matrix3d
randomRotation (Random& random)
{
  Eigen::Quaterniond q (random.normal (), random.normal (), random.normal (), random.normal ());
  return q.normalized ().toRotationMatrix ();
}

/** \brief n points on the surface of the box of half-extents (a, b, c), area-uniform or,
 * with uneven, ten times denser at +x than at -x.
 */
Eigen::MatrixXf
boxSurface (double a, double b, double c, int n, bool uneven, Random& random)
{
  const Eigen::Vector3d half (a, b, c);
  const double areas[3] = {b * c, a * c, a * b};  // of the faces normal to x, y, z
  Eigen::MatrixXf points (n, 3);
  for (int i = 0; i < n;) {
    const double pick = random.uniform () * (areas[0] + areas[1] + areas[2]);
    const int axis = pick < areas[0] ? 0 : pick < areas[0] + areas[1] ? 1 : 2;
    Eigen::Vector3d p;
    for (int k = 0; k < 3; ++k)
      p[k] = random.uniform (-half[k], half[k]);
    p[axis] = random.uniform () < 0.5 ? -half[axis] : half[axis];
    // Density exp (ln (10) (x / a + 1) / 2): from 1 at -x to 10 at +x, by rejection.
    if (uneven && random.uniform () > std::exp (std::log (10.0) * (p.x () / a - 1.0) / 2.0))
      continue;
    points.row (i++) = p.cast<float> ().transpose ();
  }
  return points;
}

/** \brief The largest angle (radians) between the rows of two rotations, each row's sign free. */
double
axisAngle (const Eigen::Matrix3d& a, const Eigen::Matrix3d& b)
{
  double worst = 0.0;
  for (int r = 0; r < 3; ++r)
    worst = std::max (worst, std::acos (std::min (1.0, std::abs (a.row (r).dot (b.row (r))))));
  return worst;
}

}  // namespace

TEST (PrincipalFrame, AxesAreAProperRotationOrderedBySpread)
{
  Random random (1);
  const Eigen::MatrixXf box = boxSurface (0.3, 1.0, 0.1, 4000, false, random);
  PrincipalFrame frame;
  ASSERT_TRUE (computePrincipalFrame (box, frame));
  EXPECT_NEAR (frame.axes.determinant (), 1.0, 1e-12);
  EXPECT_LT ((frame.axes * frame.axes.transpose () - Eigen::Matrix3d::Identity ()).norm (), 1e-12);
  // The box's long side is the frame's y, its middle one x, its short one z.
  EXPECT_LT (axisAngle (frame.axes, Eigen::Matrix3d::Identity ()), 0.02);
  EXPECT_GT (frame.spread.y (), frame.spread.x ());
  EXPECT_GT (frame.spread.x (), frame.spread.z ());
  EXPECT_LT (frame.centroid.norm (), 0.02);
  EXPECT_NEAR (frame.rms, frame.spread.norm (), 1e-9);
}

TEST (PrincipalFrame, TurnsAndMovesWithTheCloud)
{
  // A turned and moved figure has the frame turned and moved alike, up to one of the turns.
  const SyntheticFigure figure (FigureProportions (), 3000, 5);
  const Eigen::MatrixXf points = figure.computePoints (FigurePose::randomPose (6));
  PrincipalFrame frame;
  ASSERT_TRUE (computePrincipalFrame (points, frame));
  Random random (7);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Matrix3d rotation = randomRotation (random);
    const Eigen::Vector3d shift (random.uniform (-5, 5), random.uniform (-5, 5), random.uniform (-5, 5));
    const Eigen::MatrixXf moved =
        ((points.cast<double> () * rotation.transpose ()).rowwise () + shift.transpose ()).cast<float> ();
    PrincipalFrame turned;
    ASSERT_TRUE (computePrincipalFrame (moved, turned));
    EXPECT_LT ((turned.centroid - (rotation * frame.centroid + shift)).norm (), 1e-4);
    EXPECT_NEAR (turned.rms, frame.rms, 1e-5);
    double nearest = 1e9;
    for (const Eigen::Matrix3d& turn : principalFrameTurns ())
      nearest = std::min (nearest, (turn * turned.axes * rotation - frame.axes).norm ());
    EXPECT_LT (nearest, 1e-4) << "trial " << trial;
  }
}

TEST (PrincipalFrame, ADenserSideDoesNotTurnOrMoveTheFrame)
{
  // A box sampled ten times more densely at +x than at -x: the frame of its surface, not of
  // its sampling. Unweighted, the centroid would move by about a fifth of the box's x extent.
  Random random (3);
  const Eigen::MatrixXf even = boxSurface (0.6, 1.0, 0.3, 6000, false, random);
  const Eigen::MatrixXf uneven = boxSurface (0.6, 1.0, 0.3, 6000, true, random);
  const double unweighted_shift = uneven.cast<double> ().colwise ().mean ().x ();
  ASSERT_GT (unweighted_shift, 0.1);
  PrincipalFrame a, b;
  ASSERT_TRUE (computePrincipalFrame (even, a));
  ASSERT_TRUE (computePrincipalFrame (uneven, b));
  EXPECT_LT (std::abs (b.centroid.x ()), 0.25 * unweighted_shift);
  EXPECT_LT (axisAngle (a.axes, b.axes), 0.05);
  EXPECT_NEAR (b.rms / a.rms, 1.0, 0.05);
}

TEST (PrincipalFrame, DegenerateCloudsGetAFrameOrARefusal)
{
  PrincipalFrame frame;
  EXPECT_FALSE (computePrincipalFrame (Eigen::MatrixXf (0, 3), frame));
  EXPECT_FALSE (computePrincipalFrame (Eigen::MatrixXf::Zero (5, 2), frame));
  EXPECT_FALSE (computePrincipalFrame (Eigen::MatrixXf::Constant (20, 3, 4.0f), frame));
  Random random (2);
  Eigen::MatrixXf line (50, 3), plane (200, 3), sphere (2000, 3);
  for (int i = 0; i < 50; ++i)
    line.row (i) << float (i) * 0.1f, float (i) * 0.2f, -float (i) * 0.1f;
  for (int i = 0; i < 200; ++i)
    plane.row (i) << float (random.uniform ()), float (random.uniform ()), 0.0f;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d p (random.normal (), random.normal (), random.normal ());
    sphere.row (i) = p.normalized ().cast<float> ().transpose ();
  }
  Eigen::MatrixXf two_points (2, 3);
  two_points << 0, 0, 0, 1, 2, 3;
  for (const Eigen::MatrixXf* cloud : {&line, &plane, &sphere, &two_points}) {
    ASSERT_TRUE (computePrincipalFrame (*cloud, frame));
    EXPECT_TRUE (frame.axes.allFinite ());
    EXPECT_NEAR (frame.axes.determinant (), 1.0, 1e-9);
    EXPECT_GT (frame.rms, 0.0);
  }
  ASSERT_TRUE (computePrincipalFrame (line, frame));
  EXPECT_NEAR (std::abs (frame.axes.row (1).dot (Eigen::Vector3d (1, 2, -1).normalized ())), 1.0, 1e-9);
  ASSERT_TRUE (computePrincipalFrame (plane, frame));
  EXPECT_NEAR (std::abs (frame.axes (2, 2)), 1.0, 1e-9);  // the plane's normal is the frame's z
}

TEST (PrincipalFrame, LargeCloudsAreTakenAtAStride)
{
  // Beyond principal_frame_points, an even stride of the points gives the frame.
  Random random (4);
  const Eigen::MatrixXf box = boxSurface (0.3, 1.0, 0.1, 3 * principal_frame_points, false, random);
  Eigen::MatrixXf strided (principal_frame_points, 3);
  for (int i = 0; i < principal_frame_points; ++i)
    strided.row (i) = box.row (3 * i);
  PrincipalFrame all, part;
  ASSERT_TRUE (computePrincipalFrame (box, all));
  ASSERT_TRUE (computePrincipalFrame (strided, part));
  EXPECT_EQ (all.axes, part.axes);
  EXPECT_EQ (all.centroid, part.centroid);
}

TEST (PrincipalFrame, ThreadsDoNotChangeTheFrame)
{
  Random random (5);
  const Eigen::MatrixXf box = boxSurface (0.3, 1.0, 0.1, 1500, true, random);
  PrincipalFrame one, two;
  ASSERT_TRUE (computePrincipalFrame (box, one, 1));
  ASSERT_TRUE (computePrincipalFrame (box, two, 2));
  EXPECT_EQ (one.axes, two.axes);
  EXPECT_EQ (one.centroid, two.centroid);
  EXPECT_EQ (one.rms, two.rms);
}

TEST (PrincipalFrame, TurnsAreTheEightProperRotationsOfTheAmbiguity)
{
  const auto& turns = principalFrameTurns ();
  EXPECT_EQ (turns[0], Eigen::Matrix3d::Identity ());
  std::set<std::vector<double>> distinct;
  for (const Eigen::Matrix3d& turn : turns) {
    EXPECT_EQ (turn.determinant (), 1.0);
    EXPECT_EQ (turn.cwiseAbs ().sum (), 3.0);  // a signed permutation: exact 0 and +-1
    // y stays on the y axis, up or down.
    EXPECT_EQ (std::abs (turn (1, 1)), 1.0);
    distinct.insert (std::vector<double> (turn.data (), turn.data () + 9));
  }
  EXPECT_EQ (distinct.size (), 8u);
}

TEST (PrincipalFrame, TurnsAreAGroup)
{
  // The turn loss turns a cloud in its training frame by a turn and must land on another
  // candidate of the same frame: turn_a turn_b^T is a turn for every a, b.
  const auto& turns = principalFrameTurns ();
  for (const Eigen::Matrix3d& a : turns)
    for (const Eigen::Matrix3d& b : turns) {
      const Eigen::Matrix3d product = a * b.transpose ();
      EXPECT_TRUE (std::any_of (turns.begin (), turns.end (), [&] (const Eigen::Matrix3d& t) { return t == product; }));
    }
}
