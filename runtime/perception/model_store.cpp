// The model store: signatures, labels and FLANN's kd-tree as plain files with a manifest
// (recognize.h), and the K-NN vote.
#include <algorithm>
#include <cmath>
#include <flann/flann.hpp>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "vantage/core/atomic_write.h"
#include "vantage/core/error.h"
#include "vantage/core/hash.h"
#include "vantage/core/npy.h"
#include "vantage/perception/recognize.h"

namespace vantage {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {
constexpr int kStoreFormat = 1;
constexpr const char* kFiles[] = {"signatures.npy", "labels.npy", "views.npy", "index.flann"};
constexpr int64_t kMaxSignatures = 10'000'000;  // 12 GB of signatures: far beyond any store
using Chi2 = flann::ChiSquareDistance<float>;

std::string fixHint(const fs::path& dir) {
  return "; make the store again with vantage train OBJECTS.yaml -o " + dir.string() + " --force";
}
}  // namespace

struct ModelStore::Impl {
  fs::path dir;
  ModelStoreInfo info;
  std::vector<float> signatures;
  std::vector<int32_t> labels;
  std::unique_ptr<flann::Index<Chi2>> index;
  /// @throws Error naming the file when the arrays are not n signatures and labels.
  void readSignatures(int64_t n);
  /// @throws Error when views.npy does not name each signature's object as the labels and the
  /// manifest's counts say.
  void readViews(int64_t n);
  /// @throws Error when the index rebuilt from the signatures is not index.flann.
  void rebuildIndex(int64_t n);
};

ModelStore::ModelStore(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ModelStore::ModelStore(ModelStore&&) noexcept = default;
ModelStore& ModelStore::operator=(ModelStore&&) noexcept = default;
ModelStore::~ModelStore() = default;

const ModelStoreInfo& ModelStore::info() const { return impl_->info; }
const fs::path& ModelStore::dir() const { return impl_->dir; }
int64_t ModelStore::size() const { return static_cast<int64_t>(impl_->labels.size()); }
const float* ModelStore::signature(int64_t i) const {
  return impl_->signatures.data() + i * kVfhBins;
}
int32_t ModelStore::label(int64_t i) const { return impl_->labels[static_cast<size_t>(i)]; }

int32_t ModelStore::classIndex(const std::string& name) const {
  const auto& c = impl_->info.classes;
  const auto it = std::find(c.begin(), c.end(), name);
  if (it != c.end()) return static_cast<int32_t>(it - c.begin());
  std::string list;
  for (const auto& n : c) list += (list.empty() ? "" : ", ") + n;
  throw Error("unknown class '" + name + "': the model store " + impl_->dir.string() + " knows " +
              list);
}

std::vector<Neighbour> ModelStore::nearest(const float* signature, int k) const {
  k = std::clamp<int>(k, 1, static_cast<int>(std::min<int64_t>(size(), 1 << 20)));
  flann::Matrix<float> q(const_cast<float*>(signature), 1, kVfhBins);
  std::vector<size_t> idx(static_cast<size_t>(k));
  std::vector<float> dist(static_cast<size_t>(k));
  flann::Matrix<size_t> mi(idx.data(), 1, idx.size());
  flann::Matrix<float> md(dist.data(), 1, dist.size());
  flann::SearchParams sp(flann::FLANN_CHECKS_UNLIMITED);  // the single kd-tree searches exactly
  sp.cores = 1;
  const int found = impl_->index->knnSearch(q, mi, md, static_cast<size_t>(k), sp);
  std::vector<Neighbour> out;
  for (int i = 0; i < found && i < k; ++i) {
    if (idx[i] >= static_cast<size_t>(size())) continue;
    out.push_back({static_cast<int32_t>(idx[i]), impl_->labels[idx[i]], dist[i]});
  }
  return out;
}

std::vector<Neighbour> ModelStore::nearestExact(const float* signature, int k) const {
  std::vector<Neighbour> all(static_cast<size_t>(size()));
  for (int64_t i = 0; i < size(); ++i)
    all[i] = {static_cast<int32_t>(i), impl_->labels[i],
              static_cast<float>(chiSquare(signature, this->signature(i)))};
  k = std::clamp<int>(k, 1, static_cast<int>(all.size()));
  std::partial_sort(all.begin(), all.begin() + k, all.end(), [](const auto& a, const auto& b) {
    return a.distance != b.distance ? a.distance < b.distance : a.signature < b.signature;
  });
  all.resize(static_cast<size_t>(k));
  return all;
}

Classification ModelStore::classify(const float* signature, int k, double unknown_distance) const {
  return voteNeighbours(nearest(signature, k), impl_->info.classes,
                        unknown_distance >= 0 ? unknown_distance : impl_->info.unknown_distance);
}

void ModelStore::write(const fs::path& dir, const ModelStoreInfo& info, const ModelStoreData& data,
                       bool manifest_only) {
  const int64_t n = data.count();
  if (n == 0) throw Error("no training signature to store: every view failed to segment");
  if (static_cast<int64_t>(data.signatures.size()) != n * kVfhBins ||
      static_cast<int64_t>(data.views.size()) != n * 5)
    throw Error("model store: signatures, labels and views disagree in count");
  if (!manifest_only) {
    writeNpy(dir / "signatures.npy", {n, kVfhBins}, data.signatures);
    writeNpy(dir / "labels.npy", {n}, data.labels);
    writeNpy(dir / "views.npy", {n, 5}, data.views);
    std::vector<float> copy = data.signatures;  // FLANN wants a non-const matrix
    flann::Matrix<float> m(copy.data(), static_cast<size_t>(n), kVfhBins);
    // FLANN's single kd-tree: exact, and built without randomness (its randomised trees seed
    // from std::random_device, so neither the index file nor borderline votes would repeat).
    flann::Index<Chi2> index(m, flann::KDTreeSingleIndexParams(info.index_leaf_size));
    index.buildIndex();
    index.save((dir / "index.flann").string());
  }
  json objects = json::array();
  for (const auto& o : info.objects)
    objects.push_back({{"name", o.name},
                       {"class", o.cls},
                       {"file", o.file},
                       {"sha256", o.sha256},
                       {"views", o.views}});
  json files;
  for (const char* f : kFiles) files[f] = sha256File(dir / f);
  json m = {{"vantage_model_store", kStoreFormat},
            {"descriptor",
             {{"name", "vfh"},
              {"bins", kVfhBins},
              {"implementation", "pcl::VFHEstimation (normalized bins, size component in cm)"},
              {"voxel_m", info.descriptor.voxel_m},
              {"normal_radius_m", info.descriptor.normal_radius_m},
              {"size_component", info.descriptor.size_component},
              {"min_points", info.descriptor.min_points}}},
            {"metric", "chi_square"},
            {"index", {{"type", "flann_kdtree_single"}, {"leaf_max_size", info.index_leaf_size}}},
            {"classes", info.classes},
            {"objects", objects},
            {"signatures", n},
            {"k", info.k},
            {"k_source", info.k_source},
            {"unknown_distance", info.unknown_distance},
            {"unknown_rule", info.unknown_rule},
            {"files_sha256", files}};
  const json extra = json::parse(info.extra_json, nullptr, false);
  if (extra.is_object())
    for (const auto& [key, v] : extra.items()) m[key] = v;
  std::ofstream f(dir / "manifest.json");
  f << m.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  if (!f.flush())
    throw Error((dir / "manifest.json").string() + ": cannot be written (disk full?)");
}

namespace {

std::string dumped(const json& v) {
  return v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

/// manifest.json of a store folder: there, not huge, JSON, of this store format.
json readStoreManifest(const fs::path& dir, const fs::path& mpath) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw Error(dir.string() + ": no such model store folder; make one with vantage train");
  if (!fs::is_regular_file(mpath, ec))
    throw Error(dir.string() + " is not a model store (no manifest.json)" + fixHint(dir));
  if (fs::file_size(mpath, ec) > (16u << 20))
    throw Error(mpath.string() + " is larger than 16 MB: not a model store manifest");
  json m = json::parse(std::ifstream(mpath), nullptr, false);
  if (!m.is_object()) throw Error(mpath.string() + ": not valid JSON" + fixHint(dir));
  if (!m.contains("vantage_model_store"))
    throw Error(mpath.string() + " is not a model store manifest" + fixHint(dir));
  const json& ver = m["vantage_model_store"];
  if (!ver.is_number_integer() || ver.get<int64_t>() != kStoreFormat)
    throw Error(dir.string() + ": model store format " + dumped(ver) + ", this vantage reads " +
                std::to_string(kStoreFormat) + fixHint(dir));
  return m;
}

/// The manifest's fields, each checked as the writer wrote it; anything else is a damaged or
/// foreign manifest, and the error names the field.
struct ManifestFields {
  const fs::path& dir;
  fs::path mpath;

  template <typename Check>
  const json& field(const json& j, const char* key, Check check, const char* what) const {
    if (!j.is_object() || !j.contains(key) || !check(j[key]))
      throw Error(mpath.string() + ": '" + key + "' must be " + what + fixHint(dir));
    return j[key];
  }
  const json& num(const json& j, const char* key) const {
    return field(
        j, key, [](const json& v) { return v.is_number(); }, "a number");
  }
  const json& integer(const json& j, const char* key) const {
    return field(
        j, key, [](const json& v) { return v.is_number_integer(); }, "an integer");
  }
  const json& str(const json& j, const char* key, const char* what = "a string") const {
    return field(
        j, key, [](const json& v) { return v.is_string(); }, what);
  }
  const json& object(const json& j, const char* key) const {
    return field(
        j, key, [](const json& v) { return v.is_object(); }, "an object");
  }
  Error error(const std::string& what) const { return Error(mpath.string() + what + fixHint(dir)); }

  /// The descriptor (VFH, 308 bins, its options) and the metric.
  void descriptor(const json& m, ModelStoreInfo* info) const {
    const json& d = object(m, "descriptor");
    if (str(d, "name").get<std::string>() != "vfh" || integer(d, "bins").get<int64_t>() != kVfhBins)
      throw error(": the descriptor is " + dumped(d["name"]) + " with " + dumped(d["bins"]) +
                  " bins; this vantage matches VFH (308)");
    info->descriptor.voxel_m = num(d, "voxel_m").get<double>();
    info->descriptor.normal_radius_m = num(d, "normal_radius_m").get<double>();
    info->descriptor.size_component =
        field(
            d, "size_component", [](const json& v) { return v.is_boolean(); }, "true or false")
            .get<bool>();
    const int64_t min_points = integer(d, "min_points").get<int64_t>();
    info->descriptor.min_points = static_cast<int>(std::clamp<int64_t>(min_points, 0, 1 << 20));
    std::string why;
    if (!info->descriptor.isValid(&why)) throw error(": " + why);
    if (str(m, "metric").get<std::string>() != "chi_square")
      throw error(": metric " + dumped(m["metric"]) + ", this vantage matches by chi_square");
  }

  /// The index's type and leaf size, the class names and the objects trained.
  void indexClassesObjects(const json& m, ModelStoreInfo* info) const {
    const json& ix = object(m, "index");
    if (str(ix, "type").get<std::string>() != "flann_kdtree_single")
      throw error(": index type " + dumped(ix["type"]) +
                  ", this vantage reads flann_kdtree_single");
    const int64_t leaf = integer(ix, "leaf_max_size").get<int64_t>();
    if (leaf < 1 || leaf > 100000)
      throw error(": leaf_max_size " + std::to_string(leaf) + " is out of range (1 to 100000)");
    info->index_leaf_size = static_cast<int>(leaf);
    const json& classes = field(
        m, "classes", [](const json& v) { return v.is_array() && !v.empty() && v.size() < 100000; },
        "a non-empty list of class names");
    std::set<std::string> seen;
    for (const auto& c : classes) {
      if (!c.is_string() || c.get<std::string>().empty() ||
          !seen.insert(c.get<std::string>()).second)
        throw error(": 'classes' must hold distinct, non-empty names");
      info->classes.push_back(c.get<std::string>());
    }
    const json& objects = field(
        m, "objects", [](const json& v) { return v.is_array() && !v.empty() && v.size() < 100000; },
        "a non-empty list of the objects trained");
    std::vector<bool> has_object(info->classes.size(), false);
    for (const auto& o : objects) {
      if (!o.is_object()) throw error(": 'objects' must hold objects");
      ModelObject mo;
      mo.name = str(o, "name");
      mo.cls = str(o, "class");
      mo.file = str(o, "file");
      mo.sha256 = str(o, "sha256");
      mo.views = integer(o, "views");
      const auto c = std::find(info->classes.begin(), info->classes.end(), mo.cls);
      if (c == info->classes.end())
        throw error(": object '" + mo.name + "' has class '" + mo.cls + "', not in 'classes'");
      has_object[static_cast<size_t>(c - info->classes.begin())] = true;
      if (mo.views < 1 || mo.views > kMaxSignatures)
        throw error(": object '" + mo.name + "' gave " + std::to_string(mo.views) +
                    " views; a trained object gives at least 1");
      info->objects.push_back(mo);
    }
    for (size_t c = 0; c < has_object.size(); ++c)
      if (!has_object[c])
        throw error(": class '" + info->classes[c] + "' has no object in 'objects'");
  }

  /// The signature count, K, the unknown distance and its rule, the training distances.
  /// @return the signature count.
  int64_t countsAndRules(const json& m, ModelStoreInfo* info) const {
    const int64_t n = integer(m, "signatures").get<int64_t>();
    if (n < 1 || n > kMaxSignatures)
      throw error(": " + std::to_string(n) + " signatures is out of range (1 to " +
                  std::to_string(kMaxSignatures) + ")");
    const int64_t k = integer(m, "k").get<int64_t>();
    if (k < 1 || k > n)
      throw error(": k = " + std::to_string(k) + " must be in [1, " + std::to_string(n) + "]");
    info->k = static_cast<int>(k);
    int64_t views = 0;
    for (const ModelObject& o : info->objects) views += o.views;
    if (views != n)
      throw error(": its objects gave " + std::to_string(views) + " views, but it holds " +
                  std::to_string(n) + " signatures");
    info->k_source = str(m, "k_source");
    info->unknown_distance = num(m, "unknown_distance").get<double>();
    if (!(info->unknown_distance >= 0) || !std::isfinite(info->unknown_distance))
      throw error(": unknown_distance must be a finite number ≥ 0");
    info->unknown_rule = str(m, "unknown_rule");
    if (m.contains("training") && m["training"].is_object() &&
        m["training"].contains("distances_m") && m["training"]["distances_m"].is_array())
      for (const auto& d : m["training"]["distances_m"])
        if (d.is_number() && std::isfinite(d.get<double>()))
          info->max_training_distance_m = std::max(info->max_training_distance_m, d.get<double>());
    return n;
  }

  /// The files: present, plain files (not FIFOs or devices), not far larger than n signatures
  /// need, and what the manifest hashed.
  void files(const json& m, int64_t n) const {
    std::error_code ec;
    const json& hashes = object(m, "files_sha256");
    // Exactly the store's own files, each by its plain name: a manifest never points elsewhere.
    for (const auto& [name, hash] : hashes.items()) {
      if (std::find(std::begin(kFiles), std::end(kFiles), name) == std::end(kFiles))
        throw error(": 'files_sha256' names '" + name +
                    "', which is not a model store file (signatures.npy, labels.npy, views.npy, "
                    "index.flann)");
      if (!hash.is_string() || !isSha256Hex(hash.get<std::string>()))
        throw error(": 'files_sha256' of " + name + " is not a SHA-256 (64 hex digits)");
    }
    for (const char* f : kFiles) {
      const fs::path p = dir / f;
      if (!fs::exists(p, ec)) throw Error(dir.string() + ": " + f + " is missing" + fixHint(dir));
      if (!fs::is_regular_file(p, ec))
        throw Error(p.string() + " is not a regular file" + fixHint(dir));
      if (fs::file_size(p, ec) > static_cast<uintmax_t>(n) * kVfhBins * 8 + (64u << 20))
        throw Error(p.string() + " is far larger than " + std::to_string(n) + " signatures need" +
                    fixHint(dir));
      const std::string want = str(hashes, f, "a SHA-256");
      if (sha256File(p) != want)
        throw Error(p.string() + " does not match its hash in manifest.json (changed or damaged)" +
                    fixHint(dir));
    }
  }
};

}  // namespace

/// signatures.npy and labels.npy: n rows of finite, non-negative bins; a class index each.
void ModelStore::Impl::readSignatures(int64_t n) {
  const NpyArray sig = readNpy(dir / "signatures.npy");
  if (sig.dtype != "<f4" || sig.shape != std::vector<int64_t>{n, kVfhBins})
    throw Error((dir / "signatures.npy").string() + ": must be float32 of shape (" +
                std::to_string(n) + ", " + std::to_string(kVfhBins) + ")" + fixHint(dir));
  const NpyArray lab = readNpy(dir / "labels.npy");
  if (lab.dtype != "<i4" || lab.shape != std::vector<int64_t>{n})
    throw Error((dir / "labels.npy").string() + ": must be int32 of shape (" + std::to_string(n) +
                ")" + fixHint(dir));
  signatures.assign(sig.as<float>(), sig.as<float>() + n * kVfhBins);
  for (const float v : signatures)
    if (!std::isfinite(v) || v < 0)
      throw Error((dir / "signatures.npy").string() +
                  ": holds a negative or non-finite value; VFH bins are ≥ 0" + fixHint(dir));
  labels.assign(lab.as<int32_t>(), lab.as<int32_t>() + n);
  for (const int32_t l : labels)
    if (l < 0 || static_cast<size_t>(l) >= info.classes.size())
      throw Error((dir / "labels.npy").string() + ": label " + std::to_string(l) +
                  " is not a class index (0 to " + std::to_string(info.classes.size() - 1) + ")" +
                  fixHint(dir));
  readViews(n);
}

/// views.npy: a row per signature naming the object it came from, whose class is the label, and
/// as many rows per object as the manifest says it gave.
void ModelStore::Impl::readViews(int64_t n) {
  const fs::path p = dir / "views.npy";
  const NpyArray v = readNpy(p);
  if (v.dtype != "<f4" || v.shape != std::vector<int64_t>{n, 5})
    throw Error(p.string() + ": must be float32 of shape (" + std::to_string(n) + ", 5)" +
                fixHint(dir));
  const float* row = v.as<float>();
  std::vector<int32_t> object_class;
  for (const ModelObject& o : info.objects)
    object_class.push_back(static_cast<int32_t>(
        std::find(info.classes.begin(), info.classes.end(), o.cls) - info.classes.begin()));
  std::vector<int64_t> count(info.objects.size(), 0);
  for (int64_t i = 0; i < n; ++i, row += 5) {
    const float o = row[0];
    if (!(o >= 0) || o >= static_cast<float>(info.objects.size()) || o != std::floor(o))
      throw Error(p.string() + ": row " + std::to_string(i) +
                  " does not name one of the manifest's objects" + fixHint(dir));
    for (int c = 1; c < 5; ++c)
      if (!std::isfinite(row[c]))
        throw Error(p.string() + ": row " + std::to_string(i) + " holds a non-finite value" +
                    fixHint(dir));
    const auto oi = static_cast<size_t>(o);
    ++count[oi];
    if (labels[static_cast<size_t>(i)] != object_class[oi])
      throw Error((dir / "labels.npy").string() + ": signature " + std::to_string(i) +
                  " is labelled " + info.classes[static_cast<size_t>(labels[i])] +
                  ", but it came from " + info.objects[oi].name + " (" + info.objects[oi].cls +
                  ")" + fixHint(dir));
  }
  for (size_t oi = 0; oi < count.size(); ++oi)
    if (count[oi] != info.objects[oi].views)
      throw Error(p.string() + ": " + std::to_string(count[oi]) + " views of " +
                  info.objects[oi].name + ", but the manifest says it gave " +
                  std::to_string(info.objects[oi].views) + fixHint(dir));
}

/// FLANN's reader trusts its file (a damaged one ends in std::terminate from a destructor), so
/// vantage never parses index.flann: the single kd-tree is built without randomness, so it is
/// built again from the signatures and must save to the very bytes stored.
void ModelStore::Impl::rebuildIndex(int64_t n) {
  std::error_code ec;
  flann::Matrix<float> mat(signatures.data(), static_cast<size_t>(n), kVfhBins);
  index = std::make_unique<flann::Index<Chi2>>(
      mat, flann::KDTreeSingleIndexParams(info.index_leaf_size));
  index->buildIndex();
  // The scratch copy goes to the temporary folder: a store may be read-only (installed models).
  const fs::path check =
      temporarySibling(fs::temp_directory_path(ec) / "vantage-index-check.flann");
  try {
    index->save(check.string());
  } catch (const std::exception&) {
    fs::remove(check, ec);
    throw Error(check.string() + ": cannot be written to check " + (dir / "index.flann").string() +
                " (is the temporary folder full? set TMPDIR)");
  }
  const bool same = sha256File(check) == sha256File(dir / "index.flann");
  fs::remove(check, ec);
  if (!same)
    throw Error((dir / "index.flann").string() +
                ": not the index of these signatures (rebuilt, it differs)" + fixHint(dir));
}

ModelStore ModelStore::load(const fs::path& dir) {
  auto impl = std::make_unique<Impl>();
  impl->dir = dir;
  const ManifestFields fields{dir, dir / "manifest.json"};
  const json m = readStoreManifest(dir, fields.mpath);
  fields.descriptor(m, &impl->info);
  fields.indexClassesObjects(m, &impl->info);
  const int64_t n = fields.countsAndRules(m, &impl->info);
  fields.files(m, n);
  impl->readSignatures(n);
  impl->rebuildIndex(n);
  return ModelStore(std::move(impl));
}

}  // namespace vantage
