#include "vantage/precompute/octomap_io.h"

#include <octomap/AbstractOccupancyOcTree.h>
#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "vantage/core/atomic_write.h"
#include "vantage/core/error.h"
#include "vantage/core/file_check.h"
#include "vantage/core/hash.h"
#include "vantage/core/memory.h"

namespace vantage {

namespace fs = std::filesystem;

namespace {

const std::string kBinaryHeader = "# Octomap OcTree binary file";
const std::string kFullHeader = "# Octomap OcTree file";

struct Header {
  std::string id;
  size_t size = 0;
  double res = 0;
};

// Reads the "id / size / res / data" header lines that both formats share.
Header readHeader(std::istream& in, const std::string& where) {
  Header h;
  bool has_size = false, has_res = false;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string token;
    ls >> token;
    if (token == "id") {
      ls >> h.id;
      // OctoMap writes its class name (OcTree, ColorOcTree, ...): a name, never free text.
      if (h.id.empty() || h.id.size() > 64 ||
          !std::all_of(h.id.begin(), h.id.end(),
                       [](unsigned char ch) { return std::isalnum(ch) || ch == '_'; }))
        throw Error(where + ": OctoMap tree type '" + printable(h.id, 40) +
                    "' is not a class name (OcTree, ColorOcTree, ...); re-export the map");
    } else if (token == "size") {
      has_size = static_cast<bool>(ls >> h.size);
    } else if (token == "res") {
      has_res = static_cast<bool>(ls >> h.res);
    } else if (token == "data") {
      if (h.id.empty() || !has_size || !has_res)
        throw Error(where + ": OctoMap header is incomplete (needs id, size and res before data)");
      // OctoMap's keys are 16 bits a side: 0.1 mm gives a 6.5 m cube, 100 m one of 6500 km.
      if (!(h.res >= 1e-4 && h.res <= 100))
        throw Error(where + ": OctoMap resolution " + printable(std::to_string(h.res)) +
                    " m is outside 0.0001 to 100 m; re-export the map");
      return h;
    } else {
      throw Error(where + ": unexpected line in the OctoMap header: '" + printable(line, 60) + "'");
    }
  }
  throw Error(where + ": OctoMap header ends before 'data' (truncated or not an OctoMap file)");
}

/// The tree read holds the header's node count, and nothing follows it.
void checkTreeRead(std::istream& in, const Header& h, size_t nodes, const std::string& where) {
  const std::string fix = "; re-export the map";
  if (nodes != h.size)
    throw Error(where + ": truncated or corrupt OctoMap data (the header says " +
                std::to_string(h.size) + " nodes, the data holds " + std::to_string(nodes) + ")" +
                fix);
  if (in.fail())
    throw Error(where + ": truncated OctoMap data (the file ends inside the tree)" + fix);
  in >> std::ws;
  if (in.peek() != std::char_traits<char>::eof())
    throw Error(where + ": OctoMap data goes on after the header's " + std::to_string(h.size) +
                " nodes (a wrong size line, or two files in one)" + fix);
}

// OctoMap's readers trust their input: a node whose children all say "has children" recurses
// without bound (a stack overflow on a few KiB of 0xff), a stream that ends mid-tree loops on
// stale bytes. So the encoded tree is walked here first, on the bytes in memory: every node
// inside the file, no inner node below OctoMap's 16 levels, and its node count.
constexpr int kTreeDepth = 16;

/// The binary (.bt) encoding, as OccupancyOcTreeBase::readBinaryNode reads it: per inner node
/// two bytes, two bits per child (bit 2i set alone: free leaf; bit 2i+1 alone: occupied leaf;
/// both: an inner node, whose encoding follows, in child order). @return false when it runs past
/// `n` bytes or deeper than OctoMap's tree.
bool walkBinaryNode(const unsigned char* d, size_t n, size_t* pos, int depth, uint64_t* nodes) {
  if (n - *pos < 2) return false;
  const unsigned codes = d[*pos] | (static_cast<unsigned>(d[*pos + 1]) << 8);
  *pos += 2;
  for (int i = 0; i < 8; ++i)
    if ((codes >> (2 * i)) & 3u) ++*nodes;
  for (int i = 0; i < 8; ++i)
    if (((codes >> (2 * i)) & 3u) == 3u) {
      if (depth + 1 >= kTreeDepth || !walkBinaryNode(d, n, pos, depth + 1, nodes)) return false;
    }
  return true;
}

/// The full (.ot) encoding, as OcTreeBaseImpl::readNodesRecurs reads it: per node its data
/// (`node_bytes`), then one byte with a bit per existing child, whose nodes follow in order.
bool walkFullNode(const unsigned char* d, size_t n, size_t node_bytes, size_t* pos, int depth,
                  uint64_t* nodes) {
  if (n - *pos < node_bytes + 1) return false;
  ++*nodes;
  const unsigned children = d[*pos + node_bytes];
  *pos += node_bytes + 1;
  for (int i = 0; i < 8; ++i)
    if ((children >> i) & 1u) {
      if (depth + 1 > kTreeDepth || !walkFullNode(d, n, node_bytes, pos, depth + 1, nodes))
        return false;
    }
  return true;
}

/// Checks the tree encoded from the stream's position before OctoMap reads it: inside the file,
/// within 16 levels, the header's node count, nothing after it, and memory for it.
void checkEncodedTree(std::istringstream& in, const Header& h, bool binary,
                      const std::string& where) {
  const std::string fix = "; re-export the map";
  const std::string_view all = in.rdbuf()->view();
  // A "data" line that runs to the end of the file leaves the stream at its end (tellg -1).
  const std::streamoff at = in.tellg();
  if (at < 0 || static_cast<uint64_t>(at) > all.size()) {
    if (h.size > 0)
      throw Error(where + ": truncated OctoMap data (the file ends on its 'data' line)" + fix);
    return;
  }
  const auto start = static_cast<size_t>(at);
  const auto* d = reinterpret_cast<const unsigned char*>(all.data());
  size_t pos = start;
  uint64_t nodes = 0;
  bool ok = true;
  if (h.size > 0) {
    if (binary) {
      nodes = 1;  // the root
      ok = walkBinaryNode(d, all.size(), &pos, 0, &nodes);
    } else {
      size_t node_bytes = 0;
      if (h.id == "OcTree")
        node_bytes = 4;  // float log-odds
      else if (h.id == "ColorOcTree")
        node_bytes = 7;  // + r, g, b
      else if (h.id == "OcTreeStamped")
        node_bytes = 8;  // + a 32-bit time stamp
      else
        throw Error(where + ": OctoMap tree type '" + printable(h.id, 40) +
                    "' is not one vantage reads (OcTree, ColorOcTree, OcTreeStamped)");
      ok = walkFullNode(d, all.size(), node_bytes, &pos, 0, &nodes);
    }
  }
  if (!ok)
    throw Error(where +
                ": truncated or corrupt OctoMap data (the tree runs past the end of the "
                "file or deeper than OctoMap's 16 levels)" +
                fix);
  if (nodes != h.size)
    throw Error(where + ": corrupt OctoMap data (the header says " + std::to_string(h.size) +
                " nodes, the data holds " + std::to_string(nodes) + ")" + fix);
  const std::string_view rest = all.substr(pos);
  if (rest.find_first_not_of(" \t\r\n") != std::string_view::npos)
    throw Error(where + ": OctoMap data goes on after the header's " + std::to_string(h.size) +
                " nodes (a wrong size line, or two files in one)" + fix);
  // An OcTreeNode is 16 bytes, and each inner node holds an array of 8 child pointers.
  checkMemory(static_cast<double>(nodes) * 80.0,
              where + ": the OctoMap tree (" + std::to_string(nodes) + " nodes)",
              "use a machine with more memory, or a coarser map");
}

std::unique_ptr<octomap::OcTree> readBinaryStream(std::istringstream& in, const std::string& where,
                                                  std::string* tree_type) {
  const Header h = readHeader(in, where);
  if (tree_type) *tree_type = h.id;
  // The binary encoding holds occupancy only, so it reads the same for every occupancy tree; a
  // type OctoMap does not have is a damaged or foreign file, not an OcTree.
  if (h.id != "OcTree" && h.id != "ColorOcTree" && h.id != "OcTreeStamped")
    throw Error(
        where + ": OctoMap tree type '" + printable(h.id, 40) +
        "' is not one vantage reads (OcTree, ColorOcTree, OcTreeStamped); re-export the map");
  checkEncodedTree(in, h, true, where);
  auto tree = std::make_unique<octomap::OcTree>(h.res);
  if (h.size > 0) tree->readBinaryData(in);
  checkTreeRead(in, h, tree->size(), where);
  return tree;
}

// OctoMap's writeBinaryConst, without its " done." on stderr (library code here never prints).
template <typename Tree>
bool writeBinaryStream(const Tree& tree, std::ostream& out) {
  out << kBinaryHeader << "\n# written by vantage\nid " << tree.getTreeType() << "\nsize "
      << tree.size() << "\nres " << tree.getResolution() << "\ndata\n";
  tree.writeBinaryData(out);
  return static_cast<bool>(out);
}

}  // namespace

