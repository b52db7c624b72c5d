#include "vantage/sim/rendered_sensor.h"

#include <chrono>

namespace vantage::sim {

RenderedSensor::RenderedSensor(const Bundle& b, const World& world, const RenderOptions& render,
                               const ObserveOptions& observe)
    : b_(&b), renderer_(world), observer_(b, observe), render_(render) {}

RenderedFrame RenderedSensor::frame(int64_t viewpoint, uint64_t repeat) const {
  RenderOptions ro = render_;
  ro.noise.seed = mixSeed(render_.noise.seed, static_cast<uint64_t>(viewpoint));
  if (repeat > 0) ro.noise.seed = mixSeed(ro.noise.seed, repeat);
  return renderer_.render(b_->manifest.camera.camera, b_->cameraPose(viewpoint), ro);
}

Observation RenderedSensor::observeViewpoint(int64_t viewpoint, RenderedFrame* out) {
  using clock = std::chrono::steady_clock;
  // Each viewpoint's frame has its own seed, so an episode's noise does not depend on what ran
  // before it (policies compare under the same noise, and one episode reruns alone).
  const Eigen::Isometry3d T = b_->cameraPose(viewpoint);
  const auto t0 = clock::now();
  RenderedFrame f = frame(viewpoint, 0);
  const auto t1 = clock::now();
  Observation o = observer_.observe(f.cloud, T, {});
  const auto t2 = clock::now();
  ++frames_;
  render_s_ += std::chrono::duration<double>(t1 - t0).count();
  observe_s_ += std::chrono::duration<double>(t2 - t1).count();
  if (out) *out = std::move(f);
  return o;
}

std::vector<int32_t> RenderedSensor::see(int64_t viewpoint) {
  return observeViewpoint(viewpoint).seen_cells;
}

}  // namespace vantage::sim
