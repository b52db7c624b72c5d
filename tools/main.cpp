// vantage: one command line, a subcommand per stage. Errors become one line and exit code 1
// (2 for a bad command line).
#include <iostream>

#include "commands.h"
#include "vantage/core/error.h"
#include "vantage/core/memory.h"

int main(int argc, char** argv) {
  vantage::cli::setCommandLine(argc, argv);
  CLI::App app{
      "vantage: find objects fast with a depth camera on a mobile robot.\n"
      "Stages: map (world -> OctoMap), bake (map -> bundle), plan (next best view), sim (one "
      "search),\n"
      "experiment (the paper's comparison), render (a depth frame), observe (explored cells from a "
      "cloud),\n"
      "replay (a recorded depth sequence), train (a recognition model store), recognize (objects "
      "in "
      "a cloud), info (describe a world, map, bundle or model store)."};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(VANTAGE_VERSION));
  const vantage::cli::Run run_map = vantage::cli::addMapCommand(app);
  const vantage::cli::Run run_info = vantage::cli::addInfoCommand(app);
  const vantage::cli::Run run_bake = vantage::cli::addBakeCommand(app);
  const vantage::cli::Run run_plan = vantage::cli::addPlanCommand(app);
  const vantage::cli::Run run_sim = vantage::cli::addSimCommand(app);
  const vantage::cli::Run run_experiment = vantage::cli::addExperimentCommand(app);
  const vantage::cli::Run run_render = vantage::cli::addRenderCommand(app);
  const vantage::cli::Run run_observe = vantage::cli::addObserveCommand(app);
  const vantage::cli::Run run_replay = vantage::cli::addReplayCommand(app);
  const vantage::cli::Run run_recognize = vantage::cli::addRecognizeCommand(app);
  const vantage::cli::Run run_train = vantage::cli::addTrainCommand(app);
  double max_memory_mb = 0;
  app.add_option("--max-memory-mb", max_memory_mb,
                 "refuse inputs whose grids and buffers need more than this (MiB; default: the "
                 "memory this machine has available; also VANTAGE_MAX_MEMORY_MB)")
      ->check(CLI::PositiveNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string sub;
    for (const auto* s : app.get_subcommands()) sub = " " + s->get_name();
    std::cerr << "vantage: error: " << vantage::printable(e.what(), 400) << " (see 'vantage" << sub
              << " --help')\n";
    return 2;
  }
  // An empty value ('' from a script's unset variable) names no file, class or number: say so
  // before any work, not after it (`-o ''` once computed a bake, then could not write it).
  for (const CLI::App* sub : app.get_subcommands())
    for (const CLI::Option* opt : sub->get_options())
      for (const std::string& value : opt->results())
        if (value.empty()) {
          std::cerr << "vantage: error: " << opt->get_name()
                    << ": needs a value, got '' (see 'vantage " << sub->get_name() << " --help')\n";
          return 2;
        }
  if (max_memory_mb > 0)
    vantage::setMemoryLimitBytes(static_cast<uint64_t>(max_memory_mb * 1048576.0));
  try {
    if (app.got_subcommand("map")) return run_map();
    if (app.got_subcommand("info")) return run_info();
    if (app.got_subcommand("bake")) return run_bake();
    if (app.got_subcommand("plan")) return run_plan();
    if (app.got_subcommand("sim")) return run_sim();
    if (app.got_subcommand("experiment")) return run_experiment();
    if (app.got_subcommand("render")) return run_render();
    if (app.got_subcommand("observe")) return run_observe();
    if (app.got_subcommand("replay")) return run_replay();
    if (app.got_subcommand("recognize")) return run_recognize();
    if (app.got_subcommand("train")) return run_train();
  } catch (const vantage::Error& e) {
    std::cerr << "vantage: error: " << vantage::cli::forCommandLine(e) << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    // Large allocations are checked against the memory first (vantage/core/memory.h): this is
    // one that was not, or memory another process took meanwhile.
    std::cerr << "vantage: error: out of memory: the input needs more memory than this machine "
                 "has; check its sizes, or use a machine with more memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "vantage: internal error: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
