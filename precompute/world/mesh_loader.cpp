// Mesh files through assimp, with Gazebo's conventions (shared/data/SOURCES.md): COLLADA's
// <unit meter> and node matrices applied, <up_axis> ignored; every primitive triangulated.
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <map>
#include <mutex>

#include "vantage/core/error.h"
#include "vantage/core/file_check.h"
#include "vantage/precompute/world.h"

namespace vantage {

namespace fs = std::filesystem;

namespace {

void collect(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent,
             TriangleMesh* out) {
  const aiMatrix4x4 T = parent * node->mTransformation;
  for (unsigned m = 0; m < node->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[m]];
    const auto base = static_cast<uint32_t>(out->vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = T * mesh->mVertices[v];
      out->vertices.push_back({p.x, p.y, p.z});
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by triangulation
      out->triangles.push_back(
          {base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) collect(scene, node->mChildren[c], T, out);
}

TriangleMesh readMesh(const fs::path& path) {
  // A FIFO or device would block Assimp's reader forever; a folder reads as garbage.
  regularFileSize(path, "mesh file");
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
  collect(scene, scene->mRootNode, aiMatrix4x4(), &out);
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
