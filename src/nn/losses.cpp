#include "nn/impl/losses.hpp"

namespace pcl {
namespace symmatch {

#define PCL_SYMMATCH_INSTANTIATE_LOSSES(T)                                                                             \
  template T nnLoss<T> (const RowMatrixT<T>&, const MatrixT<T>&, const std::vector<int>&, RowMatrixT<T>*, T);          \
  template T likelihoodLoss<T> (const RowMatrixT<T>&, const std::vector<int>&, RowMatrixT<T>*, T);                     \
  template T commSupLoss<T> (const RowMatrixT<T>&, const std::vector<int>&, const std::vector<int>&, RowMatrixT<T>*,   \
                             T, int);                                                                                  \
  template T commUnsLoss<T> (const RowMatrixT<T>&, const std::vector<int>&, const RowMatrixT<T>&,                      \
                             const RowMatrixT<T>&, CommUnsGrad<T>*, T, int);                                           \
  template T turnLoss<T> (const MatrixT<T>&, const MatrixT<T>&, const MatrixT<T>&, T, MatrixT<T>*, MatrixT<T>*,        \
                          MatrixT<T>*, T);

PCL_SYMMATCH_INSTANTIATE_LOSSES (float)
PCL_SYMMATCH_INSTANTIATE_LOSSES (double)

}  // namespace symmatch
}  // namespace pcl
