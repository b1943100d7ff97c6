#pragma once

#include <cstddef>
#include <string>

namespace pcl {
namespace symmatch {

/** \brief Opens path for reading if it is a regular file, without blocking: O_NONBLOCK keeps
 * a FIFO from waiting for a writer at the open, and fstat then refuses it, as it refuses
 * directories and devices. Returns the descriptor (close it), or -1 with error set to a
 * reason that does not name the path: "cannot open: <system reason>" or "cannot read: not
 * a regular file".
 */
int
openRegularFile (const std::string& path, std::string& error);

/** \brief The whole content of the regular file at path in bytes (empty for an empty file).
 * Refuses what openRegularFile refuses, at once. Returns false with error set to a reason
 * that does not name the path (callers prefix it): openRegularFile's, or "cannot read:
 * <system reason>"; bytes is then unspecified.
 */
bool
readWholeFile (const std::string& path, std::string& bytes, std::string& error);

/** \brief A regular file's bytes, mapped read-only for the object's lifetime. A large file
 * then costs neither a copy nor the first touch of the fresh memory a copy needs (about 2 ms
 * per MB on some virtual machines: most of what reading a model took). The file must not be
 * truncated while it is mapped; the library's own writers replace files whole.
 */
class MappedFile
{
public:
  MappedFile () = default;
  ~MappedFile ();
  MappedFile (const MappedFile&) = delete;
  MappedFile&
  operator= (const MappedFile&) = delete;

  /** \brief Maps the file at path, refusing what openRegularFile refuses; an empty file maps
   * to no bytes. Returns false with error set as readWholeFile sets it.
   */
  bool
  open (const std::string& path, std::string& error);

  const char*
  data () const
  {
    return data_;
  }
  std::size_t
  size () const
  {
    return size_;
  }

private:
  void
  close ();

  const char* data_ = nullptr;
  std::size_t size_ = 0;
  void* mapping_ = nullptr;
};

}  // namespace symmatch
}  // namespace pcl
