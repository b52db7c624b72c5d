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
#include "vantage/perception/recognize_in_map.h"

namespace vantage {

struct ReplayOptions {
  PinholeIntrinsics intrinsics{517.3, 516.5, 318.6, 255.3};  ///< TUM fr1's Kinect
  double units_per_m = 5000;                                 ///< TUM's depth PNGs
  double max_dt_s = 0.02;  ///< a frame with no pose this near in time is skipped
  int every = 1;           ///< observe every Nth frame
  ObserveOptions observe;
  /// With a model store: every frame used is recognised too (recognizeInMap), each cluster's
  /// class and map position recorded; `find` (a class of the store, or ""): the replay stops at
  /// the first frame that shows it, as a search does.
  const ModelStore* store = nullptr;
  std::string find;
  MapRecognitionOptions recognition;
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
  /// With a store: what each cluster was taken for, in the map frame.
  struct Detection {
    Classification classification;
    Eigen::Vector3d position_map = Eigen::Vector3d::Zero();
    int64_t points = 0;
  };
  std::vector<Detection> detections;
  double recognition_ms = 0;
};

struct ReplayResult {
  std::vector<ReplayFrame> frames;
  std::vector<uint8_t> explored;  ///< the mask after the last frame
  int64_t used = 0, skipped = 0;
  double largest_dt_s = 0;  ///< of the frames used
  /// With options.find: the frame (index into frames) that first showed the class, or −1.
  int64_t found_frame = -1;
};

/// Replays `seq` on `b`; `progress(frames done, frames, explored m²)` after each used frame.
/// @throws Error for bad options (a `find` that is not a class of the store), an unreadable
///         frame, or when no frame has a pose near enough.
ReplayResult replayTum(const Bundle& b, const TumSequence& seq, const ReplayOptions& options,
                       const std::function<void(size_t, size_t, double)>& progress = {});

}  // namespace vantage