std::unique_ptr<octomap::OcTree> readOctoMap(const fs::path& path, std::string* tree_type) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path.string() + ": map file does not exist");
  const uint64_t bytes = regularFileSize(path, "map file");
  checkMemory(static_cast<double>(bytes), path.string() + ": reading the map file",
              "use a machine with more memory");
  // The whole file in memory: the tree is checked on its bytes before OctoMap reads it.
  std::istringstream in(readSmallFile(path, bytes, "map file"), std::ios::binary);
  std::string first;
  std::getline(in, first);
  if (!first.empty() && first.back() == '\r') first.pop_back();
  if (first.rfind(kBinaryHeader, 0) == 0) return readBinaryStream(in, path.string(), tree_type);
  if (first.rfind(kFullHeader, 0) == 0) {
    const Header h = readHeader(in, path.string());
    if (tree_type) *tree_type = h.id;
    checkEncodedTree(in, h, false, path.string());
    std::unique_ptr<octomap::AbstractOcTree> abstract(
        octomap::AbstractOcTree::createTree(h.id, h.res));
    auto* occ = dynamic_cast<octomap::AbstractOccupancyOcTree*>(abstract.get());
    if (!occ)
      throw Error(path.string() + ": OctoMap tree type '" + h.id +
                  "' is not an occupancy tree this build knows (OcTree, ColorOcTree, ...)");
    if (h.size > 0) abstract->readData(in);
    checkTreeRead(in, h, abstract->size(), path.string());
    if (auto* plain = dynamic_cast<octomap::OcTree*>(abstract.get())) {
      abstract.release();
      return std::unique_ptr<octomap::OcTree>(plain);
    }
    // Other occupancy trees (ColorOcTree, ...) keep their structure through the binary format.
    std::ostringstream out;
    if (auto* color = dynamic_cast<octomap::ColorOcTree*>(abstract.get()))
      writeBinaryStream(*color, out);
    else
      occ->writeBinaryConst(out);
    std::istringstream bin(out.str(), std::ios::binary);
    std::string ignored;
    std::getline(bin, ignored);
    return readBinaryStream(bin, path.string(), nullptr);
  }
  throw Error(path.string() + ": not an OctoMap file (first line '" + printable(first, 40) +
              "'; expected '" + kBinaryHeader + "' or '" + kFullHeader + "')");
}

