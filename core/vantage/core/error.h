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

/// Text from an untrusted file, fit to quote in a message: control characters (an escape
/// sequence, a bell, a line break) and bytes that are not UTF-8 shown as '?', cut to `max` bytes
/// ("…" marks the cut). Valid UTF-8 (a "Küche" in a path) stays as it is.
inline std::string printable(std::string_view text, size_t max = 80) {
  std::string out;
  size_t i = 0;
  while (i < text.size() && i < max) {
    const auto u = static_cast<unsigned char>(text[i]);
    if (u < 0x80) {
      out += u >= 0x20 && u != 0x7f ? static_cast<char>(u) : '?';
      ++i;
      continue;
    }
    // The length of a UTF-8 sequence from its lead byte; its continuation bytes 10xxxxxx.
    const size_t n = (u & 0xe0) == 0xc0 ? 2 : (u & 0xf0) == 0xe0 ? 3 : (u & 0xf8) == 0xf0 ? 4 : 0;
    bool valid = n >= 2 && u >= 0xc2 && u <= 0xf4 && i + n <= text.size();
    for (size_t k = 1; valid && k < n; ++k)
      valid = (static_cast<unsigned char>(text[i + k]) & 0xc0) == 0x80;
    if (valid) {
      // Well-formed UTF-8 only (no overlong forms, surrogates or code points past U+10FFFF),
      // and no characters that control the terminal rather than show a glyph.
      const auto b1 = static_cast<unsigned char>(text[i + 1]);
      const auto b2 = n > 2 ? static_cast<unsigned char>(text[i + 2]) : 0;
      if ((u == 0xc2 && b1 < 0xa0) ||                               // C1 controls U+0080..U+009F
          (u == 0xe0 && b1 < 0xa0) ||                               // overlong 3-byte forms
          (u == 0xed && b1 >= 0xa0) ||                              // UTF-16 surrogates
          (u == 0xf0 && b1 < 0x90) ||                               // overlong 4-byte forms
          (u == 0xf4 && b1 >= 0x90) ||                              // past U+10FFFF
          (u == 0xe2 && b1 == 0x80 && b2 >= 0xa8 && b2 <= 0xae) ||  // U+2028..U+202E
          (u == 0xe2 && b1 == 0x81 && b2 >= 0xa6 && b2 <= 0xa9) ||  // U+2066..U+2069 (bidi)
          (u == 0xef && b1 == 0xbf && b2 >= 0xbe))                  // U+FFFE, U+FFFF
        valid = false;
    }
    if (valid) {
      out.append(text.substr(i, n));
      i += n;
    } else {
      out += '?';
      ++i;
    }
  }
  if (i < text.size()) out += "…";
  return out;
}

}  // namespace vantage
