#include "nn/impl/local_support.hpp"

namespace pcl {
namespace symmatch {

#define PCL_SYMMATCH_INSTANTIATE_LOCAL_SUPPORT(T)                                                                      \
  template void localSupport<T> (const MatrixT<T>&, const std::vector<int>&, T,                                        \
                                 const Eigen::Map<const RowMatrixT<T>>&, MatrixT<T>&, Eigen::MatrixXi*, int);          \
  template void localSupportBackward<T> (const MatrixT<T>&, const Eigen::MatrixXi&,                                    \
                                         const Eigen::Map<const RowMatrixT<T>>&, const MatrixT<T>&,                    \
                                         Eigen::Map<RowMatrixT<T>>&, MatrixT<T>*, int);

PCL_SYMMATCH_INSTANTIATE_LOCAL_SUPPORT (float)
PCL_SYMMATCH_INSTANTIATE_LOCAL_SUPPORT (double)

}  // namespace symmatch
}  // namespace pcl
