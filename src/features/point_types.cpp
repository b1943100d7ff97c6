#include <pcl/symmatch/point_types.h>

// PCL precompiles its searches for its own point types only; these are the ones for the
// descriptor types, so that users need not include the implementations. PCLBase is the
// base of CorrespondenceEstimation (whose implementation its header includes).
#include <pcl/impl/instantiate.hpp>
#include <pcl/impl/pcl_base.hpp>
#include <pcl/kdtree/impl/kdtree_flann.hpp>
#include <pcl/search/impl/kdtree.hpp>
#include <pcl/search/impl/search.hpp>

namespace pcl {

std::ostream&
operator<< (std::ostream& os, const SymmatchSignature20& p)
{
  return symmatch::detail::printSignature (os, p);
}

std::ostream&
operator<< (std::ostream& os, const SymmatchSignature40& p)
{
  return symmatch::detail::printSignature (os, p);
}

std::ostream&
operator<< (std::ostream& os, const SymmatchSignature60& p)
{
  return symmatch::detail::printSignature (os, p);
}

}  // namespace pcl

PCL_INSTANTIATE (PCLBase, PCL_SYMMATCH_SIGNATURE_TYPES)
PCL_INSTANTIATE (KdTreeFLANN, PCL_SYMMATCH_SIGNATURE_TYPES)
PCL_INSTANTIATE (Search, PCL_SYMMATCH_SIGNATURE_TYPES)
PCL_INSTANTIATE (KdTree, PCL_SYMMATCH_SIGNATURE_TYPES)
