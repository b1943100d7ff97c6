#include "common/whole_file.h"

#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

namespace pcl {
namespace symmatch {

int
openRegularFile (const std::string& path, std::string& error)
{
  const int fd = ::open (path.c_str (), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    error = std::string ("cannot open: ") + std::strerror (errno);
    return -1;
  }
  struct stat status;
  if (::fstat (fd, &status) != 0 || !S_ISREG (status.st_mode)) {
    ::close (fd);
    error = "cannot read: not a regular file";
    return -1;
  }
  return fd;
}

bool
readWholeFile (const std::string& path, std::string& bytes, std::string& error)
{
  const int fd = openRegularFile (path, error);
  if (fd < 0)
    return false;
  struct stat status;
  bytes.clear ();
  if (::fstat (fd, &status) == 0)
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
      error = std::string ("cannot read: ") + std::strerror (code);
      return false;
    }
    bytes.append (chunk, static_cast<std::size_t> (size));
  }
  ::close (fd);
  return true;
}

MappedFile::~MappedFile ()
{
  close ();
}

void
MappedFile::close ()
{
  if (mapping_)
    ::munmap (mapping_, size_);
  mapping_ = nullptr;
  data_ = nullptr;
  size_ = 0;
}

bool
MappedFile::open (const std::string& path, std::string& error)
{
  close ();
  const int fd = openRegularFile (path, error);
  if (fd < 0)
    return false;
  struct stat status;
  if (::fstat (fd, &status) != 0) {
    const int code = errno;
    ::close (fd);
    error = std::string ("cannot read: ") + std::strerror (code);
    return false;
  }
  static const char empty = 0;
  if (status.st_size == 0) {
    ::close (fd);
    data_ = &empty;
    return true;
  }
  const std::size_t size = static_cast<std::size_t> (status.st_size);
  // Populated at once: the pages are read now, not fault by fault.
  void* mapping = ::mmap (nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
  const int code = errno;
  ::close (fd);
  if (mapping == MAP_FAILED) {
    error = std::string ("cannot read: ") + std::strerror (code);
    return false;
  }
  mapping_ = mapping;
  data_ = static_cast<const char*> (mapping);
  size_ = size;
  return true;
}

}  // namespace symmatch
}  // namespace pcl
