#pragma once

#include <pcl/symmatch/eigen_abi.h>

#include <pcl/common/point_tests.h>
#include <pcl/point_representation.h>
#include <pcl/point_types.h>
#include <pcl/register_point_struct.h>

#include <cmath>
#include <ostream>

namespace pcl {
namespace symmatch {
namespace detail {

/** \brief The storage of a learned descriptor of N floats, shared by the SymmatchSignatureN types.
 *
 * Each public type derives from it without adding members, so it stays standard-layout and
 * POINT_CLOUD_REGISTER_POINT_STRUCT can take the offset of the inherited field.
 */
template <int N>
struct SignatureStorage
{
  float descriptor[N] = {0.f};

  static constexpr int
  descriptorSize ()
  {
    return N;
  }
};

/** \brief Prints the values as PCL prints its feature types: "(v0, v1, ..., vN-1)". */
template <int N>
std::ostream&
printSignature (std::ostream& os, const SignatureStorage<N>& p)
{
  os << "(" << p.descriptor[0];
  for (int i = 1; i < N; ++i)
    os << ", " << p.descriptor[i];
  return os << ")";
}

/** \brief True when every value is finite (the estimator writes NaN rows for invalid points). */
template <int N>
bool
isSignatureFinite (const SignatureStorage<N>& p)
{
  for (float v : p.descriptor)
    if (!std::isfinite (v))
      return false;
  return true;
}

}  // namespace detail
}  // namespace symmatch

/** \brief The learned embedding of a point with k = 20 values (pcl::symmatch::EmbeddingEstimation).
 * Descriptors have unit length; matches are nearest neighbours in all 20 dimensions.
 * \ingroup symmatch
 */
struct SymmatchSignature20 : public symmatch::detail::SignatureStorage<20>
{};

/** \brief The learned embedding of a point with k = 40 values (pcl::symmatch::EmbeddingEstimation).
 * \ingroup symmatch
 */
struct SymmatchSignature40 : public symmatch::detail::SignatureStorage<40>
{};

/** \brief The learned embedding of a point with k = 60 values (pcl::symmatch::EmbeddingEstimation).
 * \ingroup symmatch
 */
struct SymmatchSignature60 : public symmatch::detail::SignatureStorage<60>
{};

std::ostream&
operator<< (std::ostream& os, const SymmatchSignature20& p);
std::ostream&
operator<< (std::ostream& os, const SymmatchSignature40& p);
std::ostream&
operator<< (std::ostream& os, const SymmatchSignature60& p);

}  // namespace pcl

/** \brief The descriptor types, as a Boost.Preprocessor sequence for PCL_INSTANTIATE. */
#define PCL_SYMMATCH_SIGNATURE_TYPES (pcl::SymmatchSignature20) (pcl::SymmatchSignature40) (pcl::SymmatchSignature60)
/** \brief The input point types the estimators are precompiled for (any other needs
 * PCL_NO_PRECOMPILE), as a Boost.Preprocessor sequence for PCL_INSTANTIATE_PRODUCT.
 */
#define PCL_SYMMATCH_INPUT_POINT_TYPES (pcl::PointXYZ) (pcl::PointXYZRGB) (pcl::PointXYZI) (pcl::PointNormal)

// PCD field "descriptor" with k values. Registered before the point representations below,
// which read the field list when they are defined.
// clang-format off
POINT_CLOUD_REGISTER_POINT_STRUCT (pcl::SymmatchSignature20,
    (float[20], descriptor, descriptor)
)
POINT_CLOUD_REGISTER_POINT_STRUCT (pcl::SymmatchSignature40,
    (float[40], descriptor, descriptor)
)
POINT_CLOUD_REGISTER_POINT_STRUCT (pcl::SymmatchSignature60,
    (float[60], descriptor, descriptor)
)
// clang-format on

namespace pcl {

// The generic isFinite reads x, y and z, which descriptors lack. PCL's own feature types
// answer true; these check the values, since an invalid point's descriptor is NaN.
template <>
inline bool
isFinite<SymmatchSignature20> (const SymmatchSignature20& p)
{
  return symmatch::detail::isSignatureFinite (p);
}
template <>
inline bool
isFinite<SymmatchSignature40> (const SymmatchSignature40& p)
{
  return symmatch::detail::isSignatureFinite (p);
}
template <>
inline bool
isFinite<SymmatchSignature60> (const SymmatchSignature60& p)
{
  return symmatch::detail::isSignatureFinite (p);
}

// Without these, DefaultPointRepresentation treats an unknown type as floats and keeps only
// the first 3: every KdTree, search and CorrespondenceEstimation would match on 3 of k values.
template <>
class DefaultPointRepresentation<SymmatchSignature20> : public DefaultFeatureRepresentation<SymmatchSignature20>
{};
template <>
class DefaultPointRepresentation<SymmatchSignature40> : public DefaultFeatureRepresentation<SymmatchSignature40>
{};
template <>
class DefaultPointRepresentation<SymmatchSignature60> : public DefaultFeatureRepresentation<SymmatchSignature60>
{};

}  // namespace pcl
