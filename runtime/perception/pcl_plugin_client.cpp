// The command line's side of pcl_plugin.h: vantage::perception's PCL functions, each loading the
// plugin on first use and calling it through the table.
#include <dlfcn.h>

#include <cstring>
#include <new>
#include <stdexcept>

#include "pcl_plugin.h"
#include "vantage/core/error.h"

namespace vantage {

namespace fs = std::filesystem;

namespace {

using pcl_plugin::Api;
using pcl_plugin::Failure;

// RTLD_DEEPBIND: the plugin's libraries look a symbol up among themselves before the
// executable's 37 libraries, for each of their ~190 000 relocations (`recognize` took 0.34 s
// with RTLD_LOCAL alone, 0.26 s with it: as long as with PCL linked in; bake_speed.md). The
// executable defines nothing they would miss: the libraries both sides use (libc, libstdc++, TBB)
// are one copy, found either way. The sanitizers' runtimes refuse it (they intercept malloc and
// friends in the executable), so sanitized builds go without.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr int kDeepBind = 0;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
constexpr int kDeepBind = 0;
#else
constexpr int kDeepBind = RTLD_DEEPBIND;
#endif
#else
constexpr int kDeepBind = RTLD_DEEPBIND;
#endif

/// Where the plugin may be: beside the executable (a build tree), then where `cmake --install`
/// puts it relative to the installed executable.
std::vector<fs::path> pluginCandidates() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  const fs::path dir = exe.parent_path();
  return {dir / pcl_plugin::kFileName,
          (dir / VANTAGE_PCL_PLUGIN_RELDIR / pcl_plugin::kFileName).lexically_normal()};
}

const Api* loadPlugin(const std::string& what) {
  const std::vector<fs::path> candidates = pluginCandidates();
  std::error_code ec;
  for (const fs::path& path : candidates) {
    if (!fs::is_regular_file(path, ec)) continue;
    // Its own symbols stay its own (RTLD_LOCAL); never unloaded (its code backs every cloud it
    // returned).
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL | kDeepBind);
    if (!handle) {
      const char* why = dlerror();
      throw Error(what + " needs vantage's PCL plugin " + path.string() +
                  ", which does not load (" + printable(why ? why : "no reason given", 200) +
                  "): install PCL (apt-get install libpcl-dev) or rebuild vantage");
    }
    const std::string not_ours = path.string() + " is not this vantage's PCL plugin (";
    const std::string fix =
        "): rebuild or reinstall vantage so that the command line and the plugin come from one "
        "build";
    auto* entry = reinterpret_cast<const Api* (*)()>(dlsym(handle, pcl_plugin::kEntry));
    if (!entry) throw Error(not_ours + "no " + pcl_plugin::kEntry + fix);
    const Api* api = entry();
    if (!api || api->version != pcl_plugin::kVersion || api->size != sizeof(Api) ||
        !api->vantage_version || std::strcmp(api->vantage_version, VANTAGE_VERSION) != 0)
      throw Error(not_ours + "it is from vantage " +
                  (api && api->vantage_version ? printable(api->vantage_version, 40)
                                               : std::string("unknown")) +
                  " with plugin interface " + (api ? std::to_string(api->version) : "unknown") +
                  "; this is vantage " + VANTAGE_VERSION + " with interface " +
                  std::to_string(pcl_plugin::kVersion) + fix);
    return api;
  }
  std::string where;
  for (const fs::path& p : candidates) where += (where.empty() ? "" : " or ") + p.string();
  throw Error(what + " needs vantage's PCL plugin (" + pcl_plugin::kFileName +
              "), which is not at " + (where.empty() ? "the executable's folder" : where) +
              ": build the target vantage_pcl beside vantage, or reinstall vantage (cmake "
              "--install)");
}

/// The plugin's table, loaded the first time; a failed load is tried again on the next call.
const Api& plugin(const std::string& what) {
  static const Api* api = loadPlugin(what);
  return *api;
}

[[noreturn]] void rethrow(const Failure& f) {
  switch (f.kind) {
    case Failure::Kind::kError:
      throw Error(f.message, f.options);
    case Failure::Kind::kOutOfMemory:
      throw std::bad_alloc();
    default:
      throw std::runtime_error(f.message);
  }
}

