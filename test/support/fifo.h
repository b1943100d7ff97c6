#pragma once

#include <chrono>
#include <functional>
#include <future>
#include <string>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace pcl {
namespace symmatch {
namespace test {

/** \brief Makes a FIFO at path (in a temporary directory); false when it cannot. */
inline bool
makeFifo (const std::string& path)
{
  return ::mkfifo (path.c_str (), 0600) == 0;
}

/** \brief True when call returns within a few seconds while nobody writes to the FIFO at
 * fifo_path. A call blocked on the FIFO is released by opening and closing it for writing
 * (its reader then sees an empty file), so that a failing test ends instead of hanging.
 */
inline bool
returnsWithoutAWriter (const std::string& fifo_path, const std::function<void ()>& call)
{
  std::future<void> done = std::async (std::launch::async, call);
  if (done.wait_for (std::chrono::seconds (5)) == std::future_status::ready)
    return true;
  while (done.wait_for (std::chrono::milliseconds (10)) != std::future_status::ready) {
    const int fd = ::open (fifo_path.c_str (), O_WRONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd >= 0)
      ::close (fd);
  }
  return false;
}

}  // namespace test
}  // namespace symmatch
}  // namespace pcl
