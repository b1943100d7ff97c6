#include "nn/impl/soft_map.hpp"

namespace pcl {
namespace symmatch {

#define PCL_SYMMATCH_INSTANTIATE_SOFT_MAP(T)                                                                           \
  template void softMap<T> (const MatrixT<T>&, const MatrixT<T>&, T, RowMatrixT<T>&, int);                             \
  template void softMapBackward<T> (const MatrixT<T>&, const MatrixT<T>&, const RowMatrixT<T>&, T, RowMatrixT<T>&,     \
                                    MatrixT<T>&, MatrixT<T>&, int);

PCL_SYMMATCH_INSTANTIATE_SOFT_MAP (float)
PCL_SYMMATCH_INSTANTIATE_SOFT_MAP (double)

}  // namespace symmatch
}  // namespace pcl
