// Depth images and TUM RGB-D sequences (depth_image.h).
#include "vantage/perception/depth_image.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "vantage/core/error.h"
#include "vantage/core/file_check.h"

namespace vantage {

namespace fs = std::filesystem;

std::string PinholeIntrinsics::problem(int width, int height) const {
  std::ostringstream e;
  if (!(fx > 0 && fy > 0 && fx < 1e6 && fy < 1e6))
    e << "fx and fy must be in (0, 1e6) px";
  else if (!(cx >= 0 && cx <= width && cy >= 0 && cy <= height))
    e << "the principal point (" << cx << ", " << cy << ") lies outside the " << width << " × "
      << height << " image";
  return e.str();
}

PointCloud depthToCloud(const GrayImage& img, const PinholeIntrinsics& k, double units_per_m) {
  PointCloud c;
  c.width = img.width;
  c.height = img.height;
  c.points.resize(img.values.size());
  for (int v = 0; v < img.height; ++v)
    for (int u = 0; u < img.width; ++u) {
      const size_t i = static_cast<size_t>(v) * img.width + u;
      const double d = img.values[i] / units_per_m;
      c.points[i] = img.values[i] == 0
                        ? std::array<float, 3>{NAN, NAN, NAN}
                        : std::array<float, 3>{static_cast<float>((u - k.cx) * d / k.fx),
                                               static_cast<float>((v - k.cy) * d / k.fy),
                                               static_cast<float>(d)};
    }
  c.sensor_pose = Eigen::Isometry3d::Identity();
  return c;
}

PointCloud readDepthCloud(const fs::path& png, const PinholeIntrinsics& k, double units_per_m) {
  const GrayImage img = readGrayPng(png);
  if (img.bits != 16)
    throw Error(png.string() + ": an 8-bit image; a depth image is 16-bit (one value per pixel)");
  if (const std::string why = k.problem(img.width, img.height); !why.empty())
    throw Error(png.string() + ": the intrinsics do not fit it: " + why);
  return depthToCloud(img, k, units_per_m);
}

Eigen::Isometry3d poseFromTum(const std::array<double, 7>& v) {
  for (const double x : v)
    if (!std::isfinite(x)) throw Error("a pose holds a value that is not a finite number");
  const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
  if (!(std::abs(q.norm() - 1) < 1e-3))
    throw Error("the quaternion QX,QY,QZ,QW has norm " + std::to_string(q.norm()) +
                ", not 1 (a rotation)");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return T;
}

const TumSequence::Pose& TumSequence::nearest(double t, double* dt_s) const {
  const auto it = std::lower_bound(poses.begin(), poses.end(), t,
                                   [](const Pose& p, double x) { return p.t < x; });
  size_t i = static_cast<size_t>(it - poses.begin());
  if (i == poses.size() || (i > 0 && t - poses[i - 1].t <= poses[i].t - t)) --i;
  *dt_s = std::abs(poses[i].t - t);
  return poses[i];
}

namespace {

/// The data lines of a TUM list: each split into words, with its line number.
template <typename Line>
void readTumList(const fs::path& path, const Line& line) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw Error(path.string() +
                ": missing (a TUM RGB-D sequence folder holds depth.txt and "
                "groundtruth.txt)");
  std::istringstream in(readSmallFile(path, uint64_t{1} << 30, "TUM list"));
  std::string text;
  int64_t n = 0;
  while (std::getline(in, text)) {
    ++n;
    if (n > 10'000'000) throw Error(path.string() + ": more than 10 million lines");
    if (!text.empty() && text.back() == '\r') text.pop_back();
    const size_t first = text.find_first_not_of(" \t");
    if (first == std::string::npos || text[first] == '#') continue;
    std::istringstream words(text);
    std::vector<std::string> w;
    for (std::string s; words >> s && w.size() < 9;) w.push_back(s);
    line(n, w);
  }
}

double number(const std::string& s, const std::string& where) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !std::isfinite(v) ||
      s.find_first_of("xXpP") != std::string::npos)
    throw Error(where + ": '" + printable(s, 30) + "' is not a finite decimal number");
  return v;
}

}  // namespace

TumSequence readTumSequence(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw Error(dir.string() +
                ": no such folder (a TUM RGB-D sequence: depth.txt, "
                "groundtruth.txt, depth/)");
  TumSequence s;
  const fs::path depth = dir / "depth.txt", truth = dir / "groundtruth.txt";
  readTumList(depth, [&](int64_t n, const std::vector<std::string>& w) {
    const std::string where = depth.string() + ":" + std::to_string(n);
    if (w.size() != 2) throw Error(where + ": expected 'timestamp filename'");
    TumSequence::Frame f{number(w[0], where), dir / w[1]};
    const fs::path rel = fs::path(w[1]).lexically_normal();
    if (rel.is_absolute() || rel.empty() || *rel.begin() == "..")
      throw Error(where + ": the image '" + printable(w[1], 60) +
                  "' must lie inside the sequence folder");
    if (!s.frames.empty() && !(f.t > s.frames.back().t))
      throw Error(where + ": timestamps must increase");
    if (!fs::is_regular_file(f.depth, ec))
      throw Error(where + ": " + f.depth.string() + " does not exist or is not a file");
    s.frames.push_back(std::move(f));
  });
  readTumList(truth, [&](int64_t n, const std::vector<std::string>& w) {
    const std::string where = truth.string() + ":" + std::to_string(n);
    if (w.size() != 8) throw Error(where + ": expected 'timestamp tx ty tz qx qy qz qw'");
    TumSequence::Pose p;
    p.t = number(w[0], where);
    for (int i = 0; i < 7; ++i) p.tum[static_cast<size_t>(i)] = number(w[i + 1], where);
    try {
      p.T = poseFromTum(p.tum);
    } catch (const Error& e) {
      throw Error(where + ": " + e.what());
    }
    if (!s.poses.empty() && !(p.t > s.poses.back().t))
      throw Error(where + ": timestamps must increase");
    s.poses.push_back(p);
  });
  if (s.frames.empty()) throw Error(depth.string() + ": lists no frame");
  if (s.poses.empty()) throw Error(truth.string() + ": lists no pose");
  return s;
}

}  // namespace vantage
