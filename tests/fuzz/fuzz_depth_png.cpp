// Fuzz target depth_png: readGrayPng (vantage/core/image.h), the depth images `vantage observe
// --depth` reads. Input: a PNG file. Beyond the contract: an image read has width × height
// values, at most 16384 pixels a side, of 8 or 16 bits.
#include "fuzz_support.h"
#include "vantage/core/image.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace vantage;
  static const auto dir = fuzz::subDir("depth_png", "png");
  fuzz::writeFile(dir / "depth.png", data, size);
  GrayImage img;
  if (!fuzz::contract("readGrayPng", [&] { img = readGrayPng(dir / "depth.png"); })) return 0;
  if (img.width < 1 || img.height < 1 || img.width > 16384 || img.height > 16384 ||
      img.values.size() != static_cast<size_t>(img.width) * static_cast<size_t>(img.height) ||
      (img.bits != 8 && img.bits != 16))
    fuzz::fail("readGrayPng: " + std::to_string(img.values.size()) + " values for " +
               std::to_string(img.width) + " x " + std::to_string(img.height) + " at " +
               std::to_string(img.bits) + " bits");
  return 0;
}
