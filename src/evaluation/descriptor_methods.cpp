#include <pcl/symmatch/embedding_estimation.h>
#include <pcl/symmatch/evaluation/descriptor_methods.h>
#include <pcl/symmatch/point_types.h>

#include <pcl/common/centroid.h>
#include <pcl/features/fpfh_omp.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/features/shot_omp.h>
#include <pcl/search/kdtree.h>

#include <type_traits>
#include <utility>

namespace pcl {
namespace symmatch {

namespace {

const std::pair<const char*, DescriptorMethod> method_names[] = {{"learned", DescriptorMethod::LEARNED},
                                                                 {"fpfh", DescriptorMethod::FPFH},
                                                                 {"shot", DescriptorMethod::SHOT},
                                                                 {"trivial", DescriptorMethod::TRIVIAL}};

/** \brief One descriptor per row, from the array values () returns; a point PCL could not
 * describe (NaN) gets zeros.
 */
template <int Size, typename Descriptor, typename Values>
Eigen::MatrixXf
toRows (const pcl::PointCloud<Descriptor>& descriptors, Values values)
{
  Eigen::MatrixXf rows (Eigen::Index (descriptors.size ()), Size);
  for (std::size_t i = 0; i < descriptors.size (); ++i) {
    const Eigen::Map<const Eigen::RowVectorXf> row (values (descriptors[i]), Size);
    if (row.allFinite ())
      rows.row (Eigen::Index (i)) = row;
    else
      rows.row (Eigen::Index (i)).setZero ();
  }
  return rows;
}

/** \brief Runs a PCL feature estimator with normals at one radius; its descriptors as rows. */
template <int Size, typename Estimation, typename Values>
Eigen::MatrixXf
estimate (Estimation&& estimation, const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
          const pcl::PointCloud<pcl::Normal>::ConstPtr& normals, const pcl::search::KdTree<pcl::PointXYZ>::Ptr& tree,
          double radius, Values values)
{
  estimation.setInputCloud (cloud);
  estimation.setInputNormals (normals);
  estimation.setSearchMethod (tree);
  estimation.setRadiusSearch (radius);
  typename std::decay_t<Estimation>::PointCloudOut descriptors;
  estimation.compute (descriptors);
  return toRows<Size> (descriptors, values);
}

}  // namespace

bool
parseDescriptorMethod (const std::string& name, DescriptorMethod& method)
{
  for (const auto& entry : method_names)
    if (name == entry.first) {
      method = entry.second;
      return true;
    }
  return false;
}

std::string
descriptorMethodName (DescriptorMethod method)
{
  for (const auto& entry : method_names)
    if (method == entry.second)
      return entry.first;
  return "";
}

bool
describePoints (DescriptorMethod method, const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, double unit,
                const DescriptorOptions& options, Eigen::MatrixXf& rows, std::string& error)
{
  if (method == DescriptorMethod::TRIVIAL) {
    Eigen::Vector4f centroid;
    pcl::compute3DCentroid (*cloud, centroid);
    rows.resize (Eigen::Index (cloud->size ()), 3);
    for (std::size_t i = 0; i < cloud->size (); ++i)
      rows.row (Eigen::Index (i)) = ((*cloud)[i].getVector3fMap () - centroid.head<3> ()).transpose ();
    return true;
  }
  if (method == DescriptorMethod::LEARNED) {
    EmbeddingEstimation<pcl::PointXYZ, pcl::SymmatchSignature20> estimation;
    estimation.setModel (options.model);
    estimation.setFrameChoice (options.frame_choice);
    estimation.setSubsetAveraging (options.averaging);
    estimation.setNumberOfThreads (unsigned (options.threads));
    estimation.setInputCloud (cloud);
    pcl::PointCloud<pcl::SymmatchSignature20> descriptors;
    estimation.compute (descriptors);
    if (descriptors.size () != cloud->size ()) {
      error = "the embedding failed";
      return false;
    }
    rows = toRows<20> (descriptors, [] (const pcl::SymmatchSignature20& d) { return d.descriptor; });
    return true;
  }
  const auto tree = std::make_shared<pcl::search::KdTree<pcl::PointXYZ>> ();
  const auto normals = std::make_shared<pcl::PointCloud<pcl::Normal>> ();
  pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> normal_estimation (unsigned (options.threads));
  normal_estimation.setInputCloud (cloud);
  normal_estimation.setSearchMethod (tree);
  normal_estimation.setRadiusSearch (options.normal_radius * unit);
  // Normals towards the outside of a closed body: away from its centroid.
  Eigen::Vector4f centroid;
  pcl::compute3DCentroid (*cloud, centroid);
  normal_estimation.compute (*normals);
  for (std::size_t i = 0; i < cloud->size (); ++i) {
    pcl::Normal& n = (*normals)[i];
    if (n.getNormalVector3fMap ().dot ((*cloud)[i].getVector3fMap () - centroid.head<3> ()) < 0.0f)
      n.getNormalVector3fMap () *= -1.0f;
  }
  if (method == DescriptorMethod::FPFH)
    rows = estimate<33> (
        pcl::FPFHEstimationOMP<pcl::PointXYZ, pcl::Normal, pcl::FPFHSignature33> (unsigned (options.threads)), cloud,
        normals, tree, options.fpfh_radius * unit, [] (const pcl::FPFHSignature33& d) { return d.histogram; });
  else
    rows = estimate<352> (pcl::SHOTEstimationOMP<pcl::PointXYZ, pcl::Normal, pcl::SHOT352> (unsigned (options.threads)),
                          cloud, normals, tree, options.shot_radius * unit,
                          [] (const pcl::SHOT352& d) { return d.descriptor; });
  if (Eigen::Index (cloud->size ()) != rows.rows ()) {
    error = "the descriptor estimation failed";
    return false;
  }
  return true;
}

}  // namespace symmatch
}  // namespace pcl
