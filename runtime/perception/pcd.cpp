// PCD files through PCL (pcd.h). PCL's own messages are silenced: every failure becomes one
// vantage::Error naming the file.
#include "vantage/perception/pcd.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <type_traits>
#include <vector>

#include "vantage/core/error.h"
#include "vantage/core/memory.h"

namespace vantage {

namespace fs = std::filesystem;

namespace {

constexpr int64_t kMaxPoints = 50'000'000;

void quietPcl() {
  static const bool once = [] {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
    return true;
  }();
  (void)once;
}

/// The offset and type of field `name`, or false when the cloud has no usable such field.
bool field(const pcl::PCLPointCloud2& c, const char* name, uint32_t* offset, uint8_t* type) {
  for (const auto& f : c.fields)
    if (f.name == name) {
      if (f.count < 1) return false;
      if (f.datatype != pcl::PCLPointField::FLOAT32 && f.datatype != pcl::PCLPointField::FLOAT64)
        return false;
      *offset = f.offset;
      *type = f.datatype;
      return true;
    }
  return false;
}

/// Whether an ASCII value is a decimal number or nan/inf as PCL writes them (strtod would also
/// take hexadecimal, "0x1p3", which no PCD writer emits).
bool isDecimalValue(const std::string& t) {
  if (t.find_first_of("xXpP") != std::string::npos) return false;
  char* end = nullptr;
  std::strtod(t.c_str(), &end);
  return end != t.c_str() && *end == '\0';
}

/// Whether the ASCII body after the DATA line has `n` rows of `values` numbers each (PCL's own
/// reader fills a short or non-numeric row with zeros and says nothing).
std::string asciiBodyProblem(const fs::path& path, int64_t n, size_t values) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line) && line.rfind("DATA", 0) != 0) {
  }
  int64_t rows = 0;
  while (rows < n && std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream tokens(line);
    size_t count = 0;
    for (std::string t; tokens >> t; ++count)
      if (!isDecimalValue(t))
        return "row " + std::to_string(rows + 1) + " holds '" + t.substr(0, 20) +
               "', not a decimal number";
    if (count != values)
      return "row " + std::to_string(rows + 1) + " has " + std::to_string(count) +
             " values, the header " + std::to_string(values);
    ++rows;
  }
  if (rows < n)
    return "the body has " + std::to_string(rows) + " rows, the header " + std::to_string(n) +
           " (truncated?)";
  // PCL stops at n rows and ignores the rest: more rows than declared are a damaged file.
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    return "the body has more rows than the header's " + std::to_string(n) +
           " (set WIDTH, HEIGHT and POINTS to the rows it holds)";
  }
  return "";
}

/// What a PCD header declares of its sizes, read as PCL reads it.
struct HeaderSizes {
  std::vector<uint64_t> sizes, counts;
  uint64_t points = 0, width = 0, height = 1;  ///< points: the largest POINTS line's
  uint64_t max_step = 0;  ///< the widest point the SIZE and COUNT lines described at any line
  std::string data;       ///< ascii, binary, binary_compressed ("?" when DATA has no value)
  int64_t header_bytes = 0;
  int64_t fields = -1;             ///< FIELDS' names (-1: no FIELDS line)
  std::vector<std::string> types;  ///< TYPE's letters
  bool has_size = false, has_type = false, has_count = false, has_width = false;
};

