#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <stdlib.h>

namespace pcl {
namespace symmatch {
namespace test {

/** \brief A fresh directory for one test, removed with its contents when the object goes. */
class TemporaryDirectory
{
public:
  explicit TemporaryDirectory (const std::string& prefix)
  {
    std::string pattern = ::testing::TempDir () + prefix + ".XXXXXX";
    if (::mkdtemp (pattern.data ()))
      path_ = pattern;
  }

  ~TemporaryDirectory ()
  {
    std::error_code ignored;
    if (!path_.empty ())
      std::filesystem::remove_all (path_, ignored);
  }

  TemporaryDirectory (const TemporaryDirectory&) = delete;
  TemporaryDirectory&
  operator= (const TemporaryDirectory&) = delete;

  /** \brief Empty when the directory could not be made. */
  const std::string&
  path () const
  {
    return path_;
  }

  /** \brief True when an atomic writer left a temporary file (".tmp." in its name) behind. */
  bool
  hasTemporaryFiles () const
  {
    for (const auto& entry : std::filesystem::directory_iterator (path_))
      if (entry.path ().filename ().string ().find (".tmp.") != std::string::npos)
        return true;
    return false;
  }

private:
  std::string path_;
};

}  // namespace test
}  // namespace symmatch
}  // namespace pcl
