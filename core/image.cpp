#include "vantage/core/image.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "vantage/core/error.h"

namespace vantage {

Image::Image(int width, int height, Rgb fill)
    : w_(width), h_(height), px_(static_cast<size_t>(width) * height, fill) {}

void Image::set(int x, int y, Rgb c) {
  if (x >= 0 && y >= 0 && x < w_ && y < h_) px_[static_cast<size_t>(y) * w_ + x] = c;
}

void Image::fillRect(int x0, int y0, int x1, int y1, Rgb c) {
  for (int y = std::max(0, y0); y < std::min(h_, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(w_, x1); ++x)
      px_[static_cast<size_t>(y) * w_ + x] = c;
}

void Image::line(double x0, double y0, double x1, double y1, Rgb c, int thickness) {
  const double len = std::max(std::abs(x1 - x0), std::abs(y1 - y0));
  const int n = std::max(1, static_cast<int>(std::ceil(len)));
  for (int s = 0; s <= n; ++s) {
    const double x = x0 + (x1 - x0) * s / n, y = y0 + (y1 - y0) * s / n;
    const int h = thickness / 2;
    fillRect(static_cast<int>(std::lround(x)) - h, static_cast<int>(std::lround(y)) - h,
             static_cast<int>(std::lround(x)) - h + thickness,
             static_cast<int>(std::lround(y)) - h + thickness, c);
  }
}

namespace {
// 5×7 glyphs, one byte per row (low 5 bits, MSB left).
const std::map<char, std::array<uint8_t, 7>>& font() {
  static const std::map<char, std::array<uint8_t, 7>> f = {
      {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}},
      {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
      {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}},
      {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
      {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}},
      {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
      {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}},
      {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
      {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}},
      {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
      {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}},
      {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}},
      {':', {0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x0C, 0x00}},
      {'/', {0x01, 0x01, 0x02, 0x04, 0x08, 0x10, 0x10}},
      {'%', {0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03}},
      {'(', {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02}},
      {')', {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08}},
      {' ', {0, 0, 0, 0, 0, 0, 0}},
      {'=', {0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00}},
      {'_', {0, 0, 0, 0, 0, 0, 0x1F}},
      {'A', {0x0E, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
      {'B', {0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E}},
      {'C', {0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E}},
      {'D', {0x1C, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1C}},
      {'E', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F}},
      {'F', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10}},
      {'G', {0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F}},
      {'H', {0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
      {'I', {0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}},
      {'J', {0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C}},
      {'K', {0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11}},
      {'L', {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F}},
      {'M', {0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11}},
      {'N', {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11}},
      {'O', {0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}},
      {'P', {0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10}},
      {'Q', {0x0E, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0D}},
      {'R', {0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11}},
      {'S', {0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E}},
      {'T', {0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
      {'U', {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}},
      {'V', {0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04}},
      {'W', {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A}},
      {'X', {0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11}},
      {'Y', {0x11, 0x11, 0x11, 0x0A, 0x04, 0x04, 0x04}},
      {'Z', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1F}},
  };
  return f;
}
}  // namespace

void Image::text(int x, int y, const std::string& s, Rgb c, int scale) {
  int cx = x;
  for (char ch : s) {
    const char up = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    auto it = font().find(up);
    if (it != font().end())
      for (int row = 0; row < 7; ++row)
        for (int col = 0; col < 5; ++col)
          if (it->second[row] & (0x10 >> col))
            fillRect(cx + col * scale, y + row * scale, cx + (col + 1) * scale,
                     y + (row + 1) * scale, c);
    cx += 6 * scale;
  }
}

Rgb colormap(double t) {
  // Viridis control points (matplotlib), linearly interpolated.
  static const double stops[9][3] = {{68, 1, 84},    {71, 44, 122},  {59, 81, 139},
                                     {44, 113, 142}, {33, 144, 141}, {39, 173, 129},
                                     {92, 200, 99},  {170, 220, 50}, {253, 231, 37}};
  if (!std::isfinite(t)) t = 0;
  t = std::clamp(t, 0.0, 1.0) * 8;
  const int i = std::min(7, static_cast<int>(t));
  const double f = t - i;
  auto mix = [&](int c) {
    return static_cast<uint8_t>(std::lround(stops[i][c] * (1 - f) + stops[i + 1][c] * f));
  };
  return {mix(0), mix(1), mix(2)};
}

namespace {
// libpng's own handlers print to stderr (and its error handler then aborts the write by
// longjmp): ours keep the message for the one-line error and stay silent.
void pngError(png_structp png, png_const_charp message) {
  if (auto* m = static_cast<std::string*>(png_get_error_ptr(png))) *m = message ? message : "";
  png_longjmp(png, 1);
}
void pngWarning(png_structp, png_const_charp) {}

/// row(y): the bytes of row y, as PNG lays them out. `filter`: libpng's row filters to choose
/// from (PNG_ALL_FILTERS: its default, adaptive).
template <typename Row>
void writePngRows(const std::filesystem::path& path, int width, int height, int color_type,
                  int bit_depth, const Row& row, int filter = PNG_ALL_FILTERS) {
  FILE* fp = std::fopen(path.c_str(), "wb");
  if (!fp) throw Error(path.string() + ": cannot be created");
  std::string why;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &why, pngError, pngWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(fp);
    throw Error(path.string() + ": PNG write failed" +
                (why.empty() ? std::string() : " (" + printable(why, 60) + ")") +
                "; is the disk full or the folder read-only?");
  }
  png_init_io(png, fp);
  // zlib's fastest level: these are pictures and frames written alongside bigger outputs (a
  // bundle's heatmaps took 0.22 s at the default level 6, a fifth of writing the small house's
  // bundle); the files come out somewhat larger, the pixels the same.
  png_set_compression_level(png, 1);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, filter);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height),
               bit_depth, color_type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < height; ++y) png_write_row(png, row(y));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fclose(fp) != 0) throw Error(path.string() + ": write failed");
}
}  // namespace

