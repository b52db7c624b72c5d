#pragma once
/// @file replay.h
/// A recorded depth sequence (TUM RGB-D format, depth_image.h) observed frame by frame on a
/// bundle of a map in the same frame: each frame with the ground-truth pose nearest in time, the
/// explored mask growing as observe() marks cells. What `vantage replay` prints and plots.
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "vantage/perception/depth_image.h"
#include "vantage/perception/observe.h"

namespace vantage {

struct ReplayOptions {
  PinholeIntrinsics intrinsics{517.3, 516.5, 318.6, 255.3};  ///< TUM fr1's Kinect
  double units_per_m = 5000;                                 ///< TUM's depth PNGs
  double max_dt_s = 0.02;  ///< a frame with no pose this near in time is skipped
  int every = 1;           ///< observe every Nth frame
  ObserveOptions observe;
  /// @return "" when usable, else what is wrong (named as the options' fields).
  std::string problem() const;
};

/// One frame of the replay.
struct ReplayFrame {
  double t = 0;
  std::filesystem::path depth;
  std::array<double, 7> pose{};  ///< the nearest ground truth, as read
  double pose_dt_s = 0;          ///< its distance in time from the frame
  bool used = false;             ///< false: no pose within max_dt_s
  int64_t new_cells = 0, points_on_containers = 0;
  std::string problem;     ///< observe()'s, when the frame cannot be right
  double ms = 0;           ///< reading and observing it
  double explored_m2 = 0;  ///< the explored container area after it
};

struct ReplayResult {
  std::vector<ReplayFrame> frames;
  std::vector<uint8_t> explored;  ///< the mask after the last frame
  int64_t used = 0, skipped = 0;
  double largest_dt_s = 0;  ///< of the frames used
};

/// Replays `seq` on `b`; `progress(frames done, frames, explored m²)` after each used frame.
/// @throws Error for bad options, an unreadable frame, or when no frame has a pose near enough.
ReplayResult replayTum(const Bundle& b, const TumSequence& seq, const ReplayOptions& options,
                       const std::function<void(size_t, size_t, double)>& progress = {});

}  // namespace vantage
