#pragma once
/// @file depth_image.h
/// Depth images as observe() takes them (a cloud through a pinhole), and recorded sequences in
/// the TUM RGB-D format: `depth.txt` (timestamp, image), `groundtruth.txt` (timestamp, the
/// optical frame's pose in the world: tx ty tz qx qy qz qw), poses matched by nearest timestamp.
#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "vantage/core/image.h"
#include "vantage/core/point_cloud.h"

namespace vantage {

/// Pinhole intrinsics in pixels (distortion ignored).
struct PinholeIntrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  /// @return "" when usable for a `width` × `height` image, else what is wrong.
  std::string problem(int width, int height) const;
};

/// The image back-projected: an organized cloud in the optical frame (x right, y down, z
/// forward), NaN where a pixel is 0 (no return); depth = value / units_per_m. VIEWPOINT identity.
PointCloud depthToCloud(const GrayImage& depth, const PinholeIntrinsics& k, double units_per_m);

/// A depth frame from a 16-bit PNG, checked against the intrinsics, back-projected
/// (depthToCloud). @throws Error naming the file (8 bits, not a PNG, intrinsics that do not fit).
PointCloud readDepthCloud(const std::filesystem::path& png, const PinholeIntrinsics& k,
                          double units_per_m);

/// A pose from TX,TY,TZ,QX,QY,QZ,QW (TUM's order). @throws Error when the quaternion is not a
/// rotation (norm off 1 by more than 1e-3) or a value is not finite.
Eigen::Isometry3d poseFromTum(const std::array<double, 7>& v);

/// A recorded sequence in TUM's format.
struct TumSequence {
  struct Frame {
    double t = 0;
    std::filesystem::path depth;  ///< the image, resolved against the sequence folder
  };
  struct Pose {
    double t = 0;
    std::array<double, 7> tum{};  ///< tx ty tz qx qy qz qw, as read
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  };
  std::vector<Frame> frames;  ///< in depth.txt's order (timestamps increasing)
  std::vector<Pose> poses;    ///< in groundtruth.txt's order (timestamps increasing)
  /// The pose nearest in time to `t` (poses must not be empty); *dt_s = |its t − t|.
  const Pose& nearest(double t, double* dt_s) const;
};

/// Reads DIR/depth.txt and DIR/groundtruth.txt ('#' lines are comments). Each line is checked
/// (numbers, finite, a unit quaternion, timestamps increasing, an image name inside DIR that
/// exists); at most 10 million lines each.
/// @throws Error naming the file and line.
TumSequence readTumSequence(const std::filesystem::path& dir);

}  // namespace vantage
