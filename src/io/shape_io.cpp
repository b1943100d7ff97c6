#include "common/atomic_file.h"
#include "common/byte_stream.h"
#include <pcl/symmatch/shape_io.h>

#include <pcl/io/lzf.h>
#include <pcl/io/ply_io.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <set>
#include <string_view>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace pcl {
namespace symmatch {

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using Tokens = std::vector<std::string_view>;

constexpr char kAxes[] = "xyz";

/** \brief Turns a reader's reasons into the one-line error, prefixed by the path. */
class Reporter
{
public:
  Reporter (const std::string& path, std::string& error) : path_ (path), error_ (error) {}

  bool
  fail (const std::string& reason)
  {
    error_ = "'" + path_ + "': " + reason;
    return false;
  }

  /** \brief line 0 stands for "no line" (binary data). */
  bool
  failAt (std::size_t line, const std::string& reason)
  {
    if (line == 0)
      return fail (reason);
    error_ = "'" + path_ + "' line " + std::to_string (line) + ": " + reason;
    return false;
  }

private:
  const std::string& path_;
  std::string& error_;
};

/** \brief A token for a message: quoted, printable, short, so the error stays one line. */
std::string
shown (std::string_view token)
{
  return "'" + printableText (token, 32) + "'";
}

/** \brief The lines of a text, without their '\n' or "\r\n", numbered from 1. */
class LineReader
{
public:
  explicit LineReader (std::string_view text) : text_ (text) {}

  bool
  next (std::string_view& line)
  {
    if (offset_ >= text_.size ())
      return false;
    const std::size_t end = std::min (text_.find ('\n', offset_), text_.size ());
    line = text_.substr (offset_, end - offset_);
    if (!line.empty () && line.back () == '\r')
      line.remove_suffix (1);
    offset_ = std::min (end + 1, text_.size ());
    ++number_;
    return true;
  }

  /** \brief The number of the line last returned. */
  std::size_t
  number () const
  {
    return number_;
  }

  /** \brief Bytes consumed, line ends included. */
  std::size_t
  offset () const
  {
    return offset_;
  }

