#pragma once

#include <pcl/symmatch/data/synthetic_figure.h>
#include <pcl/symmatch/nn/point_net.h>
#include <pcl/symmatch/training/training_shape.h>

#include <numeric>
#include <string>

namespace pcl {
namespace symmatch {
namespace test {

/** \brief A synthetic figure in a pose as a training shape: one vertex order, known mirror. */
inline TrainingShape
figureShape (const SyntheticFigure& figure, std::uint64_t pose_seed, bool with_symmetry)
{
  TrainingShape shape;
  shape.name = "pose" + std::to_string (pose_seed);
  const Eigen::MatrixXf points = figure.computePoints (FigurePose::randomPose (pose_seed, 0.6f));
  for (Eigen::Index i = 0; i < points.rows (); ++i)
    shape.vertices.push_back (pcl::PointXYZ (points (i, 0), points (i, 1), points (i, 2)));
  shape.row_of_vertex.resize (points.rows ());
  std::iota (shape.row_of_vertex.begin (), shape.row_of_vertex.end (), 0);
  shape.row_vertex = shape.row_of_vertex;
  if (with_symmetry)
    shape.symmetric_vertex = figure.getSymmetry ();
  return shape;
}

/** \brief A network small enough that a training step takes milliseconds. */
inline PointNetConfig
smallNetwork ()
{
  PointNetConfig config;
  config.point_widths = {16, 32};
  config.global_widths = {32};
  config.head_widths = {32};
  config.embedding_size = 8;
  return config;
}

}  // namespace test
}  // namespace symmatch
}  // namespace pcl
