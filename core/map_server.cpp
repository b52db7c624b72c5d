#include "vantage/core/map_server.h"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>

#include "vantage/core/error.h"
#include "vantage/core/file_check.h"

namespace vantage {

namespace fs = std::filesystem;

namespace {

// Reads a binary (P5) or ASCII (P2) PGM with maxval ≤ 255; returns image rows top to bottom.
std::vector<uint8_t> readPgm(const fs::path& path, int* width, int* height) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": cannot open the map image");
  std::string magic;
  in >> magic;
  if (magic != "P5" && magic != "P2")
    throw Error(path.string() + ": not a PGM image (magic '" + magic + "', expected P5 or P2)");
  auto next_int = [&]() {
    while (true) {
      in >> std::ws;
      if (in.peek() == '#') {
        std::string comment;
        std::getline(in, comment);
        continue;
      }
      int v = -1;
      if (!(in >> v)) throw Error(path.string() + ": truncated PGM header");
      return v;
    }
  };
  *width = next_int();
  *height = next_int();
  const int maxval = next_int();
  if (*width <= 0 || *height <= 0 || maxval <= 0 || maxval > 255)
    throw Error(path.string() + ": unsupported PGM (size " + std::to_string(*width) + "x" +
                std::to_string(*height) + ", maxval " + std::to_string(maxval) + ")");
  std::vector<uint8_t> px(static_cast<size_t>(*width) * *height);
  if (magic == "P5") {
    in.get();  // the single whitespace after maxval
    in.read(reinterpret_cast<char*>(px.data()), static_cast<std::streamsize>(px.size()));
    if (in.gcount() != static_cast<std::streamsize>(px.size()))
      throw Error(path.string() + ": truncated PGM data");
  } else {
    for (auto& p : px) p = static_cast<uint8_t>(next_int());
  }
  if (maxval != 255)
    for (auto& p : px) p = static_cast<uint8_t>(p * 255 / maxval);
  return px;
}

}  // namespace

OccupancyGrid2D readMapServerYaml(const fs::path& yaml_path) {
  YAML::Node y;
  try {
    y = YAML::LoadFile(yaml_path.string());
  } catch (const YAML::BadFile&) {
    throw Error(yaml_path.string() + ": cannot open the map YAML");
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
