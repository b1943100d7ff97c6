#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

namespace pcl {
namespace symmatch {

/** \brief Text read from a file as it may appear in a one-line message: bytes outside
 * printable ASCII become '?', and text longer than max_length is cut and ends in "...".
 */
inline std::string
printableText (std::string_view text, std::size_t max_length = std::string::npos)
{
  std::string shown;
  for (std::size_t i = 0; i < text.size () && i < max_length; ++i) {
    const unsigned char c = static_cast<unsigned char> (text[i]);
    shown += (c >= 0x20 && c < 0x7f) ? static_cast<char> (c) : '?';
  }
  return text.size () > max_length ? shown + "..." : shown;
}

/** \brief Appends little-endian fields whatever the host byte order: the encoding of the
 * project's binary files (models, training checkpoints).
 */
class ByteWriter
{
public:
  explicit ByteWriter (std::size_t capacity = 0) { bytes_.reserve (capacity); }

  void
  raw (const char* data, std::size_t size)
  {
    bytes_.append (data, size);
  }

  void
  u32 (std::uint32_t value)
  {
    for (int i = 0; i < 4; ++i)
      bytes_.push_back (static_cast<char> ((value >> (8 * i)) & 0xFFu));
  }

  void
  u64 (std::uint64_t value)
  {
    for (int i = 0; i < 8; ++i)
      bytes_.push_back (static_cast<char> ((value >> (8 * i)) & 0xFFu));
  }

  void
  f32 (float value)
  {
    std::uint32_t bits;
    std::memcpy (&bits, &value, sizeof bits);
    u32 (bits);
  }

  void
  f64 (double value)
  {
    std::uint64_t bits;
    std::memcpy (&bits, &value, sizeof bits);
    u64 (bits);
  }

  /** \brief A length (u64), then the bytes. */
  void
  string (const std::string& text)
  {
    u64 (text.size ());
    raw (text.data (), text.size ());
  }

  /** \brief A count (u64), then the values. */
  void
  floats (const std::vector<float>& values)
  {
    u64 (values.size ());
    for (float value : values)
      f32 (value);
  }

  void
  patchU32 (std::size_t offset, std::uint32_t value)
  {
    for (int i = 0; i < 4; ++i)
      bytes_[offset + i] = static_cast<char> ((value >> (8 * i)) & 0xFFu);
  }

  std::string&
  bytes ()
  {
    return bytes_;
  }

private:
  std::string bytes_;
};

/** \brief Bounds-checked little-endian reads of what ByteWriter wrote; a read past the end
 * fails and names the field in the error.
 */
class ByteReader
{
public:
  ByteReader (const std::string& bytes, std::string& error) : ByteReader (bytes.data (), bytes.size (), error) {}
  ByteReader (const char* data, std::size_t size, std::string& error) : data_ (data), size_ (size), error_ (error) {}

  static std::uint32_t
  decodeU32 (const char* p)
  {
    std::uint32_t value = 0;
    for (int i = 0; i < 4; ++i)
      value |= std::uint32_t (static_cast<unsigned char> (p[i])) << (8 * i);
    return value;
  }

  static std::uint64_t
  decodeU64 (const char* p)
  {
    std::uint64_t value = 0;
    for (int i = 0; i < 8; ++i)
      value |= std::uint64_t (static_cast<unsigned char> (p[i])) << (8 * i);
    return value;
  }

  static float
  decodeF32 (const char* p)
  {
    const std::uint32_t bits = decodeU32 (p);
    float value;
    std::memcpy (&value, &bits, sizeof value);
    return value;
  }

  std::size_t
  position () const
  {
    return position_;
  }

  std::size_t
  remaining () const
  {
    return size_ - position_;
  }

  bool
  skip (std::size_t size, const char* what)
  {
    if (remaining () < size)
      return truncated (what);
    position_ += size;
    return true;
  }

  bool
  u32 (std::uint32_t& value, const char* what)
  {
    if (!skip (4, what))
      return false;
    value = decodeU32 (data_ + position_ - 4);
    return true;
  }

  bool
  u64 (std::uint64_t& value, const char* what)
  {
    if (!skip (8, what))
      return false;
    value = decodeU64 (data_ + position_ - 8);
    return true;
  }

  bool
  f64 (double& value, const char* what)
  {
    std::uint64_t bits;
    if (!u64 (bits, what))
      return false;
    std::memcpy (&value, &bits, sizeof value);
    return true;
  }

  bool
  string (std::string& text, const char* what)
  {
    std::uint64_t size;
    if (!u64 (size, what) || !skip (size, what))
      return false;
    text.assign (data_ + position_ - size, size);
    return true;
  }

  bool
  floats (std::vector<float>& values, const char* what)
  {
    std::uint64_t count;
    if (!u64 (count, what))
      return false;
    // Checked before allocating: a corrupted count must not reserve memory it does not describe.
    if (count > remaining () / 4)
      return truncated (what);
    values.resize (count);
    for (float& value : values) {
      value = decodeF32 (data_ + position_);
      position_ += 4;
    }
    return true;
  }

private:
  bool
  truncated (const char* what)
  {
    error_ = std::string ("truncated (the file ends inside the ") + what + ")";
    return false;
  }

  const char* data_;
  std::size_t size_;
  std::string& error_;
  std::size_t position_ = 0;
};

}  // namespace symmatch
}  // namespace pcl
