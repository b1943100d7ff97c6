#include <pcl/symmatch/visualization/correspondence_colors.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace pcl {
namespace symmatch {

namespace {

constexpr float kDarkest = 0.2f;  // keeps shapes visible on black and apart from kUnmatched
const Eigen::Vector3f kUnmatched = Eigen::Vector3f::Zero ();

const Eigen::Vector3f&
matchColor (const std::vector<int>& map, std::size_t i, const std::vector<Eigen::Vector3f>& colors)
{
  if (i < map.size () && map[i] >= 0 && static_cast<std::size_t> (map[i]) < colors.size ())
    return colors[map[i]];
  return kUnmatched;
}

pcl::PointXYZRGB
coloredPoint (const pcl::PointXYZ& point, const Eigen::Vector3f& color, float shift_x)
{
  pcl::PointXYZRGB out;
  out.x = point.x + shift_x;
  out.y = point.y;
  out.z = point.z;
  out.r = static_cast<std::uint8_t> (std::lround (255.0f * color[0]));
  out.g = static_cast<std::uint8_t> (std::lround (255.0f * color[1]));
  out.b = static_cast<std::uint8_t> (std::lround (255.0f * color[2]));
  out.a = 255;
  return out;
}

float
extentX (const pcl::PointCloud<pcl::PointXYZ>& cloud)
{
  if (cloud.empty ())
    return 0.0f;
  const auto [low, high] = std::minmax_element (
      cloud.begin (), cloud.end (), [] (const pcl::PointXYZ& a, const pcl::PointXYZ& b) { return a.x < b.x; });
  return high->x - low->x;
}

}  // namespace

void
colorByPosition (const pcl::PointCloud<pcl::PointXYZ>& reference, std::vector<Eigen::Vector3f>& rgb)
{
  rgb.clear ();
  if (reference.empty ())
    return;
  Eigen::Array3f low = reference[0].getArray3fMap (), high = low;
  for (const pcl::PointXYZ& point : reference) {
    low = low.min (point.getArray3fMap ());
    high = high.max (point.getArray3fMap ());
  }
  const Eigen::Array3f extent = high - low;
  rgb.reserve (reference.size ());
  for (const pcl::PointXYZ& point : reference) {
    Eigen::Vector3f color;
    for (int axis = 0; axis < 3; ++axis) {
      const float t = extent[axis] > 0.0f ? (point.data[axis] - low[axis]) / extent[axis] : 0.5f;
      color[axis] = kDarkest + (1.0f - kDarkest) * t;
    }
    rgb.push_back (color);
  }
}

void
sideBySide (const pcl::PointCloud<pcl::PointXYZ>& source, const pcl::PointCloud<pcl::PointXYZ>& target,
            const std::vector<int>& source_to_target, pcl::PointCloud<pcl::PointXYZRGB>& out)
{
  std::vector<Eigen::Vector3f> colors;
  colorByPosition (target, colors);
  const float width = std::max (extentX (source), extentX (target));
  // Shapes flat in x still stand apart.
  const float shift = 1.2f * (width > 0.0f ? width : 1.0f);
  out.clear ();
  out.reserve (target.size () + source.size ());
  for (std::size_t i = 0; i < target.size (); ++i)
    out.push_back (coloredPoint (target[i], colors[i], 0.0f));
  for (std::size_t i = 0; i < source.size (); ++i)
    out.push_back (coloredPoint (source[i], matchColor (source_to_target, i, colors), shift));
}

void
symmetryColors (const pcl::PointCloud<pcl::PointXYZ>& cloud, const std::vector<int>& self_map,
                pcl::PointCloud<pcl::PointXYZRGB>& out)
{
  out.clear ();
  if (cloud.empty ())
    return;
  std::vector<Eigen::Vector3f> colors;
  colorByPosition (cloud, colors);
  double sum = 0.0;
  for (const pcl::PointXYZ& point : cloud)
    sum += point.x;
  const float center = static_cast<float> (sum / static_cast<double> (cloud.size ()));
  out.reserve (cloud.size ());
  for (std::size_t i = 0; i < cloud.size (); ++i)
    out.push_back (coloredPoint (cloud[i], cloud[i].x >= center ? colors[i] : matchColor (self_map, i, colors), 0.0f));
}

}  // namespace symmatch
}  // namespace pcl