/// Runs call(&failure) and throws what the plugin caught when it returns false.
template <typename Call>
void checked(Call&& call) {
  Failure f;
  if (!call(&f)) rethrow(f);
}

}  // namespace

PointCloud readPcd(const fs::path& path) {
  const Api& api = plugin(path.string() + ": reading PCD files");
  PointCloud out;
  checked([&](Failure* f) { return api.read_pcd(f, path, &out); });
  return out;
}

void writePcd(const fs::path& path, const PointCloud& cloud, PcdEncoding encoding,
              const std::vector<uint32_t>* rgb) {
  const Api& api = plugin("writing PCD files");
  checked([&](Failure* f) { return api.write_pcd(f, path, cloud, encoding, rgb); });
}

TabletopSegmentation segmentTabletop(const PointCloud& cloud, const SegmentOptions& options) {
  const Api& api = plugin("tabletop segmentation (recognition)");
  TabletopSegmentation out;
  checked([&](Failure* f) { return api.segment_tabletop(f, cloud, options, &out); });
  return out;
}

std::vector<float> vfhSignature(const PointCloud& cloud, const std::vector<int32_t>& indices,
                                const DescriptorOptions& options) {
  const Api& api = plugin("VFH signatures (recognition)");
  std::vector<float> out;
  checked([&](Failure* f) { return api.vfh_signature(f, cloud, indices, options, &out); });
  return out;
}

PointCloud accumulateFrames(const std::vector<PointCloud>& frames, Accumulation mode,
                            double voxel_m) {
  const Api& api = plugin("accumulating frames (recognition)");
  PointCloud out;
  checked([&](Failure* f) { return api.accumulate_frames(f, frames, mode, voxel_m, &out); });
  return out;
}

/// A store the plugin loaded, freed there.
struct ModelStore::Impl {
  const Api* api = nullptr;
  pcl_plugin::Store* store = nullptr;
  Impl(const Api* a, pcl_plugin::Store* s) : api(a), store(s) {}
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  ~Impl() { api->store_free(store); }
};

ModelStore::ModelStore(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ModelStore::ModelStore(ModelStore&&) noexcept = default;
ModelStore& ModelStore::operator=(ModelStore&&) noexcept = default;
ModelStore::~ModelStore() = default;

ModelStore ModelStore::load(const fs::path& dir) {
  const Api& api = plugin(dir.string() + ": model stores (recognition)");
  pcl_plugin::Store* store = nullptr;
  checked([&](Failure* f) { return api.store_load(f, dir, &store); });
  return ModelStore(std::make_unique<Impl>(&api, store));
}

void ModelStore::write(const fs::path& dir, const ModelStoreInfo& info, const ModelStoreData& data,
                       bool manifest_only) {
  const Api& api = plugin(dir.string() + ": model stores (recognition)");
  checked([&](Failure* f) { return api.store_write(f, dir, info, data, manifest_only); });
}

const ModelStoreInfo& ModelStore::info() const { return *impl_->api->store_info(impl_->store); }
const fs::path& ModelStore::dir() const { return *impl_->api->store_dir(impl_->store); }
int64_t ModelStore::size() const { return impl_->api->store_size(impl_->store); }
const float* ModelStore::signature(int64_t i) const {
  return impl_->api->store_signature(impl_->store, i);
}
int32_t ModelStore::label(int64_t i) const { return impl_->api->store_label(impl_->store, i); }

int32_t ModelStore::classIndex(const std::string& name) const {
  int32_t out = -1;
  checked([&](Failure* f) { return impl_->api->store_class_index(f, impl_->store, name, &out); });
  return out;
}

std::vector<Neighbour> ModelStore::nearest(const float* signature, int k) const {
  std::vector<Neighbour> out;
  checked([&](Failure* f) {
    return impl_->api->store_nearest(f, impl_->store, signature, k, false, &out);
  });
  return out;
}

std::vector<Neighbour> ModelStore::nearestExact(const float* signature, int k) const {
  std::vector<Neighbour> out;
  checked([&](Failure* f) {
    return impl_->api->store_nearest(f, impl_->store, signature, k, true, &out);
  });
  return out;
}

Classification ModelStore::classify(const float* signature, int k, double unknown_distance) const {
  Classification out;
  checked([&](Failure* f) {
    return impl_->api->store_classify(f, impl_->store, signature, k, unknown_distance, &out);
  });
  return out;
}

}  // namespace vantage