/// The header's field lines agree: FIELDS, SIZE, TYPE (and COUNT when given) list one value per
/// field, the types are PCL's, WIDTH is there and DATA names an encoding. (PCL's readHeader
/// refuses most of these with no word of which line.)
template <typename Refuse>
void checkHeaderFields(const HeaderSizes& h, const Refuse& refuse) {
  if (h.fields < 0) throw refuse("its header has no FIELDS line");
  const auto n = static_cast<size_t>(h.fields);
  const auto per_field = [&](const char* key, bool present, size_t values) {
    if (!present) throw refuse(std::string("its header has no ") + key + " line");
    if (values != n)
      throw refuse(std::string(key) + " lists " + std::to_string(values) + " values for " +
                   std::to_string(n) + " FIELDS");
  };
  per_field("SIZE", h.has_size, h.sizes.size());
  per_field("TYPE", h.has_type, h.types.size());
  if (h.has_count) per_field("COUNT", true, h.counts.size());
  for (size_t i = 0; i < n; ++i) {
    const std::string& t = h.types[i];
    if (t != "F" && t != "I" && t != "U")
      throw refuse("TYPE '" + t.substr(0, 20) + "' is not F, I or U");
    if (t == "F" && h.sizes[i] != 4 && h.sizes[i] != 8)
      throw refuse("a TYPE F field of SIZE " + std::to_string(h.sizes[i]) + " (floats are 4 or 8)");
  }
  if (!h.has_width) throw refuse("its header has no WIDTH line");
  if (h.data != "ascii" && h.data != "binary" && h.data != "binary_compressed")
    throw refuse("DATA '" + h.data.substr(0, 20) + "' is not ascii, binary or binary_compressed");
}

/// The header's lines up to DATA, each count checked as a number no real cloud exceeds.
HeaderSizes scanHeader(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  const auto refuse = [&](const std::string& why) {
    return Error(path.string() + ": not a readable PCD file (" + why + ")");
  };
  const auto count = [&](const std::string& key, const std::string& token) {
    uint64_t v = 0;
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
    if (ec != std::errc() || end != token.data() + token.size() || v > (uint64_t{1} << 40))
      throw refuse(key + " holds '" + token.substr(0, 20) + "', not a count");
    return v;
  };
  HeaderSizes h;
  std::vector<uint64_t>& sizes = h.sizes;
  std::vector<uint64_t>& counts = h.counts;
  uint64_t &points = h.points, &width = h.width, &height = h.height;
  std::string& data = h.data;
  int64_t& header_bytes = h.header_bytes;
  std::string line;
  while (data.empty() && std::getline(in, line)) {
    header_bytes += static_cast<int64_t>(line.size()) + 1;
    if (header_bytes > (1 << 20)) throw refuse("its header is longer than 1 MiB");
    std::istringstream tokens(line);
    std::string key;
    if (!(tokens >> key) || key[0] == '#') continue;
    std::vector<std::string> rest;
    for (std::string t; tokens >> t && rest.size() <= 4096;) rest.push_back(t);
    if (rest.size() > 4096) throw refuse(key.substr(0, 20) + " lists more than 4096 values");
    // PCL matches each key as a prefix of the line's first word, in this order.
    const auto is = [&](const char* k) { return key.rfind(k, 0) == 0; };
    if (is("VERSION")) continue;
    if (is("FIELDS") || is("COLUMNS")) {
      h.fields = static_cast<int64_t>(rest.size());
      continue;
    }
    if (is("SIZE")) {
      h.has_size = true;
      sizes.clear();
      for (const auto& t : rest) {
        const uint64_t v = count("SIZE", t);
        if (v != 1 && v != 2 && v != 4 && v != 8) throw refuse("a SIZE of " + t + " bytes");
        sizes.push_back(v);
      }
    } else if (is("TYPE")) {
      h.types = rest;
      h.has_type = true;
      continue;
    } else if (is("COUNT")) {
      h.has_count = true;
      counts.clear();
      for (const auto& t : rest) {
        const uint64_t v = count("COUNT", t);
        if (v > 65536) throw refuse("a field has a COUNT outside 1 to 65536: " + t);
        counts.push_back(v);
      }
    } else if (is("WIDTH") || is("HEIGHT") || is("POINTS")) {
      if (rest.empty()) throw refuse(key.substr(0, 20) + " has no value");
      const uint64_t v = count(key.substr(0, 6), rest[0]);
      // PCL allocates the body at every POINTS line, so a later, smaller one does not undo an
      // earlier one: the largest counts.
      if (is("POINTS"))
        points = std::max(points, v);
      else
        (is("WIDTH") ? width : height) = v;
      h.has_width |= is("WIDTH");
    } else if (is("DATA")) {
      data = rest.empty() ? "?" : rest[0];
    }
    // The widest point any SIZE and COUNT lines so far describe (PCL's step at a POINTS line).
    uint64_t step = 0;
    for (size_t i = 0; i < sizes.size(); ++i)
      step += sizes[i] * (i < counts.size() ? counts[i] : 1);
    h.max_step = std::max(h.max_step, step);
  }
  if (data.empty()) throw refuse("its header has no DATA line");
  checkHeaderFields(h, refuse);
  return h;
}

