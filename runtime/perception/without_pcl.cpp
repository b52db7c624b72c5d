// A build without PCL (-DVANTAGE_WITH_PCL=OFF): observe() works on clouds the caller brings, and
// everything that needs PCL says so, with the fix, instead of being missing at link time.
#include "vantage/core/error.h"
#include "vantage/perception/pcd.h"
#include "vantage/perception/recognize.h"
#include "vantage/perception/segment.h"

namespace vantage {

namespace {
[[noreturn]] void needPcl(const std::string& what) {
  throw Error(what +
              " needs PCL, and this vantage was built without it (VANTAGE_WITH_PCL=OFF); "
              "install libpcl-dev and configure with -DVANTAGE_WITH_PCL=ON");
}
}  // namespace

PointCloud readPcd(const std::filesystem::path& path) {
  needPcl(path.string() + ": reading PCD files");
}

void writePcd(const std::filesystem::path& path, const PointCloud&, PcdEncoding,
              const std::vector<uint32_t>*) {
  needPcl(path.string() + ": writing PCD files");
}

TabletopSegmentation segmentTabletop(const PointCloud&, const SegmentOptions&) {
  needPcl("tabletop segmentation (recognition)");
}

std::vector<float> vfhSignature(const PointCloud&, const std::vector<int32_t>&,
                                const DescriptorOptions&) {
  needPcl("VFH signatures (recognition)");
}

PointCloud accumulateFrames(const std::vector<PointCloud>&, Accumulation, double) {
  needPcl("accumulating frames (recognition)");
}

// The model store's index is FLANN's, which comes with PCL: no store without it. ModelStore
// cannot be constructed here, so its members are never reached.
struct ModelStore::Impl {
  ModelStoreInfo info;
  std::filesystem::path dir;
};
ModelStore::ModelStore(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ModelStore::ModelStore(ModelStore&&) noexcept = default;
ModelStore& ModelStore::operator=(ModelStore&&) noexcept = default;
ModelStore::~ModelStore() = default;
ModelStore ModelStore::load(const std::filesystem::path& dir) {
  needPcl(dir.string() + ": model stores (recognition)");
}
void ModelStore::write(const std::filesystem::path& dir, const ModelStoreInfo&,
                       const ModelStoreData&, bool) {
  needPcl(dir.string() + ": model stores (recognition)");
}
const ModelStoreInfo& ModelStore::info() const { return impl_->info; }
const std::filesystem::path& ModelStore::dir() const { return impl_->dir; }
int64_t ModelStore::size() const { return 0; }
const float* ModelStore::signature(int64_t) const { return nullptr; }
int32_t ModelStore::label(int64_t) const { return -1; }
int32_t ModelStore::classIndex(const std::string& name) const {
  needPcl("class " + name + " (recognition)");
}
std::vector<Neighbour> ModelStore::nearest(const float*, int) const { return {}; }
std::vector<Neighbour> ModelStore::nearestExact(const float*, int) const { return {}; }
Classification ModelStore::classify(const float*, int, double) const { return {}; }

}  // namespace vantage
