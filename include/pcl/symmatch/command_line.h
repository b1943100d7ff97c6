#pragma once

#include <string>
#include <vector>

namespace pcl {
namespace symmatch {

/** \brief Checks a command line in pcl::console style (options as "-name value", switches as
 * "-name") against the options and switches a program knows, and collects the other
 * arguments. Returns false with a one-line reason for an unknown option or a missing value.
 * Values are then read with pcl::console::parse_argument.
 */
bool
checkCommandLine (int argc, const char* const* argv, const std::vector<std::string>& options,
                  const std::vector<std::string>& switches, std::vector<std::string>& positional, std::string& error);

}  // namespace symmatch
}  // namespace pcl
