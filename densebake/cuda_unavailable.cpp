// A build without CUDA (VANTAGE_WITH_CUDA=OFF): the cuda backend says how to get it.
#include "executor.h"
#include "vantage/core/error.h"

namespace vantage::densebake {

namespace {
constexpr const char* kHowTo =
    "this vantage was built without CUDA: rebuild with ./scripts/build.sh -DVANTAGE_WITH_CUDA=ON "
    "(needs nvcc from the CUDA toolkit), or set backend to embree (fastest on the CPU) or cpu-dda "
    "(the same kernels on the CPU)";
}

bool cudaAvailable(std::string* why) {
  if (why) *why = kHowTo;
  return false;
}

namespace detail {
CsrPattern runTileCuda(const Problem&, const WorkList&, size_t, RunStats*) {
  throw Error(kHowTo, {"backend"});
}
size_t cudaFreeBytes(std::string*) { throw Error(kHowTo, {"backend"}); }
}  // namespace detail

}  // namespace vantage::densebake
