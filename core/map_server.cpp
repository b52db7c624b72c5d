#include "vantage/core/map_server.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <limits>
#include <sstream>

#include "vantage/core/error.h"
#include "vantage/core/file_check.h"

namespace vantage {

namespace fs = std::filesystem;

namespace {

// Reads a binary (P5) or ASCII (P2) PGM with maxval ≤ 255; returns image rows top to bottom.
// The declared size is checked against the file's length before the pixels are allocated: a
// P5 body holds one byte a pixel, a P2 body at least a digit and a separator a pixel.
std::vector<uint8_t> readPgm(const fs::path& path, int* width, int* height) {
  const uint64_t file_bytes = regularFileSize(path, "map image");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": cannot open the map image");
  char magic[2] = {0, 0};
  in.read(magic, 2);
  const bool p5 = in.gcount() == 2 && magic[0] == 'P' && magic[1] == '5';
  const bool p2 = in.gcount() == 2 && magic[0] == 'P' && magic[1] == '2';
  // Only the two bytes that decide it are looked at; nothing of another file is echoed.
  if (!p5 && !p2) throw Error(path.string() + ": not a PGM image (it must begin with P5 or P2)");
  auto next_int = [&](const char* what) {
    while (true) {
      in >> std::ws;
      if (in.peek() == '#') {
        std::string comment;
        std::getline(in, comment);
        continue;
      }
      long long v = -1;
      if (!(in >> v)) throw Error(path.string() + ": truncated PGM header (no " + what + ")");
      if (v < 0 || v > std::numeric_limits<int>::max())
        throw Error(path.string() + ": PGM " + what + " " + std::to_string(v) + " is out of range");
      return static_cast<int>(v);
    }
  };
  *width = next_int("width");
  *height = next_int("height");
  const int maxval = next_int("maxval");
  if (*width <= 0 || *height <= 0 || maxval <= 0 || maxval > 255)
    throw Error(path.string() + ": unsupported PGM (size " + std::to_string(*width) + "x" +
                std::to_string(*height) + ", maxval " + std::to_string(maxval) +
                "; vantage reads 8-bit PGMs)");
  const uint64_t pixels = static_cast<uint64_t>(*width) * static_cast<uint64_t>(*height);
  if (p5) in.get();  // the single whitespace after maxval
  const auto header = static_cast<uint64_t>(std::max<std::streamoff>(0, in.tellg()));
  const uint64_t body = file_bytes > header ? file_bytes - header : 0;
  const uint64_t needed = p5 ? pixels : 2 * pixels;  // P2: a separator before each pixel
  if (body < needed)
    throw Error(path.string() + ": PGM declares " + std::to_string(*width) + " x " +
                std::to_string(*height) + " pixels but holds " + std::to_string(body) +
                " bytes after its header (a truncated or damaged image)");
  std::vector<uint8_t> px(pixels);
  if (p5) {
    in.read(reinterpret_cast<char*>(px.data()), static_cast<std::streamsize>(px.size()));
    if (in.gcount() != static_cast<std::streamsize>(px.size()))
      throw Error(path.string() + ": truncated PGM data");
  } else {
    for (auto& p : px) {
      const int v = next_int("pixel");
      if (v > maxval)
        throw Error(path.string() + ": PGM pixel " + std::to_string(v) + " above maxval " +
                    std::to_string(maxval));
      p = static_cast<uint8_t>(v);
    }
  }
  if (maxval != 255)
    for (auto& p : px) p = static_cast<uint8_t>(std::min(255, p * 255 / maxval));
  return px;
}

}  // namespace

OccupancyGrid2D readMapServerYaml(const fs::path& yaml_path, const std::string& required_image) {
  YAML::Node y;
  const std::string text = readSmallFile(yaml_path, 1 << 20, "map YAML");
  try {
    y = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(yaml_path.string() + ": invalid YAML: " + e.what());
  }
  OccupancyGrid2D g;
  double occ_th = 0.65, free_th = 0.196;
  int negate = 0;
  fs::path image;
  try {
    image = y["image"].as<std::string>();
    g.resolution_m = y["resolution"].as<double>();
    const auto origin = y["origin"].as<std::vector<double>>();
    if (origin.size() != 3) throw Error("origin must be [x, y, yaw]");
    g.origin_x_m = origin[0];
    g.origin_y_m = origin[1];
    g.origin_yaw_rad = origin[2];
    if (y["negate"]) negate = y["negate"].as<int>();
    if (y["occupied_thresh"]) occ_th = y["occupied_thresh"].as<double>();
    if (y["free_thresh"]) free_th = y["free_thresh"].as<double>();
  } catch (const YAML::Exception& e) {
    throw Error(yaml_path.string() +
                ": not a map_server YAML (needs image, resolution, origin): " + e.what());
  }
  if (!required_image.empty()) {
    if (image.string() != required_image)
      throw Error(yaml_path.string() + ": its image must be " + required_image +
                  " beside it, not '" + printable(image.string()) +
                  "' (a bundle reads no file outside itself)");
  }
  if (image.is_relative()) image = yaml_path.parent_path() / image;
  std::vector<uint8_t> px = readPgm(image, &g.width, &g.height);
  g.cells.resize(px.size());
  for (int row = 0; row < g.height; ++row)
    for (int col = 0; col < g.width; ++col) {
      const uint8_t v = px[static_cast<size_t>(row) * g.width + col];
      const double p = negate ? v / 255.0 : (255.0 - v) / 255.0;
      OccupancyGrid2D::Cell c = OccupancyGrid2D::Cell::kUnknown;
      if (p > occ_th)
        c = OccupancyGrid2D::Cell::kOccupied;
      else if (p < free_th)
        c = OccupancyGrid2D::Cell::kFree;
      g.cells[static_cast<size_t>(g.height - 1 - row) * g.width + col] = c;
    }
  return g;
}

void writeMapServerPair(const fs::path& yaml_path, const std::string& image_name, int width,
                        int height, const std::vector<uint8_t>& pixels, double resolution_m,
                        double origin_x_m, double origin_y_m) {
  const fs::path pgm = yaml_path.parent_path() / image_name;
  {
    std::ofstream out(pgm, std::ios::binary);
    if (!out) throw Error(pgm.string() + ": cannot be created");
    out << "P5\n# vantage potential location map, " << resolution_m << " m/pixel\n"
        << width << " " << height << "\n255\n";
    for (int row = height - 1; row >= 0; --row)  // PGM rows run top to bottom
      out.write(reinterpret_cast<const char*>(pixels.data()) + static_cast<size_t>(row) * width,
                width);
    finishWrite(out, pgm);
  }
  std::ofstream y(yaml_path);
  y.precision(10);
  y << "image: " << image_name << "\nresolution: " << resolution_m << "\norigin: [" << origin_x_m
    << ", " << origin_y_m << ", 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
    << "mode: trinary\n";
  finishWrite(y, yaml_path);
}

}  // namespace vantage
