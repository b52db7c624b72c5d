#pragma once
/// @file render_view.h
/// One Kinect frame of a world from a robot's pose, as `vantage render`, the rendered sensor of
/// the simulator, training and Python's Renderer take it: the request checked (RenderOptions,
/// the pose on the world, the camera's tilt), the camera put on its mount, the frame rendered.

#include <Eigen/Geometry>

#include "vantage/core/geometry.h"
#include "vantage/core/sensor_mount.h"
#include "vantage/precompute/depth_camera.h"
#include "vantage/precompute/world.h"

namespace vantage {

/// @param[out] error why not (naming the field), when given.
/// @return whether max_incidence_deg is in (0, 90].
bool isValid(const RenderOptions& o, std::string* error);

struct ViewRequest {
  Pose2 pose;           ///< the robot on the floor
  double tilt_deg = 0;  ///< beyond the mount's pitch
  RenderOptions render;
  /// The floor under the robot from the world (a mount not from a bundle: its floor height is
  /// the world's at the pose, not the mount's).
  bool floor_from_world = false;
};

struct RenderedView {
  RenderedFrame frame;             ///< the cloud in the camera's optical frame
  Eigen::Isometry3d T_map_camera;  ///< where the camera was
  CameraMount mount;               ///< the mount it was on (with the floor it stood on)
};

/// @throws Error naming `pose` when it is not finite or off the world's bounds, `tilt_deg` when
///         the tilt turns the camera past straight down, and as isValid(RenderOptions).
void checkViewRequest(const World& world, const CameraMount& mount, const ViewRequest& v);

/// checkViewRequest, then the frame (renderer: a DepthRenderer of `world`).
RenderedView renderView(const DepthRenderer& renderer, const World& world, const CameraMount& mount,
                        const ViewRequest& v);

}  // namespace vantage
