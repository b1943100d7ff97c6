#pragma once
// A training run small enough to create per fuzz input: the checkpoint target restores
// states into it, and make_corpus writes its states as seeds.

#include <pcl/symmatch/data/synthetic_figure.h>
#include <pcl/symmatch/training/trainer.h>

#include <memory>
#include <numeric>
#include <string>
#include <vector>

namespace pcl {
namespace symmatch {
namespace fuzz {

/** \brief Two poses of a 60-point synthetic figure with their symmetry: the same every time. */
inline std::vector<TrainingShape>
smallRunShapes ()
{
  const SyntheticFigure figure (FigureProportions (), 60, 1);
  std::vector<TrainingShape> shapes;
  for (std::uint64_t pose = 1; pose <= 2; ++pose) {
    const Eigen::MatrixXf points = figure.computePoints (FigurePose::randomPose (pose, 0.5f));
    DatasetShape shape;
    shape.name = "pose" + std::to_string (pose);
    for (Eigen::Index i = 0; i < points.rows (); ++i)
      shape.vertices.push_back (pcl::PointXYZ (points (i, 0), points (i, 1), points (i, 2)));
    shape.rows.resize (std::size_t (points.rows ()));
    std::iota (shape.rows.begin (), shape.rows.end (), 0);
    shape.symmetry_rows = figure.getSymmetry ();
    TrainingShape training;
    std::string error;
    if (makeTrainingShape (shape, training, error))
      shapes.push_back (std::move (training));
  }
  return shapes;
}

/** \brief A supervised run of 2 pairs of 24 points through a network of width 8, one thread. */
inline std::unique_ptr<Trainer>
smallRun (const std::vector<TrainingShape>& shapes)
{
  TrainerOptions options;
  options.pairs = 2;
  options.points = 24;
  options.threads = 1;
  PointNetConfig network;
  network.point_widths = {8};
  network.global_widths = {8};
  network.head_widths = {8};
  network.embedding_size = 4;
  auto trainer = std::make_unique<Trainer> (options, network, InputNormalization ());
  std::string error;
  trainer->setShapes (shapes, error);
  return trainer;
}

}  // namespace fuzz
}  // namespace symmatch
}  // namespace pcl
