#include "common/atomic_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace pcl {
namespace symmatch {

bool
replaceFile (const std::string& path, const std::function<bool (int, const std::string&, std::string&)>& fill,
             std::string& error)
{
  if (path.empty ()) {
    error = "empty output path";
    return false;
  }
  std::string temp = path + ".tmp.XXXXXX";
  const int fd = ::mkstemp (temp.data ());
  if (fd < 0) {
    error = "cannot create a temporary file next to '" + path + "': " + std::strerror (errno);
    return false;
  }
  // mkstemp creates the file 0600; replacing a file should not change who may read it, and
  // a new file gets the usual 0644 (as saveModel).
  struct stat existing;
  const mode_t mode =
      (::stat (path.c_str (), &existing) == 0 && S_ISREG (existing.st_mode)) ? existing.st_mode & 07777 : 0644;
  const std::string cannot_write = "cannot write '" + path + "': ";
  bool written = true;
  if (::fchmod (fd, mode) != 0) {
    error = cannot_write + std::strerror (errno);
    written = false;
  }
  written = written && fill (fd, temp, error);
  if (written && ::fsync (fd) != 0) {
    error = cannot_write + std::strerror (errno);
    written = false;
  }
  if (::close (fd) != 0 && written) {
    error = cannot_write + std::strerror (errno);
    written = false;
  }
  if (written && std::rename (temp.c_str (), path.c_str ()) != 0) {
    error = "cannot replace '" + path + "': " + std::strerror (errno);
    written = false;
  }
  if (!written) {
    ::unlink (temp.c_str ());
    return false;
  }
  // The rename survives a power loss only once the directory is synced. The new file is
  // complete and in place either way, so a failure here is not an error.
  const std::filesystem::path directory = std::filesystem::path (path).parent_path ();
  const int directory_fd = ::open (directory.empty () ? "." : directory.c_str (), O_RDONLY | O_DIRECTORY);
  if (directory_fd >= 0) {
    ::fsync (directory_fd);
    ::close (directory_fd);
  }
  return true;
}

bool
replaceFileContents (const std::string& path, const std::string& bytes, std::string& error)
{
  return replaceFile (
      path, [&] (int fd, const std::string& temp, std::string& reason) { return writeAll (fd, bytes, temp, reason); },
      error);
}

bool
writeAll (int fd, const std::string& bytes, const std::string& path, std::string& error)
{
  std::size_t done = 0;
  while (done < bytes.size ()) {
    const ssize_t size = ::write (fd, bytes.data () + done, bytes.size () - done);
    if (size < 0 && errno == EINTR)
      continue;
    if (size < 0) {
      error = "cannot write '" + path + "': " + std::strerror (errno);
      return false;
    }
    done += static_cast<std::size_t> (size);
  }
  return true;
}

}  // namespace symmatch
}  // namespace pcl
