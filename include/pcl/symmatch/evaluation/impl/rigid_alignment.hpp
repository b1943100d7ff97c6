#pragma once

#include <pcl/symmatch/evaluation/rigid_alignment.h>

#include <pcl/registration/sample_consensus_prerejective.h>

#include <cmath>
#include <cstdlib>
#include <string>

namespace pcl {
namespace symmatch {

template <typename DescriptorT>
bool
alignRigidly (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& source,
              const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& target,
              const pcl::PointCloud<DescriptorT>& source_descriptors,
              const pcl::PointCloud<DescriptorT>& target_descriptors, double unit, const RigidAlignmentOptions& options,
              RigidAlignment& alignment, std::string& error)
{
  using Descriptors = pcl::PointCloud<DescriptorT>;
  if (!source || !target || source->empty () || target->empty ()) {
    error = "rigid alignment needs two non-empty clouds and their descriptors";
    return false;
  }
  if (source_descriptors.size () != source->size () || target_descriptors.size () != target->size ()) {
    error = "rigid alignment needs one descriptor per point of each cloud";
    return false;
  }
  if (!(unit > 0.0) || !std::isfinite (unit)) {
    error = "rigid alignment needs a positive length unit";
    return false;
  }
  if (options.source_points < 3) {
    error = "rigid alignment needs at least 3 source points, not " + std::to_string (options.source_points);
    return false;
  }
  const std::size_t stride = (source->size () + std::size_t (options.source_points) - 1) / std::size_t (options.source_points);
  const auto points = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  const auto descriptors = pcl::make_shared<Descriptors> ();
  for (std::size_t i = 0; i < source->size (); i += stride) {
    points->push_back ((*source)[i]);
    descriptors->push_back (source_descriptors[i]);
  }
  pcl::SampleConsensusPrerejective<pcl::PointXYZ, pcl::PointXYZ, DescriptorT> registration;
  registration.setInputSource (points);
  registration.setSourceFeatures (descriptors);
  registration.setInputTarget (target);
  // The target's descriptors are the caller's: shared without ownership, not copied.
  registration.setTargetFeatures (typename Descriptors::ConstPtr (&target_descriptors, [] (const Descriptors*) {}));
  registration.setMaximumIterations (options.iterations);
  registration.setNumberOfSamples (3);
  registration.setCorrespondenceRandomness (options.correspondence_randomness);
  registration.setSimilarityThreshold (options.similarity);
  registration.setMaxCorrespondenceDistance (float (options.inlier_distance * unit));
  registration.setInlierFraction (options.inlier_fraction);
  // PCL samples with std::rand: seeded here, an alignment is the same on every run.
  std::srand (options.seed);
  pcl::PointCloud<pcl::PointXYZ> aligned;
  registration.align (aligned);
  alignment.converged = registration.hasConverged ();
  alignment.transformation = registration.getFinalTransformation ();
  alignment.inlier_fraction = float (registration.getInliers ().size ()) / float (points->size ());
  return true;
}

}  // namespace symmatch
}  // namespace pcl