/// The header's sizes, read before PCL sees the file: PCL's readHeader allocates the body at the
/// POINTS line (POINTS × the point size, zero-filled) from whatever numbers the header holds, so
/// a 200-byte file declaring 10¹⁰ points would take 120 GiB before anything could check it.
/// Refuses what no real cloud has; leaves the finer checks to the ones after PCL's parse.
void checkHeaderSizes(const fs::path& path, int64_t file_size) {
  const HeaderSizes h = scanHeader(path);
  const std::vector<uint64_t>& sizes = h.sizes;
  const std::vector<uint64_t>& counts = h.counts;
  const uint64_t points = h.points, width = h.width, height = h.height;
  const std::string& data = h.data;
  const int64_t header_bytes = h.header_bytes;
  uint64_t step = 0, values = 0;
  for (size_t i = 0; i < sizes.size(); ++i) {
    const uint64_t c = i < counts.size() ? counts[i] : 1;
    step += sizes[i] * c;
    values += c;
  }
  // Each is at most 2^40: the product is taken in doubles.
  const double declared = std::max(static_cast<double>(points),
                                   static_cast<double>(width) * static_cast<double>(height));
  if (declared > static_cast<double>(kMaxPoints))
    throw Error(path.string() + ": the header declares " +
                std::to_string(static_cast<int64_t>(declared)) +
                " points, more than the 50 million vantage reads");
  const auto n = static_cast<uint64_t>(declared);
  const double body = static_cast<double>(n) * static_cast<double>(std::max(step, h.max_step));
  if (body > static_cast<double>(int64_t{4} << 30))
    throw Error(path.string() + ": the header declares " + bytesText(body) +
                " of points, more than vantage reads (4 GiB)");
  const int64_t rest_bytes = file_size - header_bytes;
  if (data == "binary" && body > static_cast<double>(rest_bytes))
    throw Error(path.string() + ": the file is shorter than its header's " + std::to_string(n) +
                " binary points (truncated?)");
  // An ASCII row takes at least 2 bytes (a digit and its line end); the rows themselves are
  // checked after PCL's parse (asciiBodyProblem).
  const int64_t max_rows = std::max<int64_t>(rest_bytes + 1, 0) / 2;
  if (data == "ascii" && n > static_cast<uint64_t>(max_rows))
    throw Error(path.string() + ": the body has room for at most " + std::to_string(max_rows) +
                " rows, the header " + std::to_string(n) + " (truncated?)");
  // PCL's body, vantage's copy of it.
  checkMemory(body + 12.0 * static_cast<double>(n),
              path.string() + "'s " + std::to_string(n) + " points", "use a smaller cloud");
}

}  // namespace

