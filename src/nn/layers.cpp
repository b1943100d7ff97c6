#include "nn/impl/layers.hpp"

namespace pcl {
namespace symmatch {

#define PCL_SYMMATCH_INSTANTIATE_LAYERS(T)                                                                             \
  template void linearForward<T> (const MatrixT<T>&, const LinearView<T>&, MatrixT<T>&, int, bool);                    \
  template void linearBackward<T> (const MatrixT<T>&, const MatrixT<T>&, const LinearView<T>&, LinearGrad<T>&,         \
                                   MatrixT<T>*, int, bool);                                                            \
  template void batchNormReluForward<T> (const Eigen::Map<const VectorT<T>>&, const BatchNormView<T>&,                 \
                                         BatchNormCache<T>&, int, const BatchReducer<T>&);                             \
  template void batchNormReluInference<T> (MatrixT<T>&, const Eigen::Map<const VectorT<T>>&, const BatchNormView<T>&,  \
                                           const Eigen::Map<const VectorT<T>>&, const Eigen::Map<const VectorT<T>>&,   \
                                           int);                                                                       \
  template void batchNormReluBackward<T> (BatchNormCache<T>&, const BatchNormView<T>&, BatchNormGrad<T>&, int,         \
                                          const BatchReducer<T>&);                                                     \
  template void updateRunningStats<T> (const BatchNormCache<T>&, BatchNormStats<T>&);                                  \
  template void normalizeRows<T> (const MatrixT<T>&, MatrixT<T>&);                                                     \
  template void normalizeRowsBackward<T> (const MatrixT<T>&, const MatrixT<T>&, const MatrixT<T>&, MatrixT<T>&);

PCL_SYMMATCH_INSTANTIATE_LAYERS (float)
PCL_SYMMATCH_INSTANTIATE_LAYERS (double)

}  // namespace symmatch
}  // namespace pcl
