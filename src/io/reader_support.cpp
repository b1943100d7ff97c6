#include "io/reader_support.h"

#include "common/byte_stream.h"
#include "common/whole_file.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>

namespace pcl {
namespace symmatch {
namespace detail {

namespace {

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

}  // namespace

std::string
shown (std::string_view token)
{
  return "'" + printableText (token, 32) + "'";
}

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

bool
parseCoordinate (Reporter& report, std::size_t line, std::string_view token, float& value)
{
  return acceptNumber (report, line, token, parseFloat (token, value), " is beyond the range of float (not finite)");
}

bool
checkNumber (Reporter& report, std::size_t line, std::string_view token)
{
  double value;
  return acceptNumber (report, line, token, parseReal (token, value), " is out of range");
}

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

bool
addVertex (Reporter& report, std::size_t line, const float (&xyz)[3], Cloud& cloud)
{
  if (!std::isfinite (xyz[0]) || !std::isfinite (xyz[1]) || !std::isfinite (xyz[2]))
    return report.failAt (line, "vertex " + std::to_string (cloud.size ()) +
                                    " has a non-finite coordinate (the library requires finite input)");
  cloud.push_back (pcl::PointXYZ (xyz[0], xyz[1], xyz[2]));
  return true;
}

bool
fits (std::uint64_t count, std::uint64_t item_bytes, std::uint64_t available)
{
  return item_bytes == 0 || count <= available / item_bytes;
}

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

bool
readFile (Reporter& report, const std::string& path, std::string& bytes)
{
  std::string reason;
  return readWholeFile (path, bytes, reason) || report.fail (reason);
}

bool
readNonEmptyFile (Reporter& report, const std::string& path, std::string& bytes)
{
  if (!readFile (report, path, bytes))
    return false;
  return !bytes.empty () || report.fail ("empty file");
}

}  // namespace detail
}  // namespace symmatch
}  // namespace pcl