namespace {

/// The point layout, recomputed in 64 bits (PCL sums sizes × counts in 32 and can wrap); then
/// the body must be as large as the header says before anything is allocated for it.
void checkBody(const fs::path& path, const pcl::PCLPointCloud2& header, int64_t n, int data_type,
               unsigned int data_idx, int64_t file_size) {
  int64_t step = 0;
  size_t values = 0;
  for (const auto& f : header.fields) {
    const int64_t size = pcl::getFieldSize(f.datatype);
    if (size == 0 || f.count < 1 || f.count > 65536 || f.offset != step)
      throw Error(path.string() + ": field '" + f.name.substr(0, 40) +
                  "' has an unknown type, a COUNT outside 1 to 65536 or an inconsistent offset");
    step += size * f.count;
    values += f.count;
  }
  if (step != header.point_step)
    throw Error(path.string() + ": the fields' sizes do not add up to the point size");
  const int64_t body_bytes = n * step;
  if (body_bytes > (int64_t{4} << 30))
    throw Error(path.string() + ": the header declares " + std::to_string(body_bytes >> 20) +
                " MiB of points, more than vantage reads (4 GiB)");
  if (data_type == 0)
    if (const std::string why = asciiBodyProblem(path, n, values); !why.empty())
      throw Error(path.string() + ": " + why);
  if (data_type == 1 && data_idx + n * static_cast<int64_t>(header.point_step) > file_size)
    throw Error(path.string() + ": the file is shorter than its header's " + std::to_string(n) +
                " binary points (truncated?)");
  if (data_type == 1 && data_idx + n * static_cast<int64_t>(header.point_step) < file_size)
    throw Error(path.string() + ": the file is " +
                std::to_string(file_size - data_idx - n * static_cast<int64_t>(header.point_step)) +
                " bytes longer than its header's " + std::to_string(n) +
                " binary points (damaged, or WIDTH, HEIGHT and POINTS are wrong)");
  if (data_type == 2) {
    uint32_t sizes[2] = {0, 0};
    std::ifstream in(path, std::ios::binary);
    in.seekg(data_idx);
    in.read(reinterpret_cast<char*>(sizes), sizeof sizes);
    if (!in || data_idx + 8 + static_cast<int64_t>(sizes[0]) > file_size ||
        static_cast<int64_t>(sizes[1]) != n * static_cast<int64_t>(header.point_step))
      throw Error(path.string() + ": the compressed body does not match its header (truncated?)");
  }
}

/// The x, y, z fields (float32 or float64 at their offsets) of every point of the body.
PointCloud xyzOf(const pcl::PCLPointCloud2& blob, int64_t n, const std::array<uint32_t, 3>& off,
                 const std::array<uint8_t, 3>& type) {
  PointCloud out;
  out.width = static_cast<int32_t>(blob.width);
  out.height = static_cast<int32_t>(blob.height);
  out.points.resize(static_cast<size_t>(n));
  auto value = [&](const uint8_t* p, uint32_t off, uint8_t type) {
    if (type == pcl::PCLPointField::FLOAT32) {
      float f;
      std::memcpy(&f, p + off, sizeof f);
      return f;
    }
    double d;
    std::memcpy(&d, p + off, sizeof d);
    return static_cast<float>(d);
  };
  for (int64_t i = 0; i < n; ++i) {
    const uint8_t* p = blob.data.data() + static_cast<size_t>(i) * blob.point_step;
    out.points[static_cast<size_t>(i)] = {value(p, off[0], type[0]), value(p, off[1], type[1]),
                                          value(p, off[2], type[2])};
  }
  return out;
}

}  // namespace

