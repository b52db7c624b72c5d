#pragma once
/// @file error.h
/// The one error policy of vantage. Library code reports bad input and I/O failures by throwing
/// vantage::Error whose message names the offending file or value and says how to fix it; it never
/// prints or exits. The command line turns an Error into one line on stderr and exit code 1.
/// Expected non-results (a ray that hits nothing) are typed values, not exceptions.

#include <stdexcept>
#include <string>

namespace vantage {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace vantage