MapStats computeMapStats(const octomap::OcTree& tree) {
  MapStats s;
  s.tree_type = tree.getTreeType();
  s.resolution_m = tree.getResolution();
  s.nodes = static_cast<int64_t>(tree.size());
  s.memory_bytes = tree.memoryUsage();
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  const unsigned max_depth = tree.getTreeDepth();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const int64_t voxels = int64_t{1} << (3 * (max_depth - it.getDepth()));
    if (tree.isNodeOccupied(*it)) {
      ++s.occupied_leaves;
      s.occupied_voxels += voxels;
    } else {
      ++s.free_leaves;
      s.free_voxels += voxels;
    }
    const octomap::point3d c = it.getCoordinate();
    const double half = it.getSize() / 2;
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], static_cast<double>(c(a)) - half);
      hi[a] = std::max(hi[a], static_cast<double>(c(a)) + half);
    }
  }
  if (s.occupied_leaves + s.free_leaves > 0) {
    double box_voxels = 1;
    for (int a = 0; a < 3; ++a) {
      s.min_m[a] = lo[a];
      s.max_m[a] = hi[a];
      box_voxels *= std::round((hi[a] - lo[a]) / s.resolution_m);
    }
    s.unknown_voxels = static_cast<int64_t>(box_voxels) - s.occupied_voxels - s.free_voxels;
  }
  return s;
}

void writeOctoMapFile(const octomap::OcTree& tree, const fs::path& path,
                      const fs::path& format_path) {
  const bool full = format_path.extension() == ".ot";
  if (!full && format_path.extension() != ".bt")
    throw Error(format_path.string() + ": map output must end in .bt (binary) or .ot (full)");
  std::ofstream out(path, std::ios::binary);
  if (!out) throw Error(format_path.string() + ": cannot create " + path.string());
  const bool ok = full ? tree.write(out) : writeBinaryStream(tree, out);
  out.close();
  if (!ok || !out) throw Error(format_path.string() + ": write failed (disk full?)");
  // Read back by the reader every command uses, before the caller renames it into place.
  std::unique_ptr<octomap::OcTree> back;
  try {
    back = readOctoMap(path);
  } catch (const Error& e) {
    throw Error(format_path.string() + ": the map written does not read back, so it is not kept (" +
                e.what() + "); this is a bug in vantage: please report it");
  }
  if (back->size() != tree.size() || back->getResolution() != tree.getResolution())
    throw Error(format_path.string() + ": the map written reads back with " +
                std::to_string(back->size()) + " nodes, not " + std::to_string(tree.size()) +
                ", so it is not kept; this is a bug in vantage: please report it");
}

void writeOctoMap(const octomap::OcTree& tree, const fs::path& path, bool overwrite) {
  writeAtomically(
      path, [&](const fs::path& tmp) { writeOctoMapFile(tree, tmp, path); }, overwrite,
      file_kind::kOctoMap);
}

MapRecord readMapRecord(const fs::path& map) {
  MapRecord r;
  const fs::path path(map.string() + ".json");
  std::error_code ec;
  if (!fs::exists(path, ec)) return r;
  const std::string fix = "; re-run vantage map to write it again";
  try {
    const std::string text = readSmallFile(path, 64u << 20, "map record");
    const auto j = nlohmann::json::parse(text, nullptr, false);
    if (!j.is_object() || !j.contains("map_sha256") || !j["map_sha256"].is_string())
      r.problem = path.string() + " holds no map_sha256 (written by an older vantage)" + fix;
    else if (j["map_sha256"].get<std::string>() != sha256File(map))
      r.problem = path.string() + " describes another map than " + map.string() +
                  " (an interrupted vantage map, or a map replaced by hand)" + fix;
    else
      r.json = text;
  } catch (const Error& e) {
    r.problem = e.what();
  }
  return r;
}

}  // namespace vantage
