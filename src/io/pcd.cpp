#include "io/shape_formats.h"

#include <pcl/io/lzf.h>

#include <algorithm>
#include <limits>
#include <set>

namespace pcl {
namespace symmatch {
namespace detail {

namespace {

struct PcdField
{
  std::string_view name;
  Scalar type;
  std::uint64_t count = 1;
  std::uint64_t offset = 0;  // bytes into a point
  std::uint64_t value = 0;   // index of its first value on an ASCII line
};

// Caps that keep every size below computable in 64 bits; real files are far below them.
constexpr std::uint64_t kMaxFieldCount = 1u << 20;
constexpr std::uint64_t kMaxPointBytes = 1u << 20;
constexpr std::uint64_t kMaxPoints = std::numeric_limits<std::uint32_t>::max ();
// A 3-byte LZF back-reference expands to at most 264 bytes.
constexpr std::uint64_t kMaxLzfExpansion = 88;

}  // namespace

bool
readPcd (Reporter& report, std::string_view bytes, Cloud& cloud)
{
  LineReader lines (bytes);
  std::string_view line, data;
  Tokens tokens;
  std::set<std::string_view> seen;
  std::vector<PcdField> fields;
  Tokens sizes, types, counts;
  std::uint64_t width = 0, height = 1, points = 0;
  bool have_width = false, have_points = false;
  while (data.empty ()) {
    if (!lines.next (line))
      return report.fail ("bad header: no DATA line");
    const std::size_t at = lines.number ();
    if (isBinary (line))
      return report.failAt (at, "bad header: binary data before the DATA line");
    splitTokens (line, tokens);
    if (tokens.empty () || tokens[0][0] == '#')
      continue;
    const std::string_view key = tokens[0];
    const Tokens values (tokens.begin () + 1, tokens.end ());
    if (!seen.insert (key).second)
      return report.failAt (at, "bad header: a second " + std::string (key) + " line");
    const bool single = values.size () == 1;
    if (key == "VERSION")
      continue;
    if (key == "FIELDS") {
      for (std::string_view name : values)
        fields.push_back ({name, {}, 1, 0, 0});
    }
    else if (key == "SIZE")
      sizes = values;
    else if (key == "TYPE")
      types = values;
    else if (key == "COUNT")
      counts = values;
    else if (key == "VIEWPOINT") {
      if (values.size () != 7)
        return report.failAt (at, "bad header: VIEWPOINT needs 7 values");
      for (std::string_view value : values)
        if (!checkNumber (report, at, value))
          return false;
    }
    else if ((key == "WIDTH" || key == "HEIGHT" || key == "POINTS") && single) {
      std::uint64_t& target = key == "WIDTH" ? width : key == "HEIGHT" ? height : points;
      if (!parseCount (report, at, values[0], std::string (key), target))
        return false;
      if (target > kMaxPoints)
        return report.failAt (at, std::string (key) + " " + shown (values[0]) + " is too large");
      have_width = have_width || key == "WIDTH";
      have_points = have_points || key == "POINTS";
    }
    else if (key == "DATA" && single &&
             (values[0] == "ascii" || values[0] == "binary" || values[0] == "binary_compressed"))
      data = values[0];
    else
      return report.failAt (at, "bad header line " + shown (line));
  }

  if (fields.empty ())
    return report.fail ("bad header: no FIELDS line");
  if (sizes.size () != fields.size () || types.size () != fields.size () ||
      (!counts.empty () && counts.size () != fields.size ()))
    return report.fail ("bad header: SIZE, TYPE and COUNT must have one entry per field");
  if (!have_points)
    return report.fail ("bad header: no POINTS line");
  if (!have_width)
    width = points;
  if (width * height != points)
    return report.fail ("bad header: WIDTH x HEIGHT (" + std::to_string (width) + " x " + std::to_string (height) +
                        ") differs from POINTS (" + std::to_string (points) + ")");
  std::uint64_t point_bytes = 0, point_values = 0;
  const PcdField* xyz[3] = {nullptr, nullptr, nullptr};
  for (std::size_t f = 0; f < fields.size (); ++f) {
    PcdField& field = fields[f];
    std::uint64_t size;
    if (!parseCount (report, 0, sizes[f], "SIZE", size))
      return false;
    const std::string_view type = types[f];
    if (type.size () != 1 || (type[0] != 'I' && type[0] != 'U' && type[0] != 'F') ||
        (size != 1 && size != 2 && size != 4 && size != 8) || (type[0] == 'F' && size < 4))
      return report.fail ("bad header: field " + shown (field.name) + " has TYPE " + shown (type) + " and SIZE " +
                          shown (sizes[f]) + " (expected I or U of 1, 2, 4 or 8 bytes, F of 4 or 8)");
    field.type = {type[0] == 'I' ? 'i' : type[0] == 'U' ? 'u' : 'f', static_cast<unsigned> (size)};
    if (!counts.empty () && !parseCount (report, 0, counts[f], "COUNT", field.count))
      return false;
    if (field.count == 0 || field.count > kMaxFieldCount)
      return report.fail ("bad header: field " + shown (field.name) + " has COUNT " + std::to_string (field.count));
    field.offset = point_bytes;
    field.value = point_values;
    point_bytes += size * field.count;
    point_values += field.count;
    if (point_bytes > kMaxPointBytes)
      return report.fail ("bad header: a point takes more than " + std::to_string (kMaxPointBytes) + " bytes");
    for (int axis = 0; axis < 3; ++axis)
      if (field.name == std::string_view (kAxes + axis, 1)) {
        if (xyz[axis])
          return report.fail ("bad header: two fields named " + shown (field.name));
        if (field.count != 1)
          return report.fail ("field " + shown (field.name) + " has COUNT " + std::to_string (field.count) +
                              ", a coordinate needs 1");
        xyz[axis] = &field;
      }
  }
  for (int axis = 0; axis < 3; ++axis)
    if (!xyz[axis])
      return report.fail ("the file has no " + std::string (1, kAxes[axis]) + " field");

  const std::size_t header_end = lines.offset ();
  const std::uint64_t available = lines.remaining ();
  const std::uint64_t data_bytes = points * point_bytes;
  if (data == "ascii") {
    // A value takes at least one character and one separator (the last one excepted).
    if (!fits (points, 2 * point_values, available + 1))
      return report.fail ("truncated or corrupted: the header declares " + std::to_string (points) + " points of " +
                          std::to_string (point_values) + " values, more than the " + std::to_string (available) +
                          " bytes of data can hold");
    cloud.reserve (points);
    while (lines.next (line)) {
      const std::size_t at = lines.number ();
      if (isBinary (line))
        return report.failAt (at, "binary data in an ASCII PCD file");
      splitTokens (line, tokens);
      if (tokens.empty ())
        continue;
      if (cloud.size () == points)
        return report.failAt (at, "more point lines than the header's POINTS (" + std::to_string (points) + ")");
      if (tokens.size () != point_values)
        return report.failAt (at, std::to_string (tokens.size ()) + " values, the header declares " +
                                      std::to_string (point_values) + " per point");
      float coordinates[3] = {0.0f, 0.0f, 0.0f};
      for (std::size_t t = 0; t < tokens.size (); ++t) {
        const auto axis = std::find_if (xyz, xyz + 3, [t] (const PcdField* field) { return field->value == t; });
        if (axis != xyz + 3 ? !parseCoordinate (report, at, tokens[t], coordinates[axis - xyz])
                            : !checkNumber (report, at, tokens[t]))
          return false;
      }
      if (!addVertex (report, at, coordinates, cloud))
        return false;
    }
    if (cloud.size () < points)
      return report.fail ("truncated: the header declares " + std::to_string (points) + " points, the file has " +
                          std::to_string (cloud.size ()));
    return true;
  }

  const unsigned char* body = reinterpret_cast<const unsigned char*> (bytes.data () + header_end);
  // binary: the points one after the other; binary_compressed: LZF of the fields one after
  // the other (all x, then all y, ...), behind its compressed and uncompressed sizes.
  std::vector<unsigned char> unpacked;
  if (data == "binary") {
    if (available < data_bytes)
      return report.fail ("truncated: the header's " + std::to_string (points) + " points need " +
                          std::to_string (data_bytes) + " bytes, " + std::to_string (available) + " follow the header");
    if (available > data_bytes)
      return report.fail (std::to_string (available - data_bytes) + " unexpected bytes after the points");
  }
  else {
    if (available < 8)
      return report.fail ("truncated: no room for the sizes of the compressed data");
    const std::uint64_t packed = decodeU32 (bytes.data () + header_end);
    const std::uint64_t size = decodeU32 (bytes.data () + header_end + 4);
    if (packed > available - 8)
      return report.fail ("truncated: the compressed data declares " + std::to_string (packed) + " bytes, " +
                          std::to_string (available - 8) + " follow");
    if (packed < available - 8)
      return report.fail (std::to_string (available - 8 - packed) + " unexpected bytes after the compressed data");
    if (size != data_bytes)
      return report.fail ("corrupted: the compressed data unpacks to " + std::to_string (size) +
                          " bytes, the header's points need " + std::to_string (data_bytes));
    if (data_bytes > kMaxLzfExpansion * packed)
      return report.fail ("corrupted: " + std::to_string (packed) + " bytes of LZF data cannot unpack to " +
                          std::to_string (data_bytes));
    unpacked.resize (data_bytes);
    if (data_bytes > 0 && pcl::lzfDecompress (body + 8, static_cast<unsigned> (packed), unpacked.data (),
                                              static_cast<unsigned> (data_bytes)) != data_bytes)
      return report.fail ("corrupted compressed data");
  }
  cloud.reserve (points);
  for (std::uint64_t i = 0; i < points; ++i) {
    float coordinates[3] = {0.0f, 0.0f, 0.0f};
    for (int axis = 0; axis < 3; ++axis) {
      const PcdField& field = *xyz[axis];
      const unsigned char* at = unpacked.empty () ? body + i * point_bytes + field.offset
                                                  : unpacked.data () + points * field.offset + i * field.type.size;
      coordinates[axis] = toFloat (decodeScalar (at, field.type, false));
    }
    if (!addVertex (report, 0, coordinates, cloud))
      return false;
  }
  return true;
}

}  // namespace detail
}  // namespace symmatch
}  // namespace pcl
