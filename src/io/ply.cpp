#include "common/atomic_file.h"
#include "io/shape_formats.h"
#include <pcl/symmatch/shape_io.h>

#include <pcl/io/ply_io.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace pcl {
namespace symmatch {
namespace detail {

namespace {

struct PlyProperty
{
  std::string_view name;
  Scalar type;
  bool list = false;
  Scalar length_type;  // of a list
};

struct PlyElement
{
  std::string_view name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

bool
plyScalar (std::string_view name, Scalar& type)
{
  static const std::pair<std::string_view, Scalar> kTypes[] = {
      {"char", {'i', 1}},  {"uchar", {'u', 1}},  {"short", {'i', 2}},   {"ushort", {'u', 2}},
      {"int", {'i', 4}},   {"uint", {'u', 4}},   {"float", {'f', 4}},   {"double", {'f', 8}},
      {"int8", {'i', 1}},  {"uint8", {'u', 1}},  {"int16", {'i', 2}},   {"uint16", {'u', 2}},
      {"int32", {'i', 4}}, {"uint32", {'u', 4}}, {"float32", {'f', 4}}, {"float64", {'f', 8}}};
  for (const auto& [type_name, scalar] : kTypes)
    if (name == type_name) {
      type = scalar;
      return true;
    }
  return false;
}

enum class PlyFormat
{
  kAscii,
  kLittleEndian,
  kBigEndian
};

}  // namespace

bool
readPly (Reporter& report, std::string_view bytes, Cloud& cloud)
{
  LineReader lines (bytes);
  std::string_view line;
  Tokens tokens;
  if (!lines.next (line) || line != "ply")
    return report.fail ("not a PLY file (the first line is not 'ply')");
  std::vector<PlyElement> elements;
  bool have_format = false, ended = false;
  PlyFormat format = PlyFormat::kAscii;
  while (!ended && lines.next (line)) {
    const std::size_t at = lines.number ();
    if (isBinary (line))
      return report.failAt (at, "bad header: binary data before end_header");
    splitTokens (line, tokens);
    if (tokens.empty () || tokens[0] == "comment" || tokens[0] == "obj_info")
      continue;
    const std::string_view key = tokens[0];
    if (key == "format" && !have_format && tokens.size () == 3 && tokens[2] == "1.0" &&
        (tokens[1] == "ascii" || tokens[1] == "binary_little_endian" || tokens[1] == "binary_big_endian")) {
      have_format = true;
      format = tokens[1] == "ascii"                  ? PlyFormat::kAscii
               : tokens[1] == "binary_little_endian" ? PlyFormat::kLittleEndian
                                                     : PlyFormat::kBigEndian;
    }
    else if (key == "element" && tokens.size () == 3) {
      elements.push_back ({tokens[1], 0, {}});
      if (!parseCount (report, at, tokens[2], "element count", elements.back ().count))
        return false;
    }
    else if (key == "property" && !elements.empty () &&
             (tokens.size () == 3 || (tokens.size () == 5 && tokens[1] == "list"))) {
      PlyProperty property;
      property.list = tokens.size () == 5;
      property.name = tokens.back ();
      if (!plyScalar (tokens[tokens.size () - 2], property.type) ||
          (property.list && (!plyScalar (tokens[2], property.length_type) || property.length_type.kind == 'f')))
        return report.failAt (at, "bad header: unknown property type in " + shown (line));
      elements.back ().properties.push_back (property);
    }
    else if (key == "end_header" && tokens.size () == 1)
      ended = true;
    else
      return report.failAt (at, "bad header line " + shown (line));
  }
  if (!ended)
    return report.fail ("bad header: no end_header line");
  if (!have_format)
    return report.fail ("bad header: no format line");

  const PlyElement* vertex = nullptr;
  int xyz[3] = {-1, -1, -1};
  for (const PlyElement& element : elements) {
    if (element.count > 0 && element.properties.empty ())
      return report.fail ("bad header: element " + shown (element.name) + " has no properties");
    if (element.name != "vertex")
      continue;
    if (vertex)
      return report.fail ("bad header: two vertex elements");
    vertex = &element;
    for (std::size_t p = 0; p < element.properties.size (); ++p)
      for (int axis = 0; axis < 3; ++axis)
        if (element.properties[p].name == std::string_view (kAxes + axis, 1)) {
          if (xyz[axis] >= 0 || element.properties[p].list)
            return report.fail ("bad header: the vertex element needs one scalar " +
                                shown (element.properties[p].name) + " property");
          xyz[axis] = static_cast<int> (p);
        }
  }
  if (!vertex)
    return report.fail ("bad header: no vertex element");
  for (int axis = 0; axis < 3; ++axis)
    if (xyz[axis] < 0)
      return report.fail ("the vertex element has no " + std::string (1, kAxes[axis]) + " property");

  // Every row takes a minimum number of bytes; the counts must fit in the file before
  // anything is reserved or looped over.
  const bool ascii = format == PlyFormat::kAscii;
  std::uint64_t available = lines.remaining () + (ascii ? 1 : 0);  // the last line end is optional
  for (const PlyElement& element : elements) {
    std::uint64_t row_bytes = 0;
    for (const PlyProperty& property : element.properties)
      row_bytes += ascii ? 2 : property.list ? property.length_type.size : property.type.size;
    if (!fits (element.count, row_bytes, available))
      return report.fail ("truncated or corrupted: the header declares " + std::to_string (element.count) + " " +
                          shown (element.name) + " elements, more than the " + std::to_string (lines.remaining ()) +
                          " bytes of data can hold");
    available -= element.count * row_bytes;
  }
  cloud.reserve (vertex->count);

  float coordinates[3] = {0.0f, 0.0f, 0.0f};
  if (ascii) {
    for (const PlyElement& element : elements)
      for (std::uint64_t row = 0; row < element.count; ++row) {
        do
          if (!lines.next (line))
            return report.fail ("truncated: the header declares " + std::to_string (element.count) + " " +
                                shown (element.name) + " elements, the file ends after " + std::to_string (row));
        while (line.find_first_not_of (" \t\r") == std::string_view::npos);
        const std::size_t at = lines.number ();
        if (isBinary (line))
          return report.failAt (at, "binary data in an ASCII PLY file");
        splitTokens (line, tokens);
        std::size_t t = 0;
        for (std::size_t p = 0; p < element.properties.size (); ++p) {
          const PlyProperty& property = element.properties[p];
          auto fewer = [&] {
            return report.failAt (at,
                                  "fewer values than the header declares for a " + shown (element.name) + " element");
          };
          std::uint64_t length = 1;
          if (property.list) {
            if (t == tokens.size ())
              return fewer ();
            if (!parseCount (report, at, tokens[t++], "list length", length))
              return false;
          }
          if (length > tokens.size () - t)
            return fewer ();
          const int* axis = &element == vertex ? std::find (xyz, xyz + 3, static_cast<int> (p)) : xyz + 3;
          for (std::uint64_t v = 0; v < length; ++v, ++t)
            if (axis != xyz + 3 ? !parseCoordinate (report, at, tokens[t], coordinates[axis - xyz])
                                : !checkNumber (report, at, tokens[t]))
              return false;
        }
        if (t != tokens.size ())
          return report.failAt (at, "more values than the header declares for a " + shown (element.name) + " element");
        if (&element == vertex && !addVertex (report, at, coordinates, cloud))
          return false;
      }
    while (lines.next (line))
      if (line.find_first_not_of (" \t\r") != std::string_view::npos)
        return report.failAt (lines.number (), "data after the last element");
    return true;
  }

  const bool big_endian = format == PlyFormat::kBigEndian;
  const unsigned char* data = reinterpret_cast<const unsigned char*> (bytes.data ());
  std::uint64_t at = lines.offset ();
  for (const PlyElement& element : elements)
    for (std::uint64_t row = 0; row < element.count; ++row) {
      for (std::size_t p = 0; p < element.properties.size (); ++p) {
        const PlyProperty& property = element.properties[p];
        std::uint64_t length = 1;
        if (property.list) {
          if (bytes.size () - at < property.length_type.size)
            return report.fail ("truncated in a " + shown (element.name) + " element");
          const double value = decodeScalar (data + at, property.length_type, big_endian);
          if (value < 0)
            return report.fail ("corrupted: a negative list length in a " + shown (element.name) + " element");
          length = static_cast<std::uint64_t> (value);
          at += property.length_type.size;
        }
        if (!fits (length, property.type.size, bytes.size () - at))
          return report.fail ("truncated in a " + shown (element.name) + " element");
        if (&element == vertex) {
          const int* axis = std::find (xyz, xyz + 3, static_cast<int> (p));
          if (axis != xyz + 3)
            coordinates[axis - xyz] = toFloat (decodeScalar (data + at, property.type, big_endian));
        }
        at += length * property.type.size;
      }
      if (&element == vertex && !addVertex (report, 0, coordinates, cloud))
        return false;
    }
  if (at != bytes.size ())
    return report.fail (std::to_string (bytes.size () - at) + " unexpected bytes after the last element");
  return true;
}

}  // namespace detail

bool
saveColoredPly (const std::string& path, const pcl::PointCloud<pcl::PointXYZRGB>& cloud, std::string& error)
{
  if (cloud.empty ()) {
    error = "refusing to save an empty cloud to '" + path + "'";
    return false;
  }
  for (std::size_t i = 0; i < cloud.size (); ++i)
    if (!std::isfinite (cloud[i].x) || !std::isfinite (cloud[i].y) || !std::isfinite (cloud[i].z)) {
      error = "refusing to save '" + path + "': point " + std::to_string (i) + " is not finite";
      return false;
    }
  return replaceFile (
      path,
      [&] (int, const std::string& temp, std::string& reason) {
        if (pcl::io::savePLYFileBinary (temp, cloud) != 0) {
          reason = "cannot write '" + path + "': PCL's PLY writer failed";
          return false;
        }
        // PCL's writer does not check its stream, so a short write (a full disk, a file size
        // limit) would pass unnoticed: read the file back.
        std::string bytes, problem;
        detail::Reporter check (temp, problem);
        detail::Cloud points;
        if (detail::readFile (check, temp, bytes) && detail::readPly (check, bytes, points) &&
            points.size () == cloud.size ())
          return true;
        reason = "cannot write '" + path + "': the written file does not read back (" +
                 (problem.empty () ? std::to_string (points.size ()) + " points" : problem) + ")";
        return false;
      },
      error);
}

}  // namespace symmatch
}  // namespace pcl
