#pragma once
/// @file robot_profile.h
/// A robot as maps/robots/*.yaml describes it: the camera, its mount (height, pitch, the tilts of
/// a pan/tilt unit or head), the base (radius, speeds) and the time a view takes. The runtime
/// reads it (a robot-side program, the ROS node, needs its speeds and camera); the bake and the
/// map builder take its camera and radius through vantage::config (applyRobotProfile).
#include <string>
#include <vector>

#include "vantage/kernels/camera.h"
#include "vantage/runtime/search.h"

namespace vantage {

struct RobotProfile {
  std::string name;         ///< the file's stem unless the profile names itself
  std::string description;  ///< for people
  std::string file;         ///< the profile file read
  std::string sha256;       ///< of that file
  kernels::PinholeCamera camera;
  double camera_height_m = 1.0;         ///< optical centre above the floor
  double camera_pitch_down_deg = 20.0;  ///< below the horizon
  std::vector<double> tilts_deg{0.0};   ///< the tilt settings added to the pitch
  double robot_radius_m = 0.20;
  RobotOptions motion;  ///< speeds, tilt speed and dwell

  /// @param[out] error why the profile cannot be used, naming the field (as a bake's options
  ///             name it: camera_height_m, tilts_deg, v_lin_mps). @return whether it can.
  bool isValid(std::string* error) const;
  /// name, file, sha256 and every value, as a compact JSON object (text), for the records of
  /// map, bake, sim and plan.
  std::string record() const;
};

/// Reads a robot profile: NAME (a built-in profile, maps/robots/NAME.yaml) or a profile file
/// (a path, or a name ending in .yaml or .yml). Strict: unknown keys are errors.
/// @throws Error naming the file, line and key; for a NAME that is no built-in profile, listing
///         them, with the option field `robot_profile` (Error::options()) at the start.
RobotProfile loadRobotProfile(const std::string& name_or_file);

/// The built-in profiles' names (maps/robots/*.yaml), sorted.
std::vector<std::string> builtinRobots();

/// What a front end warns when it drives bundle `b` with robot profile `profile_name` but the
/// bundle was baked for another robot (or without a profile): the profile sets only the motion,
/// V assumed the other camera. The option field `robot_profile` is named in it (Error's
/// convention: each front end spells it its own way). "" when the bundle was baked for it.
std::string otherRobotWarning(const Bundle& b, const std::string& profile_name);

}  // namespace vantage
