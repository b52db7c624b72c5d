// The plugin side of pcl_plugin.h: the table over vantage::perception's PCL functions, each call
// guarded so that nothing it throws leaves the plugin.
#include <new>

#include "pcl_plugin.h"
#include "vantage/core/error.h"

namespace vantage::pcl_plugin {

struct Store {
  ModelStore store;
};

namespace {

template <typename F>
bool guarded(Failure* failure, F&& body) {
  try {
    body();
    return true;
  } catch (const Error& e) {
    *failure = {Failure::Kind::kError, e.what(), e.options()};
  } catch (const std::bad_alloc&) {
    *failure = {Failure::Kind::kOutOfMemory, {}, {}};
  } catch (const std::exception& e) {
    *failure = {Failure::Kind::kOther, e.what(), {}};
  } catch (...) {
    *failure = {Failure::Kind::kOther, "an exception that is not a std::exception", {}};
  }
  return false;
}

const Api kApi = {
    kVersion,
    sizeof(Api),
    VANTAGE_VERSION,
    [](Failure* f, const std::filesystem::path& path, PointCloud* out) {
      return guarded(f, [&] { *out = readPcd(path); });
    },
    [](Failure* f, const std::filesystem::path& path, const PointCloud& cloud, PcdEncoding e,
       const std::vector<uint32_t>* rgb) {
      return guarded(f, [&] { writePcd(path, cloud, e, rgb); });
    },
    [](Failure* f, const PointCloud& cloud, const SegmentOptions& o, TabletopSegmentation* out) {
      return guarded(f, [&] { *out = segmentTabletop(cloud, o); });
    },
    [](Failure* f, const PointCloud& cloud, const std::vector<int32_t>& indices,
       const DescriptorOptions& o, std::vector<float>* out) {
      return guarded(f, [&] { *out = vfhSignature(cloud, indices, o); });
    },
    [](Failure* f, const std::vector<PointCloud>& frames, Accumulation mode, double voxel_m,
       PointCloud* out) {
      return guarded(f, [&] { *out = accumulateFrames(frames, mode, voxel_m); });
    },
    [](Failure* f, const std::filesystem::path& dir, Store** out) {
      return guarded(f, [&] { *out = new Store{ModelStore::load(dir)}; });
    },
    [](Store* s) { delete s; },
    [](Failure* f, const std::filesystem::path& dir, const ModelStoreInfo& info,
       const ModelStoreData& data, bool manifest_only) {
      return guarded(f, [&] { ModelStore::write(dir, info, data, manifest_only); });
    },
    [](const Store* s) { return &s->store.info(); },
    [](const Store* s) { return &s->store.dir(); },
    [](const Store* s) { return s->store.size(); },
    [](const Store* s, int64_t i) { return s->store.signature(i); },
    [](const Store* s, int64_t i) { return s->store.label(i); },
    [](Failure* f, const Store* s, const std::string& name, int32_t* out) {
      return guarded(f, [&] { *out = s->store.classIndex(name); });
    },
    [](Failure* f, const Store* s, const float* signature, int k, bool exact,
       std::vector<Neighbour>* out) {
      return guarded(f, [&] {
        *out = exact ? s->store.nearestExact(signature, k) : s->store.nearest(signature, k);
      });
    },
    [](Failure* f, const Store* s, const float* signature, int k, double unknown_distance,
       Classification* out) {
      return guarded(f, [&] { *out = s->store.classify(signature, k, unknown_distance); });
    },
};

}  // namespace
}  // namespace vantage::pcl_plugin

extern "C" __attribute__((visibility("default"))) const vantage::pcl_plugin::Api*
vantage_pcl_plugin_api() {
  return &vantage::pcl_plugin::kApi;
}
