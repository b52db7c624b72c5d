// Mesh files through assimp, with Gazebo's conventions (shared/data/SOURCES.md): COLLADA's
// <unit meter> and node matrices applied, <up_axis> ignored; every primitive triangulated.
// assimp runs in a child process (vantage/core/isolate.h): its COLLADA importer crashes on some
// malformed files, which must end in one message naming the file, not a segmentation fault.
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <cstring>
#include <map>
#include <mutex>
#include <string_view>

#include "vantage/core/error.h"
#include "vantage/core/file_check.h"
#include "vantage/core/isolate.h"
#include "vantage/core/memory.h"
#include "vantage/precompute/world.h"

namespace vantage {

namespace fs = std::filesystem;

namespace {

// Scenes are walked with every index checked: assimp's importers leave out-of-range mesh and
// vertex indices in some malformed files.
constexpr int kMaxNodeDepth = 256;

void collect(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent, int depth,
             TriangleMesh* out) {
  if (depth > kMaxNodeDepth)
    throw Error("its node tree is more than " + std::to_string(kMaxNodeDepth) + " levels deep");
  const aiMatrix4x4 T = parent * node->mTransformation;
  for (unsigned m = 0; m < node->mNumMeshes; ++m) {
    if (node->mMeshes[m] >= scene->mNumMeshes || !scene->mMeshes[node->mMeshes[m]])
      throw Error("a node names mesh " + std::to_string(node->mMeshes[m]) + " of " +
                  std::to_string(scene->mNumMeshes));
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[m]];
    const auto base = static_cast<uint32_t>(out->vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = T * mesh->mVertices[v];
      out->vertices.push_back({p.x, p.y, p.z});
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by triangulation
      for (int k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= mesh->mNumVertices)
          throw Error("a face names vertex " + std::to_string(face.mIndices[k]) + " of " +
                      std::to_string(mesh->mNumVertices));
        // A NaN or infinite corner (in the file, or from its node's transform) would poison the
        // bounds, the voxels and every ray through the triangle.
        const auto& p = out->vertices[base + face.mIndices[k]];
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
          throw Error("a face uses vertex " + std::to_string(face.mIndices[k]) +
                      ", which is not a finite point (NaN or infinite coordinates)");
      }
      out->triangles.push_back(
          {base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c)
    if (node->mChildren[c]) collect(scene, node->mChildren[c], T, depth + 1, out);
}

/// Runs in the child process (runIsolated): assimp's importers crash on some malformed files.
TriangleMesh importMesh(const fs::path& path) {
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  // Keep only geometry: no normals, UVs or materials are needed for ray casting.
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, aiComponent_NORMALS | aiComponent_TEXCOORDS |
                                                          aiComponent_COLORS |
                                                          aiComponent_TANGENTS_AND_BITANGENTS);
  const aiScene* scene = importer.ReadFile(
      path.string(), aiProcess_Triangulate | aiProcess_RemoveComponent | aiProcess_SortByPType);
  if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE))
    throw Error(path.string() + ": mesh could not be loaded: " + importer.GetErrorString());
  TriangleMesh out;
  try {
    collect(scene, scene->mRootNode, aiMatrix4x4(), 0, &out);
  } catch (const Error& e) {
    throw Error(path.string() + ": mesh could not be loaded: " + e.what());
  }
  return out;
}

/// The mesh as bytes for the parent: vertex count, triangle count (8 bytes each), then the arrays.
std::string serialise(const TriangleMesh& m) {
  const uint64_t counts[2] = {m.vertices.size(), m.triangles.size()};
  std::string out(reinterpret_cast<const char*>(counts), sizeof counts);
  if (!m.vertices.empty())
    out.append(reinterpret_cast<const char*>(m.vertices.data()),
               m.vertices.size() * sizeof(m.vertices[0]));
  if (!m.triangles.empty())
    out.append(reinterpret_cast<const char*>(m.triangles.data()),
               m.triangles.size() * sizeof(m.triangles[0]));
  return out;
}

