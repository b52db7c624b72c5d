#pragma once
/// @file image.h
/// RGB images written as PNG (libpng), a perceptual colour map, and a tiny bitmap font: enough for
/// heatmaps with a colour bar and labelled plots, without a plotting library.

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace vantage {

struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
};

class Image {
 public:
  Image(int width, int height, Rgb fill = {255, 255, 255});
  int width() const { return w_; }
  int height() const { return h_; }
  /// Pixel (x, y), y down; out-of-range writes are ignored.
  void set(int x, int y, Rgb c);
  Rgb get(int x, int y) const { return px_[static_cast<size_t>(y) * w_ + x]; }
  void fillRect(int x0, int y0, int x1, int y1, Rgb c);  ///< [x0, x1) × [y0, y1)
  /// Copies `src` with its top left corner at (x0, y0), clipped to this image.
  void paste(const Image& src, int x0, int y0);
  void line(double x0, double y0, double x1, double y1, Rgb c, int thickness = 1);
  /// Draws text with a 5×7 font (digits, letters, . - : / % ( ) space), scale s per dot.
  void text(int x, int y, const std::string& s, Rgb c, int scale = 2);
  static int textWidth(const std::string& s, int scale = 2) {
    return static_cast<int>(s.size()) * 6 * scale;
  }
  /// @throws Error when the file cannot be written.
  void writePng(const std::filesystem::path& path) const;

 private:
  int w_, h_;
  std::vector<Rgb> px_;
};

/// Viridis-like colour for t in [0, 1].
Rgb colormap(double t);

/// Writes an 8- or 16-bit greyscale PNG (a label image). @throws Error on failure.
void writeGrayPng(const std::filesystem::path& path, int width, int height,
                  const std::vector<uint16_t>& values, bool sixteen_bit);

/// A greyscale image read back: width × height values, row-major (a depth frame in sensor units).
struct GrayImage {
  int width = 0, height = 0, bits = 0;
  std::vector<uint16_t> values;
};
/// Reads an 8- or 16-bit greyscale PNG (a depth image: TUM's, ROS's, `vantage render
/// --depth-png`), at most 16384 pixels a side, checked before anything is allocated.
/// @throws Error naming the file when it is not one.
GrayImage readGrayPng(const std::filesystem::path& path);

}  // namespace vantage