void Image::writePng(const std::filesystem::path& path) const {
  static_assert(sizeof(Rgb) == 3, "PNG rows are the pixels as they lie");
  // The Up filter alone: pictures of flat areas (maps, heatmaps) compress about as well with it
  // (a bundle's heatmaps 10% larger) and are written a third faster than with libpng's adaptive
  // choice among all five filters, row by row.
  writePngRows(
      path, w_, h_, PNG_COLOR_TYPE_RGB, 8,
      [this](int y) { return &px_[static_cast<size_t>(y) * w_].r; }, PNG_FILTER_UP);
}

void Image::paste(const Image& src, int x0, int y0) {
  const int xa = std::max(0, x0), xb = std::min(w_, x0 + src.w_);
  if (xa >= xb) return;
  for (int y = std::max(0, y0); y < std::min(h_, y0 + src.h_); ++y)
    std::copy_n(&src.px_[static_cast<size_t>(y - y0) * src.w_ + (xa - x0)], xb - xa,
                &px_[static_cast<size_t>(y) * w_ + xa]);
}

void writeGrayPng(const std::filesystem::path& path, int width, int height,
                  const std::vector<uint16_t>& values, bool sixteen_bit) {
  std::vector<std::vector<uint8_t>> rows(
      height, std::vector<uint8_t>(static_cast<size_t>(width) * (sixteen_bit ? 2 : 1)));
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const uint16_t v = values[static_cast<size_t>(y) * width + x];
      if (sixteen_bit) {
        rows[y][2 * x] = static_cast<uint8_t>(v >> 8);  // PNG is big-endian
        rows[y][2 * x + 1] = static_cast<uint8_t>(v & 0xff);
      } else {
        rows[y][x] = static_cast<uint8_t>(std::min<uint16_t>(v, 255));
      }
    }
  writePngRows(path, width, height, PNG_COLOR_TYPE_GRAY, sixteen_bit ? 16 : 8,
               [&rows](int y) { return rows[y].data(); });
}

GrayImage readGrayPng(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw Error(path.string() + ": no such PNG file (or not a regular file)");
  FILE* fp = std::fopen(path.c_str(), "rb");
  if (!fp) throw Error(path.string() + ": cannot be opened");
  unsigned char magic[8] = {0};
  if (std::fread(magic, 1, 8, fp) != 8 || png_sig_cmp(magic, 0, 8) != 0) {
    std::fclose(fp);
    throw Error(path.string() + ": not a PNG image");
  }
  std::string why;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &why, pngError, pngWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  GrayImage img;
  std::vector<png_bytep> rows;
  std::vector<uint8_t> bytes;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(fp);
    throw Error(path.string() + ": not a readable PNG image" +
                (why.empty() ? std::string() : " (" + printable(why, 60) + ")"));
  }
  png_init_io(png, fp);
  png_set_sig_bytes(png, 8);
  // libpng refuses larger images before allocating (a 16384 × 16384 frame is 512 MB of depth).
  png_set_user_limits(png, 16384, 16384);
  png_read_info(png, info);
  const png_uint_32 w = png_get_image_width(png, info), h = png_get_image_height(png, info);
  const int depth = png_get_bit_depth(png, info), type = png_get_color_type(png, info);
  if (type != PNG_COLOR_TYPE_GRAY || (depth != 8 && depth != 16) ||
      png_get_interlace_type(png, info) != PNG_INTERLACE_NONE) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(fp);
    throw Error(path.string() + ": a " + std::to_string(depth) + "-bit PNG of colour type " +
                std::to_string(type) +
                "; a depth image is one greyscale channel of 8 or 16 bits, not interlaced");
  }
  if (depth == 16) png_set_swap(png);  // PNG is big-endian; the values are read as they lie
  png_read_update_info(png, info);
  img.width = static_cast<int>(w);
  img.height = static_cast<int>(h);
  img.bits = depth;
  const size_t row_bytes = static_cast<size_t>(w) * (depth == 16 ? 2 : 1);
  bytes.resize(row_bytes * h);
  rows.resize(h);
  for (png_uint_32 y = 0; y < h; ++y) rows[y] = bytes.data() + y * row_bytes;
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  std::fclose(fp);
  img.values.resize(static_cast<size_t>(w) * h);
  for (size_t i = 0; i < img.values.size(); ++i)
    img.values[i] =
        depth == 16 ? static_cast<uint16_t>(bytes[2 * i] | (bytes[2 * i + 1] << 8)) : bytes[i];
  return img;
}

}  // namespace vantage
