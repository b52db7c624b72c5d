#pragma once
// The subcommands of the vantage command line. Each registers its options on the app and returns
// the function that runs it; argument parsing and printing stay in tools/, the configs, semantics
// and robot profiles they read are vantage::config's and the runtime's.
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
#include "vantage/runtime/prior.h"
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
Run addReplayCommand(CLI::App& app);
Run addRecognizeCommand(CLI::App& app);
Run addTrainCommand(CLI::App& app);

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

/// Parses "XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX" (metres) for --bounds. @throws Error on anything else.
Aabb parseBounds(const std::string& text);

/// Warns (stderr) when the record of the map a bundle was baked from says that map was made
/// from another world than `world` (config::otherWorldWarning; silent where the record cannot be
/// found).
void warnIfOtherWorld(const Bundle& b, const std::string& world);
/// Where the object is believed to be: --object NAME (its weights in --semantics), --prior
/// FILE.npy (one weight per container cell), or neither (the bundle's own prior).
struct PriorArgs {
  std::string object, prior, semantics;
};
void addPriorOptions(CLI::App* c, PriorArgs* a);
/// The prior the args ask for; an empty mass (the bundle's) when they ask for none.
/// @throws Error naming the flag (both given, an unknown object, a file that does not fit).
Prior priorFor(const Bundle& b, const PriorArgs& a);

/// The check of a --seed flag: a whole number 0 to 2^64 − 1, in decimal (CLI11's own number
/// checks let 2^64 wrap and name a 309-digit range for -1).
CLI::Validator seedValidator();
/// An option naming a folder that must exist (--model-path DIR): "'DIR' does not exist".
CLI::Validator folderValidator();

/// The command line as typed, for provenance records.
const std::vector<std::string>& commandLine();
/// What every output's record starts with: vantage's version, the command line, the time (UTC).
nlohmann::json outputRecord();
void setCommandLine(int argc, char** argv);

}  // namespace vantage::cli