PointCloud readPcd(const fs::path& path) {
  quietPcl();
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw Error(path.string() + ": point cloud file does not exist");
  const auto file_size = static_cast<int64_t>(fs::file_size(path, ec));
  checkHeaderSizes(path, file_size);
  pcl::PCDReader reader;
  pcl::PCLPointCloud2 header;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0, data_type = 0;
  unsigned int data_idx = 0;
  int rc_header = -1;
  try {
    rc_header =
        reader.readHeader(path.string(), header, origin, orientation, version, data_type, data_idx);
  } catch (const std::exception&) {  // PCL throws (bad_alloc, its own IOException) on garbage
    rc_header = -1;
  }
  if (rc_header < 0 || header.fields.empty())
    throw Error(path.string() + ": not a readable PCD file (its header is missing or malformed)");
  const int64_t n = static_cast<int64_t>(header.width) * header.height;
  if (n > kMaxPoints)
    throw Error(path.string() + ": the header declares " + std::to_string(n) +
                " points, more than the 50 million vantage reads");
  uint32_t ox = 0, oy = 0, oz = 0;
  uint8_t tx = 0, ty = 0, tz = 0;
  if (!field(header, "x", &ox, &tx) || !field(header, "y", &oy, &ty) ||
      !field(header, "z", &oz, &tz)) {
    std::string names;
    for (const auto& f : header.fields) names += (names.empty() ? "" : " ") + f.name;
    throw Error(path.string() + ": the cloud has no float x, y, z fields (fields: " +
                (names.empty() ? "none" : names) + "); vantage needs 3D points in metres");
  }
  checkBody(path, header, n, data_type, data_idx, file_size);
  pcl::PCLPointCloud2 blob;
  int rc = -1;
  try {
    rc = reader.read(path.string(), blob, origin, orientation, version);
  } catch (const std::exception&) {
    rc = -1;
  }
  if (rc < 0 || static_cast<int64_t>(blob.width) * blob.height != n ||
      blob.data.size() < static_cast<size_t>(n) * blob.point_step)
    throw Error(path.string() + ": the PCD body cannot be read (corrupt or truncated)");
  PointCloud out = xyzOf(blob, n, {ox, oy, oz}, {tx, ty, tz});
  out.sensor_pose = Eigen::Isometry3d::Identity();
  out.sensor_pose.linear() = orientation.cast<double>().normalized().toRotationMatrix();
  out.sensor_pose.translation() = origin.head<3>().cast<double>();
  return out;
}

namespace {
template <typename Point>
void writeAs(const fs::path& path, const PointCloud& cloud, PcdEncoding encoding,
             const std::vector<uint32_t>* labels) {
  pcl::PointCloud<Point> c;
  c.width = static_cast<uint32_t>(cloud.width);
  c.height = static_cast<uint32_t>(std::max(cloud.height, 1));
  c.is_dense = true;
  c.points.resize(cloud.points.size());
  for (size_t i = 0; i < cloud.points.size(); ++i) {
    const auto& p = cloud.points[i];
    c.points[i].x = p[0];
    c.points[i].y = p[1];
    c.points[i].z = p[2];
    if constexpr (std::is_same_v<Point, pcl::PointXYZL>) c.points[i].label = (*labels)[i];
    if (!isFinitePoint(p)) c.is_dense = false;
  }
  const Eigen::Vector3d t = cloud.sensor_pose.translation();
  c.sensor_origin_ = Eigen::Vector4f(static_cast<float>(t.x()), static_cast<float>(t.y()),
                                     static_cast<float>(t.z()), 0.0f);
  c.sensor_orientation_ = Eigen::Quaternionf(cloud.sensor_pose.linear().cast<float>());
  pcl::PCDWriter writer;
  int rc = -1;
  try {
    if (encoding == PcdEncoding::kBinaryCompressed)
      rc = writer.writeBinaryCompressed(path.string(), c);
    else if (encoding == PcdEncoding::kBinary)
      rc = writer.writeBinary(path.string(), c);
    else
      rc = writer.writeASCII(path.string(), c, 8);
  } catch (const std::exception&) {
    rc = -1;
  }
  if (rc < 0) throw Error(path.string() + ": the point cloud cannot be written");
}
}  // namespace

void writePcd(const fs::path& path, const PointCloud& cloud, PcdEncoding encoding,
              const std::vector<uint32_t>* labels) {
  quietPcl();
  if (static_cast<size_t>(cloud.width) * std::max(cloud.height, 1) != cloud.points.size())
    throw Error(path.string() + ": the cloud's width × height is not its point count");
  if (labels && labels->size() != cloud.points.size())
    throw Error(path.string() + ": one label per point is needed");
  if (labels)
    writeAs<pcl::PointXYZL>(path, cloud, encoding, labels);
  else
    writeAs<pcl::PointXYZ>(path, cloud, encoding, labels);
}

}  // namespace vantage