/// The child's bytes back into a mesh, every count and index checked (the child is not trusted
/// more than the file it read).
TriangleMesh deserialise(const std::string& bytes, const fs::path& path) {
  uint64_t counts[2] = {0, 0};
  const auto bad = [&] {
    return Error(path.string() + ": the mesh importer returned a corrupt mesh");
  };
  if (bytes.size() < sizeof counts) throw bad();
  std::memcpy(counts, bytes.data(), sizeof counts);
  TriangleMesh m;
  const uint64_t vbytes = sizeof(m.vertices[0]), tbytes = sizeof(m.triangles[0]);
  if (counts[0] > bytes.size() / vbytes || counts[1] > bytes.size() / tbytes ||
      sizeof counts + counts[0] * vbytes + counts[1] * tbytes != bytes.size())
    throw bad();
  m.vertices.resize(counts[0]);
  m.triangles.resize(counts[1]);
  if (counts[0] > 0)
    std::memcpy(m.vertices.data(), bytes.data() + sizeof counts, counts[0] * vbytes);
  if (counts[1] > 0)
    std::memcpy(m.triangles.data(), bytes.data() + sizeof counts + counts[0] * vbytes,
                counts[1] * tbytes);
  for (const auto& t : m.triangles)
    for (const uint32_t v : t)
      if (v >= m.vertices.size()) throw bad();
  return m;
}

/// COLLADA's index lists (<p>, <vcount>) checked before assimp sees them: its importer sizes
/// arrays by the indices it reads, so a damaged one (a stray byte parsed as a huge number) asks
/// for gigabytes. Every index must be digits, below the count of all the file's <float_array>
/// values (no source holds more), and a <vcount> at most the indices there are.
void checkColladaIndices(const fs::path& path, uint64_t bytes) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext != ".dae") return;
  const std::string text = readSmallFile(path, bytes, "mesh file");
  const auto contents = [&](const std::string& tag, const auto& each) {
    for (size_t at = text.find("<" + tag); at != std::string::npos;
         at = text.find("<" + tag, at + 1)) {
      const size_t after = at + 1 + tag.size();
      if (after >= text.size() || (text[after] != '>' && text[after] != ' ')) continue;
      const size_t open = text.find('>', after), close = text.find("</" + tag, after);
      if (open == std::string::npos || close == std::string::npos || close < open) continue;
      each(std::string_view(text).substr(open + 1, close - open - 1));
    }
  };
  uint64_t values = 0, indices = 0;
  const auto tokens = [](std::string_view v, const auto& each) {
    size_t i = 0;
    while (i < v.size()) {
      while (i < v.size() && std::isspace(static_cast<unsigned char>(v[i]))) ++i;
      const size_t start = i;
      while (i < v.size() && !std::isspace(static_cast<unsigned char>(v[i]))) ++i;
      if (i > start) each(v.substr(start, i - start));
    }
  };
  for (const char* array : {"float_array", "int_array"})
    contents(array, [&](std::string_view v) { tokens(v, [&](std::string_view) { ++values; }); });
  const auto index = [&](const char* tag, uint64_t bound) {
    contents(tag, [&](std::string_view v) {
      tokens(v, [&](std::string_view t) {
        ++indices;
        uint64_t n = 0;
        bool digits = t.size() <= 19;
        for (const char c : t) {
          digits = digits && c >= '0' && c <= '9';
          if (digits) n = 10 * n + static_cast<uint64_t>(c - '0');
        }
        if (!digits || n >= bound)
          throw Error(path.string() + ": mesh could not be loaded: a <" + tag + "> holds '" +
                      printable(std::string(t), 40) + "', not an index below " +
                      std::to_string(bound) + " (the file is damaged)");
      });
    });
  };
  index("p", std::max<uint64_t>(values, 1));
  index("vcount", indices + 1);
}

TriangleMesh readMesh(const fs::path& path) {
  // A FIFO or device would block Assimp's reader forever; a folder reads as garbage.
  const uint64_t bytes = regularFileSize(path, "mesh file");
  checkColladaIndices(path, bytes);
  const uint64_t limit = std::min<uint64_t>(uint64_t{4} << 30, availableMemoryBytes() / 2);
  TriangleMesh out = deserialise(runIsolated(
                                     path.string() + ": the mesh importer (assimp)",
                                     [&] { return serialise(importMesh(path)); }, limit),
                                 path);
  if (out.triangles.empty()) throw Error(path.string() + ": mesh has no triangles");
  return out;
}

}  // namespace

const TriangleMesh& loadMeshFile(const fs::path& path) {
  static std::mutex mutex;
  static std::map<fs::path, TriangleMesh> cache;
  std::error_code ec;
  fs::path key = fs::weakly_canonical(path, ec);
  if (ec) key = path;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, readMesh(path)).first;
  return it->second;
}

}  // namespace vantage
