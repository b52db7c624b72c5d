// A build without PCL (-DVANTAGE_WITH_PCL=OFF): observe() works on clouds the caller brings, and
// everything that needs PCL says so, with the fix, instead of being missing at link time.
#include "vantage/core/error.h"
#include "vantage/perception/pcd.h"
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

}  // namespace vantage
