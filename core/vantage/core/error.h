#pragma once
/// @file error.h
/// The one error policy of vantage. Library code reports bad input and I/O failures by throwing
/// vantage::Error whose message names the offending file or value and says how to fix it; it never
/// prints or exits. Expected non-results (a ray that hits nothing) are typed values, not
/// exceptions.
///
/// A fix that needs another option setting names the option by its field name in the options
/// struct (`device_memory_mb`, `viewpoint_stride_m`, `overwrite`), never by a command-line flag,
/// and lists it in options(): each front end (the command line, Python, ROS) shows it in its own
/// spelling. The command line turns an Error into one line on stderr and exit code 1.

#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace vantage {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message, std::vector<std::string> options = {})
      : std::runtime_error(message), options_(std::move(options)) {}
  /// Option field names that the message's fix refers to, as they appear in what().
  const std::vector<std::string>& options() const { return options_; }

 private:
  std::vector<std::string> options_;
};

/// Text from an untrusted file, fit to quote in a message: control and non-ASCII bytes shown as
/// '?', cut to `max` characters ("…" marks the cut). Never echo a file's bytes back as they are.
inline std::string printable(std::string_view text, size_t max = 80) {
  std::string out;
  for (const char c : text.substr(0, max)) {
    const auto u = static_cast<unsigned char>(c);
    out += u >= 0x20 && u < 0x7f ? c : '?';
  }
  if (text.size() > max) out += "…";
  return out;
}

}  // namespace vantage
