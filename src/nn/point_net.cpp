#include "nn/impl/point_net.hpp"

namespace pcl {
namespace symmatch {

bool
PointNetConfig::isValid (std::string& reason) const
{
  constexpr int kMaxWidth = 65536;
  const auto check = [&] (const std::vector<int>& widths, const char* name) {
    for (int w : widths)
      if (w < 1 || w > kMaxWidth) {
        reason = std::string (name) + " width " + std::to_string (w) + " is outside [1, 65536]";
        return false;
      }
    return true;
  };
  if (point_widths.empty ()) {
    reason = "the per-point MLP has no layer";
    return false;
  }
  if (head_widths.empty ()) {
    reason = "the head has no hidden layer";
    return false;
  }
  if (embedding_size < 1 || embedding_size > kMaxWidth) {
    reason = "embedding size " + std::to_string (embedding_size) + " is outside [1, 65536]";
    return false;
  }
  if (!(local_radius >= 0.0f && local_radius <= 1e6f)) {
    reason = "local radius " + std::to_string (local_radius) + " is not in [0, 1e6]";
    return false;
  }
  return check (point_widths, "per-point") && check (global_widths, "global") && check (head_widths, "head");
}

bool
PointNetConfig::operator== (const PointNetConfig& other) const
{
  return point_widths == other.point_widths && global_widths == other.global_widths &&
         head_widths == other.head_widths && embedding_size == other.embedding_size &&
         local_radius == other.local_radius;
}

template class PointNet<float>;
template class PointNet<double>;

}  // namespace symmatch
}  // namespace pcl
