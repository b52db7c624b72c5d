#pragma once
// The rendered sensor of the simulator: at each view, render a depth frame of the world with the
// bake's camera and update the explored mask by observe() (paper §4.3), instead of taking the
// bake's row of V.
#include <cstdint>
#include <vector>

#include "vantage/perception/observe.h"
#include "vantage/precompute/depth_camera.h"
#include "vantage/sim/sim.h"

namespace vantage::sim {

class RenderedSensor {
 public:
  /// `world` must outlive the sensor; the bundle should be baked from a map of it.
  RenderedSensor(const Bundle& b, const World& world, const RenderOptions& render,
                 const ObserveOptions& observe = {});
  /// Renders viewpoint v's frame (its noise seeded from the options' seed and v) and observes it.
  std::vector<int32_t> see(int64_t viewpoint);
  /// As a simulator sensor (this object must outlive it).
  Sensor sensor() {
    return [this](int64_t v) { return see(v); };
  }
  /// Another frame at viewpoint v, as the camera gives it a moment later (repeat ≥ 1: its own
  /// noise; repeat 0 is the frame observeViewpoint renders).
  RenderedFrame frame(int64_t viewpoint, uint64_t repeat) const;
  /// The frame of viewpoint v and what observe() makes of it (explored: none).
  Observation observeViewpoint(int64_t viewpoint, RenderedFrame* frame = nullptr);
  int64_t frames() const { return frames_; }
  double renderSeconds() const { return render_s_; }
  double observeSeconds() const { return observe_s_; }

 private:
  const Bundle* b_;
  DepthRenderer renderer_;
  CloudObserver observer_;
  RenderOptions render_;
  int64_t frames_ = 0;
  double render_s_ = 0, observe_s_ = 0;
};

}  // namespace vantage::sim
