#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

// What the shape and index map readers share: the one-line error, the lines and tokens of
// text, numbers and counts checked as they are parsed, and the binary scalars of PCD and PLY.
namespace pcl {
namespace symmatch {
namespace detail {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using Tokens = std::vector<std::string_view>;

inline constexpr char kAxes[] = "xyz";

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
shown (std::string_view token);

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
isBinary (std::string_view line);

void
splitTokens (std::string_view line, Tokens& tokens);

std::string_view
withoutComment (std::string_view line);

/** \brief A whole token as a coordinate: a float, locale-independently; a leading '+' is
 * accepted, a value too small for float rounds to 0 or a subnormal.
 */
bool
parseCoordinate (Reporter& report, std::size_t line, std::string_view token, float& value);

/** \brief A value that is read but not kept must still be a number (NaN allowed). */
bool
checkNumber (Reporter& report, std::size_t line, std::string_view token);

/** \brief A whole token as a count; what names it in the messages. */
bool
parseCount (Reporter& report, std::size_t line, std::string_view token, const std::string& what, std::uint64_t& value);

/** \brief Appends a vertex; every coordinate must be finite. line 0: binary data. */
bool
addVertex (Reporter& report, std::size_t line, const float (&xyz)[3], Cloud& cloud);

/** \brief True when count items of at least item_bytes each fit in available bytes. */
bool
fits (std::uint64_t count, std::uint64_t item_bytes, std::uint64_t available);

/** \brief A binary scalar of PCD and PLY. */
struct Scalar
{
  char kind = 'f';  // 'i' signed integer, 'u' unsigned integer, 'f' IEEE-754 real
  unsigned size = 4;
};

/** \brief The value of a scalar of the given type at p, in either byte order. */
double
decodeScalar (const unsigned char* p, Scalar type, bool big_endian);

/** \brief double to float without the undefined behaviour of converting a finite value
 * beyond float's range: such a value becomes infinite, and is refused as non-finite.
 */
float
toFloat (double value);

std::uint32_t
decodeU32 (const char* p);

/** \brief The whole content of the regular file at path (common/whole_file.h). */
bool
readFile (Reporter& report, const std::string& path, std::string& bytes);

/** \brief readFile, refusing an empty file: none of the formats read here can be empty. */
bool
readNonEmptyFile (Reporter& report, const std::string& path, std::string& bytes);

}  // namespace detail
}  // namespace symmatch
}  // namespace pcl
