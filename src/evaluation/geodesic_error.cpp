#include "common/atomic_file.h"
#include "common/checksum.h"
#include "common/whole_file.h"
#include <pcl/symmatch/evaluation/geodesic_error.h>
#include <pcl/symmatch/geometry/geodesic_distance.h>

#include <pcl/console/print.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <unistd.h>

namespace pcl {
namespace symmatch {

namespace {

// The cache is a scratch file for this machine: native byte order, checked by a marker.
constexpr char kMagic[8] = {'S', 'Y', 'M', 'G', 'E', 'O', 'D', '1'};
constexpr std::uint32_t kByteOrder = 0x01020304u;

struct CacheHeader
{
  char magic[8];
  std::uint32_t byte_order;
  std::uint32_t key;
  std::uint64_t vertex_count;
  std::uint64_t source_count;
  double area;
};

// Written and checksummed in pieces so that a 625 MB matrix is never copied whole.
constexpr std::size_t kChunk = std::size_t (1) << 24;

}  // namespace

std::uint32_t
GeodesicError::meshKey (const pcl::PointCloud<pcl::PointXYZ>& vertices, const std::vector<Eigen::Vector3i>& triangles,
                        const std::vector<int>& sources)
{
  std::uint32_t key = 0;
  for (const pcl::PointXYZ& p : vertices)
    key = crc32 (reinterpret_cast<const char*> (p.data), 3 * sizeof (float), key);
  key = crc32 (reinterpret_cast<const char*> (triangles.data ()), triangles.size () * sizeof (Eigen::Vector3i), key);
  return crc32 (reinterpret_cast<const char*> (sources.data ()), sources.size () * sizeof (int), key);
}

bool
GeodesicError::compute (const pcl::PointCloud<pcl::PointXYZ>& vertices, const std::vector<Eigen::Vector3i>& triangles,
                        const std::vector<int>& truth_vertices, std::string& error)
{
  return computeCached (vertices, triangles, truth_vertices, "", error);
}

bool
GeodesicError::computeCached (const pcl::PointCloud<pcl::PointXYZ>& vertices,
                              const std::vector<Eigen::Vector3i>& triangles, const std::vector<int>& truth_vertices,
                              const std::string& cache_path, std::string& error)
{
  const int n = static_cast<int> (vertices.size ());
  std::vector<int> sources = truth_vertices;
  std::sort (sources.begin (), sources.end ());
  sources.erase (std::unique (sources.begin (), sources.end ()), sources.end ());
  if (sources.empty ()) {
    error = "no ground-truth vertices";
    return false;
  }
  if (sources.front () < 0 || sources.back () >= n) {
    error = "ground-truth vertex " + std::to_string (sources.front () < 0 ? sources.front () : sources.back ()) +
            " out of range (" + std::to_string (n) + " vertices)";
    return false;
  }
  const std::uint32_t key = meshKey (vertices, triangles, sources);
  loaded_ = !cache_path.empty () && load (cache_path, key, vertices.size (), sources);
  if (!loaded_) {
    const GeodesicDistance geodesics (vertices, triangles);
    if (!geodesics.isValid ()) {
      error = "mesh: " + geodesics.getError ();
      return false;
    }
    geodesics.compute (sources, distances_);
    area_ = geodesics.getArea ();
    sources_ = sources;
    if (!cache_path.empty () && !save (cache_path, key, error))
      return false;
  }
  source_row_.assign (vertices.size (), -1);
  for (std::size_t s = 0; s < sources_.size (); ++s)
    source_row_[sources_[s]] = static_cast<int> (s);
  return true;
}

bool
GeodesicError::evaluate (const std::vector<int>& predicted, const std::vector<int>& truth, std::vector<float>& errors,
                         std::string& error) const
{
  if (predicted.size () != truth.size ()) {
    error = std::to_string (predicted.size ()) + " predicted vertices for " + std::to_string (truth.size ()) +
            " ground-truth vertices";
    return false;
  }
  const int n = static_cast<int> (source_row_.size ());
  const float scale = static_cast<float> (1.0 / std::sqrt (area_));
  std::vector<float> result (truth.size ());
  for (std::size_t i = 0; i < truth.size (); ++i) {
    if (truth[i] < 0 || truth[i] >= n || source_row_[truth[i]] < 0) {
      error = "ground-truth vertex " + std::to_string (truth[i]) + " has no distances";
      return false;
    }
    if (predicted[i] < 0 || predicted[i] >= n) {
      error =
          "predicted vertex " + std::to_string (predicted[i]) + " out of range (" + std::to_string (n) + " vertices)";
      return false;
    }
    // The heat method leaves the source itself a rounding error away from zero.
    result[i] = std::max (0.0f, distances_ (source_row_[truth[i]], predicted[i])) * scale;
  }
  errors = std::move (result);
  return true;
}

bool
GeodesicError::load (const std::string& path, std::uint32_t key, std::size_t vertex_count,
                     const std::vector<int>& sources)
{
  // Read in pieces, as it is written, rather than whole: the matrix is never held twice.
  std::string reason;
  const int fd = openRegularFile (path, reason);
  std::FILE* file = fd >= 0 ? ::fdopen (fd, "rb") : nullptr;
  if (!file) {
    if (fd >= 0)
      ::close (fd);
    std::error_code ignored;
    if (!std::filesystem::exists (path, ignored))
      return false;  // not cached yet
  }
  bool in = file != nullptr;
  const auto read = [&] (void* data, std::size_t size) { in = in && std::fread (data, 1, size, file) == size; };
  CacheHeader header;
  read (&header, sizeof header);
  const bool matches = in && std::memcmp (header.magic, kMagic, sizeof kMagic) == 0 &&
                       header.byte_order == kByteOrder && header.key == key && header.vertex_count == vertex_count &&
                       header.source_count == sources.size ();
  std::vector<int> stored (sources.size ());
  Eigen::MatrixXf distances;
  std::uint32_t checksum = 0, stored_checksum = 0;
  if (matches) {
    checksum = crc32 (reinterpret_cast<const char*> (&header), sizeof header);
    read (stored.data (), stored.size () * sizeof (int));
    checksum = crc32 (reinterpret_cast<const char*> (stored.data ()), stored.size () * sizeof (int), checksum);
    distances.resize (Eigen::Index (sources.size ()), Eigen::Index (vertex_count));
    char* data = reinterpret_cast<char*> (distances.data ());
    const std::size_t bytes = std::size_t (distances.size ()) * sizeof (float);
    for (std::size_t offset = 0; in && offset < bytes; offset += kChunk) {
      const std::size_t size = std::min (kChunk, bytes - offset);
      read (data + offset, size);
      checksum = crc32 (data + offset, size, checksum);
    }
    read (&stored_checksum, sizeof stored_checksum);
  }
  if (file)
    std::fclose (file);
  if (!matches || !in || stored != sources || stored_checksum != checksum) {
    PCL_WARN ("[pcl::symmatch::GeodesicError::load] %s holds other or damaged distances; computing them again\n",
              path.c_str ());
    return false;
  }
  sources_ = std::move (stored);
  distances_ = std::move (distances);
  area_ = header.area;
  return true;
}

bool
GeodesicError::save (const std::string& path, std::uint32_t key, std::string& error) const
{
  CacheHeader header;
  std::memcpy (header.magic, kMagic, sizeof kMagic);
  header.byte_order = kByteOrder;
  header.key = key;
  header.vertex_count = std::uint64_t (distances_.cols ());
  header.source_count = std::uint64_t (sources_.size ());
  header.area = area_;
  return replaceFile (
      path,
      [&] (int fd, const std::string& temp_path, std::string& write_error) {
        std::uint32_t checksum = 0;
        const auto write = [&] (const char* data, std::size_t size) {
          checksum = crc32 (data, size, checksum);
          return writeAll (fd, std::string (data, size), temp_path, write_error);
        };
        bool ok = write (reinterpret_cast<const char*> (&header), sizeof header) &&
                  write (reinterpret_cast<const char*> (sources_.data ()), sources_.size () * sizeof (int));
        const char* data = reinterpret_cast<const char*> (distances_.data ());
        const std::size_t bytes = std::size_t (distances_.size ()) * sizeof (float);
        for (std::size_t offset = 0; ok && offset < bytes; offset += kChunk)
          ok = write (data + offset, std::min (kChunk, bytes - offset));
        const std::uint32_t stored = checksum;
        return ok && writeAll (fd, std::string (reinterpret_cast<const char*> (&stored), sizeof stored), temp_path,
                               write_error);
      },
      error);
}

}  // namespace symmatch
}  // namespace pcl