  std::size_t
  remaining () const
  {
    return text_.size () - offset_;
  }

private:
  std::string_view text_;
  std::size_t offset_ = 0, number_ = 0;
};

/** \brief Control characters other than tab and carriage return mean binary data: text
 * parsers stop there instead of wading through it.
 */
bool
isBinary (std::string_view line)
{
  return std::any_of (line.begin (), line.end (), [] (char c) {
    const unsigned char u = static_cast<unsigned char> (c);
    return (u < 0x20 && u != '\t' && u != '\r') || u == 0x7f;
  });
}

void
splitTokens (std::string_view line, Tokens& tokens)
{
  tokens.clear ();
  std::size_t i = 0;
  while (i < line.size ()) {
    while (i < line.size () && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r'))
      ++i;
    const std::size_t start = i;
    while (i < line.size () && line[i] != ' ' && line[i] != '\t' && line[i] != '\r')
      ++i;
    if (i > start)
      tokens.push_back (line.substr (start, i - start));
  }
}

std::string_view
withoutComment (std::string_view line)
{
  return line.substr (0, line.find ('#'));
}

enum class Number
{
  kOk,
  kNotANumber,
  kOutOfRange
};

/** \brief A whole token as a real, locale-independently; a leading '+' is accepted. */
template <typename Real>
Number
parseReal (std::string_view token, Real& value)
{
  if (token.size () > 1 && token[0] == '+' && token[1] != '+' && token[1] != '-')
    token.remove_prefix (1);
  const char* end = token.data () + token.size ();
  const auto [stop, code] = std::from_chars (token.data (), end, value);
  if (code == std::errc::invalid_argument || stop != end)
    return Number::kNotANumber;
  return code == std::errc::result_out_of_range ? Number::kOutOfRange : Number::kOk;
}

/** \brief As parseReal, but a value too small for float is not an error: it rounds to 0 or
 * a subnormal.
 */
Number
parseFloat (std::string_view token, float& value)
{
  const Number status = parseReal (token, value);
  double wide;
  if (status == Number::kOutOfRange && parseReal (token, wide) == Number::kOk && std::abs (wide) < 1.0) {
    value = static_cast<float> (wide);
    return Number::kOk;
  }
  return status;
}

/** \brief Reports a token that did not parse; out_of_range says what a too-large value is. */
bool
acceptNumber (Reporter& report, std::size_t line, std::string_view token, Number status, const char* out_of_range)
{
  if (status == Number::kOk)
    return true;
  return report.failAt (line, shown (token) + (status == Number::kNotANumber ? " is not a number" : out_of_range));
}

bool
parseCoordinate (Reporter& report, std::size_t line, std::string_view token, float& value)
{
  return acceptNumber (report, line, token, parseFloat (token, value), " is beyond the range of float (not finite)");
}

/** \brief A value that is read but not kept must still be a number (NaN allowed). */
bool
checkNumber (Reporter& report, std::size_t line, std::string_view token)
{
  double value;
  return acceptNumber (report, line, token, parseReal (token, value), " is out of range");
}

/** \brief A whole token as a count; what names it in the messages. */
bool
parseCount (Reporter& report, std::size_t line, std::string_view token, const std::string& what, std::uint64_t& value)
{
  const bool negative = token.size () > 1 && token[0] == '-';
  const std::string_view digits = negative ? token.substr (1) : token;
  const char* end = digits.data () + digits.size ();
  const auto [stop, code] = std::from_chars (digits.data (), end, value);
  if (code == std::errc::invalid_argument || stop != end)
    return report.failAt (line, what + " " + shown (token) + " is not a non-negative integer");
  if (negative)
    return report.failAt (line, what + " " + shown (token) + " is negative");
  if (code == std::errc::result_out_of_range)
    return report.failAt (line, what + " " + shown (token) + " is too large");
  return true;
}

/** \brief Appends a vertex; every coordinate must be finite. line 0: binary data. */
bool
addVertex (Reporter& report, std::size_t line, const float (&xyz)[3], Cloud& cloud)
{
  if (!std::isfinite (xyz[0]) || !std::isfinite (xyz[1]) || !std::isfinite (xyz[2]))
    return report.failAt (line, "vertex " + std::to_string (cloud.size ()) +
                                    " has a non-finite coordinate (the library requires finite input)");
  cloud.push_back (pcl::PointXYZ (xyz[0], xyz[1], xyz[2]));
  return true;
}

/** \brief True when count items of at least item_bytes each fit in available bytes. */
bool
fits (std::uint64_t count, std::uint64_t item_bytes, std::uint64_t available)
{
  return item_bytes == 0 || count <= available / item_bytes;
}

// ---------------------------------------------------------------------------------------
// Binary scalars (PCD and PLY)

struct Scalar
{
  char kind = 'f';  // 'i' signed integer, 'u' unsigned integer, 'f' IEEE-754 real
  unsigned size = 4;
};

/** \brief The value of a scalar of the given type at p, in either byte order. */
double
decodeScalar (const unsigned char* p, Scalar type, bool big_endian)
{
  std::uint64_t bits = 0;
  for (unsigned i = 0; i < type.size; ++i)
    bits |= std::uint64_t (p[i]) << (8 * (big_endian ? type.size - 1 - i : i));
  if (type.kind == 'f') {
    if (type.size == 4) {
      const std::uint32_t narrow_bits = static_cast<std::uint32_t> (bits);
      float value;
      std::memcpy (&value, &narrow_bits, sizeof value);
      return value;
    }
    double value;
    std::memcpy (&value, &bits, sizeof value);
    return value;
  }
  if (type.kind == 'i' && type.size < 8 && ((bits >> (8 * type.size - 1)) & 1u))
    bits |= ~std::uint64_t (0) << (8 * type.size);  // sign extension
  return type.kind == 'i' ? static_cast<double> (static_cast<std::int64_t> (bits)) : static_cast<double> (bits);
}

/** \brief double to float without the undefined behaviour of converting a finite value
 * beyond float's range: such a value becomes infinite, and is refused as non-finite.
 */
float
toFloat (double value)
{
  constexpr float kInfinity = std::numeric_limits<float>::infinity ();
  if (std::isfinite (value) && std::abs (value) > std::numeric_limits<float>::max ())
    return value > 0 ? kInfinity : -kInfinity;
  return static_cast<float> (value);
}

std::uint32_t
decodeU32 (const char* p)
{
  return static_cast<std::uint32_t> (decodeScalar (reinterpret_cast<const unsigned char*> (p), {'u', 4}, false));
}

// ---------------------------------------------------------------------------------------
// PCD (point cloud data, PCL's own format: ascii, binary or binary_compressed)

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

// ---------------------------------------------------------------------------------------
// PLY (Stanford polygon format: ascii, binary_little_endian or binary_big_endian)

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

// ---------------------------------------------------------------------------------------
// OBJ and OFF (text meshes)

enum class Next
{
  kLine,
  kEnd,
  kError
};

/** \brief The tokens of the next line that has any after its '#' comment is cut; binary data
 * is an error.
 */
Next
nextTokens (Reporter& report, LineReader& lines, Tokens& tokens, const char* format)
{
  std::string_view line;
  while (lines.next (line)) {
    if (isBinary (line)) {
      report.failAt (lines.number (), std::string ("binary data; not a text ") + format + " file");
      return Next::kError;
    }
    splitTokens (withoutComment (line), tokens);
    if (!tokens.empty ())
      return Next::kLine;
  }
  return Next::kEnd;
}

/** \brief The vertex of a line whose first three tokens are its coordinates; any further
 * tokens (colours, normals, a weight) must be numbers.
 */
bool
vertexLine (Reporter& report, std::size_t line, const Tokens& tokens, std::size_t first, Cloud& cloud)
{
  if (tokens.size () < first + 3)
    return report.failAt (line,
                          "a vertex needs 3 coordinates, the line has " + std::to_string (tokens.size () - first));
  float coordinates[3] = {0.0f, 0.0f, 0.0f};
  for (int axis = 0; axis < 3; ++axis)
    if (!parseCoordinate (report, line, tokens[first + axis], coordinates[axis]))
      return false;
  for (std::size_t t = first + 3; t < tokens.size (); ++t)
    if (!checkNumber (report, line, tokens[t]))
      return false;
  return addVertex (report, line, coordinates, cloud);
}

/** \brief The 'v' lines, in order; every other statement is skipped. */
bool
readObj (Reporter& report, std::string_view bytes, Cloud& cloud)
{
  LineReader lines (bytes);
  Tokens tokens;
  Next next;
  while ((next = nextTokens (report, lines, tokens, "OBJ")) == Next::kLine)
    if (tokens[0] == "v" && !vertexLine (report, lines.number (), tokens, 1, cloud))
      return false;
  return next == Next::kEnd;
}

/** \brief OFF: "[ST][C][N]OFF", "nv nf ne" (on the same line or the next), nv vertex
 * lines, nf face lines "k i_1 ... i_k [colour]"; '#' starts a comment. Faces are always
 * checked; with triangles, they are also kept, fan-triangulated, and must then be proper
 * polygons (at least 3 distinct vertices).
 */
bool
readOffMesh (Reporter& report, std::string_view bytes, Cloud& cloud, std::vector<Eigen::Vector3i>* triangles)
{
  LineReader lines (bytes);
  Tokens tokens;
  Next next = nextTokens (report, lines, tokens, "OFF");
  if (next != Next::kLine)
    return next == Next::kError ? false : report.fail ("bad header: no OFF line");
  std::size_t at = lines.number ();
  std::string_view head = tokens[0];
  auto take = [&head] (std::string_view prefix) {
    const bool found = head.substr (0, prefix.size ()) == prefix;
    if (found)
      head.remove_prefix (prefix.size ());
    return found;
  };
  take ("ST");
  take ("C");
  take ("N");
  const bool four_dimensional = take ("4");
  const bool n_dimensional = take ("n");
  if (!take ("OFF") || head.find_first_not_of ("0123456789") != std::string_view::npos)
    return report.failAt (at, "bad header: expected OFF (or COFF, NOFF, STOFF...), found " + shown (tokens[0]));
  if (four_dimensional || n_dimensional)
    return report.failAt (at, shown (tokens[0]) + " is not a 3-D OFF file; not supported");
  if (std::find (tokens.begin (), tokens.end (), "BINARY") != tokens.end ())
    return report.failAt (at, "binary OFF is not supported; convert it to ASCII OFF");
  // Counts may follow on the header line, even glued to it ("OFF1234 ...", seen in ModelNet).
  Tokens counts (tokens.begin () + 1, tokens.end ());
  if (!head.empty ())
    counts.insert (counts.begin (), head);
  if (counts.empty ()) {
    next = nextTokens (report, lines, tokens, "OFF");
    if (next != Next::kLine)
      return next == Next::kError ? false : report.fail ("bad header: no vertex, face and edge counts");
    at = lines.number ();
    counts = tokens;
  }
  if (counts.size () != 3)
    return report.failAt (at, "bad header: expected 'vertices faces edges', found " + std::to_string (counts.size ()) +
                                  " values");
  std::uint64_t vertices, faces, edges;
  if (!parseCount (report, at, counts[0], "vertex count", vertices) ||
      !parseCount (report, at, counts[1], "face count", faces) ||
      !parseCount (report, at, counts[2], "edge count", edges))
    return false;
  // A vertex line takes at least 6 bytes ("0 0 0\n"), a face line 4 ("1 0\n"), the last line
  // end is optional.
  const std::uint64_t available = lines.remaining ();
  if (!fits (vertices, 6, available + 1) || !fits (faces, 4, available + 1) || 6 * vertices + 4 * faces > available + 1)
    return report.failAt (at, "truncated or corrupted: the header declares " + std::to_string (vertices) +
                                  " vertices and " + std::to_string (faces) + " faces, more than the " +
                                  std::to_string (available) + " bytes after it can hold");
  // Eigen::Vector3i holds int indices.
  if (triangles && vertices > static_cast<std::uint64_t> (std::numeric_limits<int>::max ()))
    return report.failAt (at, "vertex count " + std::to_string (vertices) + " is too large for a mesh");
  cloud.reserve (vertices);
  std::vector<int> polygon;
  for (std::uint64_t v = 0; v < vertices; ++v) {
    next = nextTokens (report, lines, tokens, "OFF");
    if (next != Next::kLine)
      return next == Next::kError ? false
                                  : report.fail ("truncated: the header declares " + std::to_string (vertices) +
                                                 " vertices, the file has " + std::to_string (v));
    if (!vertexLine (report, lines.number (), tokens, 0, cloud))
      return false;
  }
  for (std::uint64_t f = 0; f < faces; ++f) {
    next = nextTokens (report, lines, tokens, "OFF");
    if (next != Next::kLine)
      return next == Next::kError ? false
                                  : report.fail ("truncated: the header declares " + std::to_string (faces) +
                                                 " faces, the file has " + std::to_string (f));
    at = lines.number ();
    std::uint64_t corners, index;
    if (!parseCount (report, at, tokens[0], "face size", corners))
      return false;
    if (corners > tokens.size () - 1)
      return report.failAt (at, "a face of " + std::to_string (corners) + " vertices lists " +
                                    std::to_string (tokens.size () - 1) + " values");
    if (triangles && corners < 3)
      return report.failAt (at, "a face of " + std::to_string (corners) + " vertices is not a polygon");
    polygon.clear ();
    for (std::size_t t = 1; t < tokens.size (); ++t) {
      if (t > corners) {
        if (!checkNumber (report, at, tokens[t]))  // a face colour
          return false;
      }
      else if (!parseCount (report, at, tokens[t], "vertex index", index))
        return false;
      else if (index >= vertices)
        return report.failAt (at, "vertex index " + std::to_string (index) + " is out of range (" +
                                      std::to_string (vertices) + " vertices)");
      else if (triangles)
        polygon.push_back (static_cast<int> (index));  // vertices <= INT_MAX was checked
    }
    if (!triangles)
      continue;
    for (std::size_t a = 0; a < polygon.size (); ++a)
      for (std::size_t b = a + 1; b < polygon.size (); ++b)
        if (polygon[a] == polygon[b])
          return report.failAt (at, "degenerate face: vertex " + std::to_string (polygon[a]) + " appears twice");
    for (std::size_t corner = 2; corner < polygon.size (); ++corner)
      triangles->emplace_back (polygon[0], polygon[corner - 1], polygon[corner]);
  }
  next = nextTokens (report, lines, tokens, "OFF");
  if (next == Next::kLine)
    return report.failAt (lines.number (), "data after the declared vertices and faces");
  return next == Next::kEnd;
}

bool
readOff (Reporter& report, std::string_view bytes, Cloud& cloud)
{
  return readOffMesh (report, bytes, cloud, nullptr);
}

// ---------------------------------------------------------------------------------------
// Files

/** \brief The whole content of a regular file. O_NONBLOCK keeps a FIFO from blocking the
 * open; fstat then refuses it, as it refuses directories and devices.
 */
bool
readFile (Reporter& report, const std::string& path, std::string& bytes)
{
  const int fd = ::open (path.c_str (), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0)
    return report.fail (std::string ("cannot open: ") + std::strerror (errno));
  struct stat status;
  if (::fstat (fd, &status) != 0 || !S_ISREG (status.st_mode)) {
    ::close (fd);
    return report.fail ("not a regular file");
  }
  bytes.clear ();
  bytes.reserve (static_cast<std::size_t> (status.st_size));
  char chunk[1 << 16];
  for (;;) {
    const ssize_t size = ::read (fd, chunk, sizeof chunk);
    if (size == 0)
      break;
    if (size < 0 && errno == EINTR)
      continue;
    if (size < 0) {
      const int code = errno;
      ::close (fd);
      return report.fail (std::string ("cannot read: ") + std::strerror (code));
    }
    bytes.append (chunk, static_cast<std::size_t> (size));
  }
  ::close (fd);
  return true;
}

/** \brief readFile, refusing an empty file: none of the formats read here can be empty. */
bool
readNonEmptyFile (Reporter& report, const std::string& path, std::string& bytes)
{
  if (!readFile (report, path, bytes))
    return false;
  return !bytes.empty () || report.fail ("empty file");
}

/** \brief The extension of path with its dot, in lower case. */
std::string
lowercaseExtension (const std::string& path)
{
  std::string extension = std::filesystem::path (path).extension ().string ();
  std::transform (extension.begin (), extension.end (), extension.begin (),
                  [] (unsigned char c) { return static_cast<char> (std::tolower (c)); });
  return extension;
}

// ---------------------------------------------------------------------------------------
// Colours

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

bool
loadShape (const std::string& path, pcl::PointCloud<pcl::PointXYZ>& cloud, std::string& error)
{
  Reporter report (path, error);
  const std::string extension = lowercaseExtension (path);
  using Reader = bool (*) (Reporter&, std::string_view, Cloud&);
  const Reader read = extension == ".pcd"   ? readPcd
                      : extension == ".ply" ? readPly
                      : extension == ".obj" ? readObj
                      : extension == ".off" ? readOff
                                            : nullptr;
  if (!read)
    return report.fail ("unknown extension " + shown (extension) + " (expected .pcd, .ply, .obj or .off)");
  std::string bytes;
  if (!readNonEmptyFile (report, path, bytes))
    return false;
  Cloud points;
  if (!read (report, bytes, points))
    return false;
  if (points.empty ())
    return report.fail ("no points");
  cloud = std::move (points);
  return true;
}

bool
loadMesh (const std::string& path, pcl::PointCloud<pcl::PointXYZ>& vertices, std::vector<Eigen::Vector3i>& triangles,
          std::string& error)
{
  Reporter report (path, error);
  const std::string extension = lowercaseExtension (path);
  if (extension != ".off")
    return report.fail ("unknown extension " + shown (extension) + " for a mesh (expected .off)");
  std::string bytes;
  if (!readNonEmptyFile (report, path, bytes))
    return false;
  Cloud points;
  std::vector<Eigen::Vector3i> faces;
  if (!readOffMesh (report, bytes, points, &faces))
    return false;
  if (points.empty ())
    return report.fail ("no points");
  if (faces.empty ())
    return report.fail ("no faces");
  vertices = std::move (points);
  triangles = std::move (faces);
  return true;
}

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
        Reporter check (temp, problem);
        Cloud points;
        if (readFile (check, temp, bytes) && readPly (check, bytes, points) && points.size () == cloud.size ())
          return true;
        reason = "cannot write '" + path + "': the written file does not read back (" +
                 (problem.empty () ? std::to_string (points.size ()) + " points" : problem) + ")";
        return false;
      },
      error);
}

