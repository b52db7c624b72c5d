// Image (core/image.h): pasting with clipping, and PNG files that libpng reads back pixel for
// pixel.
#include <gtest/gtest.h>
#include <png.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <vector>

#include "vantage/core/image.h"

namespace vantage {
namespace {

bool same(Rgb a, Rgb b) { return a.r == b.r && a.g == b.g && a.b == b.b; }

/// The file's size, colour type, bit depth and rows, as libpng reads them.
struct Png {
  int width = 0, height = 0, color_type = -1, bit_depth = 0;
  std::vector<std::vector<uint8_t>> rows;
};
Png readPng(const std::filesystem::path& path) {
  Png out;
  FILE* fp = std::fopen(path.c_str(), "rb");
  if (!fp) return out;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(fp);
    return Png{};
  }
  png_init_io(png, fp);
  png_read_info(png, info);
  out.width = static_cast<int>(png_get_image_width(png, info));
  out.height = static_cast<int>(png_get_image_height(png, info));
  out.color_type = png_get_color_type(png, info);
  out.bit_depth = png_get_bit_depth(png, info);
  out.rows.assign(out.height, std::vector<uint8_t>(png_get_rowbytes(png, info)));
  for (auto& r : out.rows) png_read_row(png, r.data(), nullptr);
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  std::fclose(fp);
  return out;
}

/// p's size, colour type and bit depth are these.
void expectHeader(const Png& p, int width, int height, int color_type, int bit_depth) {
  ASSERT_EQ(p.width, width);
  ASSERT_EQ(p.height, height);
  EXPECT_EQ(p.color_type, color_type);
  EXPECT_EQ(p.bit_depth, bit_depth);
}

Image pattern(int w, int h) {
  Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      img.set(x, y, {static_cast<uint8_t>(10 * x + 1), static_cast<uint8_t>(20 * y + 2), 7});
  return img;
}

TEST(Image, PasteCopiesTheOverlapAndLeavesTheRest) {
  const Image src = pattern(3, 3);
  const Rgb white{255, 255, 255};
  for (const auto& [x0, y0] : std::vector<std::pair<int, int>>{
           {0, 0}, {3, -1}, {-2, 2}, {1, 1}, {5, 0}, {0, -3}, {-1, -1}}) {
    Image img(5, 4);
    img.paste(src, x0, y0);
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 5; ++x) {
        const int u = x - x0, v = y - y0;
        const bool inside = u >= 0 && v >= 0 && u < 3 && v < 3;
        EXPECT_TRUE(same(img.get(x, y), inside ? src.get(u, v) : white))
            << "paste at (" << x0 << ", " << y0 << "), pixel (" << x << ", " << y << ")";
      }
  }
}

TEST(Image, PngHoldsEveryPixel) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("vantage_image_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const Image img = pattern(13, 9);
  img.writePng(dir / "rgb.png");
  const Png p = readPng(dir / "rgb.png");
  expectHeader(p, 13, 9, PNG_COLOR_TYPE_RGB, 8);
  ASSERT_FALSE(HasFatalFailure());
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 13; ++x) {
      const Rgb c = img.get(x, y);
      EXPECT_EQ(p.rows[y][3 * x], c.r);
      EXPECT_EQ(p.rows[y][3 * x + 1], c.g);
      EXPECT_EQ(p.rows[y][3 * x + 2], c.b);
    }
  // 16-bit grey, big-endian in the file.
  std::vector<uint16_t> values(6 * 4);
  for (size_t i = 0; i < values.size(); ++i) values[i] = static_cast<uint16_t>(i * 2731);
  writeGrayPng(dir / "grey.png", 6, 4, values, true);
  const Png g = readPng(dir / "grey.png");
  expectHeader(g, 6, 4, PNG_COLOR_TYPE_GRAY, 16);
  ASSERT_FALSE(HasFatalFailure());
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 6; ++x)
      EXPECT_EQ(g.rows[y][2 * x] << 8 | g.rows[y][2 * x + 1], values[y * 6 + x]);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vantage
