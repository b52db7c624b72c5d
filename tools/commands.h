#pragma once
// The subcommands of the vantage command line. Each registers its options on the app and returns
// the function that runs it; YAML and argument parsing stay in tools/.
#include <CLI/CLI.hpp>
#include <array>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "vantage/core/error.h"
#include "vantage/precompute/bake.h"
#include "vantage/precompute/map_builder.h"
#include "vantage/precompute/octomap_io.h"
#include "vantage/precompute/scene_objects.h"
#include "vantage/runtime/search.h"

namespace vantage {
class Bundle;
}

namespace vantage::cli {

using Run = std::function<int()>;

Run addMapCommand(CLI::App& app);
Run addInfoCommand(CLI::App& app);
Run addBakeCommand(CLI::App& app);
Run addPlanCommand(CLI::App& app);
Run addSimCommand(CLI::App& app);
Run addExperimentCommand(CLI::App& app);
Run addRenderCommand(CLI::App& app);
Run addObserveCommand(CLI::App& app);
Run addRecognizeCommand(CLI::App& app);
Run addTrainCommand(CLI::App& app);

/// Reads the `map:` section of a config YAML into options (strict: unknown keys are errors).
void applyMapConfig(const std::string& path, MapOptions* options);
nlohmann::json toJson(const MapOptions& o);
/// A map's voxel statistics (MAP.bt.json's `map` section, vantage info --json).
nlohmann::json toJson(const MapStats& s);
/// The `bake:` section of a config YAML.
void applyBakeConfig(const std::string& path, BakeOptions* options);
/// Reads semantics.yaml (strict; validated). @throws Error naming file, line and key.
Semantics readSemantics(const std::string& path);

/// A library error as the command line says it: the option fields it names (Error::options())
/// become this command line's flags ("raise device_memory_mb" → "raise --device-memory-mb").
std::string forCommandLine(const Error& e);

/// A progress printer for long commands (stderr; silent when quiet).
ProgressFn progressPrinter(bool quiet);

/// Parses "X,Y,YAW" (metres, metres, radians), or also "X,Y" when yaw_optional, for option `flag`.
/// @throws Error naming the option and the expected form.
Pose2 parsePoseArg(const std::string& text, const std::string& flag, bool yaw_optional);

/// "X,Y;X,Y;X,Y" (metres) as a polygon of at least 3 corners, for `flag`.
/// @throws Error naming the flag and the expected form.
std::vector<std::array<double, 2>> parsePolygonArg(const std::string& text,
                                                   const std::string& flag);

/// A robot as maps/robots/*.yaml describes it: the camera, its mount (height, pitch, the tilts
/// of a pan/tilt unit or head), the base (radius, speeds) and the time a view takes.
struct RobotProfile {
  std::string name, description, file, sha256;
  kernels::PinholeCamera camera;
  double camera_height_m = 1.0, camera_pitch_down_deg = 20.0;
  std::vector<double> tilts_deg{0.0};
  double robot_radius_m = 0.20;
  RobotOptions motion;
  /// name, file, sha256 and every value, for the records of map, bake, sim and plan.
  nlohmann::json record() const;
  void applyTo(BakeOptions* o) const;
  void applyTo(MapOptions* o) const;
};
/// NAME (maps/robots/NAME.yaml) or a profile file (strict: unknown keys are errors).
/// @throws Error naming the file, line and key, or listing the built-in profiles.
RobotProfile loadRobotProfile(const std::string& name_or_file);
/// The built-in profiles' names (maps/robots/*.yaml).
std::vector<std::string> builtinRobots();

/// Parses "XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX" (metres) for --bounds. @throws Error on anything else.
Aabb parseBounds(const std::string& text);

/// Reads an explored mask (.npy, one uint8 per container cell of a bundle with `cells` cells).
/// @throws Error naming the file, what it holds and what it must hold.
std::vector<uint8_t> readExploredMask(const std::string& path, int64_t cells);
/// Checks, before the work, that an explored mask may be written to `path` (when not empty):
/// an existing explored mask of this bundle is replaced (the loop plan/observe → --explored),
/// any other existing file only with `force`. @throws Error as checkOutput.
void checkMaskOutput(const std::string& path, int64_t cells, bool force);
/// Warns (stderr) when the record of the map a bundle was baked from says that map was made
/// from another world than `world` (silent where the record cannot be found).
void warnIfOtherWorld(const Bundle& b, const std::string& world);
/// The object catalogue (default maps/objects.yaml) with its meshes in `objects_dir` (default
/// $VANTAGE_OBJECTS_DIR, else ../shared/data/objects beside the source tree).
ObjectCatalog loadCatalog(const std::string& catalog, const std::string& objects_dir);
/// The command line as typed, for provenance records.
const std::vector<std::string>& commandLine();
void setCommandLine(int argc, char** argv);

}  // namespace vantage::cli