bool
saveIndexMap (const std::string& path, const std::vector<int>& map, std::string& error)
{
  if (map.empty ()) {
    error = "refusing to save an empty index map to '" + path + "'";
    return false;
  }
  std::string text;
  text.reserve (8 * map.size ());
  for (std::size_t i = 0; i < map.size (); ++i) {
    if (map[i] < 0) {
      error = "refusing to save '" + path + "': entry " + std::to_string (i) + " is negative";
      return false;
    }
    text += std::to_string (map[i]);
    text += '\n';
  }
  return replaceFile (
      path, [&] (int fd, const std::string&, std::string& reason) { return writeAll (fd, text, path, reason); }, error);
}

bool
loadIndexMap (const std::string& path, std::vector<int>& map, std::string& error)
{
  Reporter report (path, error);
  std::string bytes;
  if (!readNonEmptyFile (report, path, bytes))
    return false;
  LineReader lines (bytes);
  std::string_view line;
  Tokens tokens;
  std::vector<int> entries;
  while (lines.next (line)) {
    const std::size_t at = lines.number ();
    splitTokens (line, tokens);
    if (tokens.size () != 1)
      return report.failAt (at, tokens.empty ()
                                    ? "empty line"
                                    : "expected one index, found " + std::to_string (tokens.size ()) + " values");
    std::uint64_t value;
    if (!parseCount (report, at, tokens[0], "index", value))
      return false;
    if (value > static_cast<std::uint64_t> (std::numeric_limits<int>::max ()))
      return report.failAt (at, "index " + shown (tokens[0]) + " is too large");
    entries.push_back (static_cast<int> (value));
  }
  map = std::move (entries);
  return true;
}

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
