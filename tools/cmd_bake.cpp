// vantage bake MAP.bt --semantics S.yaml -o BUNDLE: the offline stage (paper §3-4).
#include <octomap/OcTree.h>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "commands.h"
#include "mpi_shard.h"
#include "vantage/config/config.h"
#include "vantage/config/semantics.h"
#include "vantage/core/atomic_write.h"
#include "vantage/core/error.h"
#include "vantage/core/hash.h"
#include "vantage/densebake/problem_io.h"
#include "vantage/precompute/bundle_writer.h"
#include "vantage/precompute/octomap_io.h"
#include "vantage/runtime/bundle.h"

namespace vantage::cli {

namespace fs = std::filesystem;

namespace {

struct BakeArgs {
  std::string map, semantics, config, output, object, export_grid, robot;
  std::vector<std::string> starts;
  std::optional<std::string> backend;
  std::optional<int> yaws, pixel_step;
  std::optional<double> stride, device_memory_mb;
  bool unknown_free = false, force = false, quiet = false, mpi = false;
};

/// The bake's options: a robot profile first; a config file and the flags override it.
BakeOptions bakeOptionsOf(const BakeArgs& a) {
  BakeOptions o;
  // A robot profile first; a config file and the flags override it.
  if (!a.robot.empty()) config::applyRobotProfile(loadRobotProfile(a.robot), &o);
  if (!a.config.empty()) config::applyBakeConfig(a.config, &o);
  if (a.backend) o.backend = parseBackend(*a.backend);
  if (a.yaws) o.yaws = *a.yaws;
  if (a.pixel_step) o.pixel_step = *a.pixel_step;
  if (a.stride) o.viewpoint_stride_m = *a.stride;
  if (a.device_memory_mb) o.device_memory_mb = *a.device_memory_mb;
  if (a.unknown_free) o.unknown_occludes = false;
  o.object = a.object;
  for (const auto& s : a.starts) {
    const Pose2 p = parsePoseArg(s, "--start", true);
    o.start_positions_m.push_back({p.x_m, p.y_m});
  }
  std::string why;
  if (!o.isValid(&why)) throw Error("invalid bake option: " + why);
  return o;
}

/// --export-grid: the dense problem as the cpu-dda and cuda backends see it, with V from the CPU
/// (the map is read again: this diagnostic is rare and the bake keeps no copy).
void exportDenseProblem(const BakeArgs& a, const BakeOptions& o, const BakeResult& r) {
  const VoxelMap map = VoxelMap::fromOcTree(*readOctoMap(a.map));
  BakeOptions used = o;
  used.floor_height_m = r.floor_height_m;
  const densebake::Problem p = denseProblem(map, r.containers.targets, r.viewpoints, used);
  CsrPattern expected;
  densebake::RunStats st;
  if (o.backend == Backend::kCpuDda) {
    expected = r.visibility;
  } else {
    expected = densebake::computeVisibility(p, densebake::RunOptions{}, &st);
  }
  std::ostringstream prov;
  prov << "command "
       << nlohmann::json(commandLine())
              .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)
       << "\nvantage_version " << VANTAGE_VERSION << "\nmap " << a.map << " sha256 "
       << sha256File(a.map) << "\nsemantics " << a.semantics << " sha256 "
       << sha256File(a.semantics) << "\nexpected V from cpu-dda on "
       << (st.device_name.empty() ? "cpu" : st.device_name) << "\noptions " << optionsRecord(used);
  densebake::writeProblem(a.export_grid, p, expected, prov.str(), a.force);
  std::cout << "exported the dense problem to " << a.export_grid << " ("
            << p.occupied.size() * 16 / 1048576.0 << " MiB of brick words; V " << expected.nnz()
            << " pairs); check a GPU with bench/gpu_check\n";
}

/// What the bake found and made: floor, containers, coverage ceiling and its causes, V, ranks.
void printBakeReport(const BakeOptions& o, BakeResult& r, const MpiSession* mpi) {
  std::cout << std::fixed << std::setprecision(2);
  std::cout << "floor at z = " << r.floor_height_m << " m; containers ("
            << r.containers.containers.size() << ", " << r.containers.total_area_m2
            << " m² in all, heights above the floor):\n";
  for (const auto& c : r.containers.containers)
    std::cout << "  " << std::setw(3) << c.id << " " << std::left << std::setw(14) << c.cls
              << std::right << " " << std::setw(6) << c.area_m2 << " m² at " << c.height_m << " m"
              << (c.hand_given ? " (hand-given)" : "") << "\n";
  const CoverageReport& cov = r.coverage;
  std::cout << "coverage ceiling: " << std::setprecision(1) << 100 * cov.ceiling()
            << "% of the container area (" << std::setprecision(2) << cov.visible * cov.cell_area_m2
            << " of " << cov.cells * cov.cell_area_m2 << " m²) is seen from " << cov.region << " ("
            << cov.positions_reachable << " of " << cov.positions << " positions)\n";
  const std::vector<std::string> advice = cov.advice(o);
  for (const auto& line : advice)
    std::cout << "  never seen: " << forCommandLine(Error(line, CoverageReport::adviceOptions()))
              << "\n";
  if (cov.ceiling() < 0.8 && !advice.empty())
    std::cerr << "[vantage] warning: " << std::fixed << std::setprecision(0)
              << 100 * (1 - cov.ceiling())
              << "% of the container area can never be seen; biggest cause: "
              << forCommandLine(Error(advice.front(), CoverageReport::adviceOptions()))
              << (advice.size() > 1 ? "; then " + forCommandLine(Error(
                                                      advice[1], CoverageReport::adviceOptions()))
                                    : std::string())
              << " (camera and mount options: a --robot profile or a --config bake: section)\n";
  const auto& vs = r.visibility_stats;
  std::cout << "viewpoints: " << r.viewpoints.positions.size() << " positions x "
            << r.viewpoints.orientations() << " orientations; V: " << r.visibility.nnz()
            << " (viewpoint, cell) pairs seen; " << vs.rays / 1e6 << " M rays ("
            << backendName(o.backend) << ", " << (vs.seconds > 0 ? vs.rays / vs.seconds / 1e6 : 0.0)
            << " M rays/s";
  if (vs.rays_skipped > 0)
    std::cout << "; " << vs.rays_skipped / 1e6 << " M more segments known clear, not walked";
  std::cout << ")\n";
  if (mpi && mpi->ranks() > 1)
    std::cout << "sharded over " << mpi->ranks()
              << " MPI ranks (rank 0's share: " << std::setprecision(2) << r.seconds["visibility"]
              << " s of rays, merge " << r.seconds["merge"] << " s)\n";
}

int runBake(const BakeArgs& a, const MpiSession* mpi) {
  const int rank = mpi ? mpi->rank() : 0;
  const BakeOptions o = bakeOptionsOf(a);
  // Check the outputs before the long work (bakeFiles checks the bundle's).
  if (!a.export_grid.empty())
    checkOutput(a.export_grid, a.force,
                [](const fs::path& p) { return densebake::isProblemFolder(p); });
  if (o.start_positions_m.empty() && rank == 0) {
    const MapRecord record = readMapRecord(a.map);  // where the start poses come from
    if (!record.problem.empty())
      std::cerr << "[vantage] warning: " << record.problem
                << "; the coverage ceiling is taken from the largest region instead of the "
                   "world's start poses\n";
  }
  const auto t0 = std::chrono::steady_clock::now();
  BakeFiles files;
  files.map = a.map;
  files.semantics = a.semantics;
  files.out = a.output;
  files.overwrite = a.force;
  files.command = commandLine();
  files.read_back = Bundle::readBack;
  BakeShard shard;
  if (mpi) {
    shard = mpi->shard();
    files.shard = &shard;
  }
  const bool quiet = a.quiet || rank != 0;  // one progress display: rank 0's
  if (!quiet)
    files.on_map_loaded = [&](const VoxelMap& map, double load_s) {
      const auto& g = map.grid();
      std::cerr << "[vantage] map " << a.map << ": " << g.size[0] << " x " << g.size[1] << " x "
                << g.size[2] << " voxels at " << g.resolution_m << " m (" << std::fixed
                << std::setprecision(2) << load_s << " s)\n";
    };
  const fs::path out(a.output);
  BakeResult r = bakeFiles(files, config::readSemantics(a.semantics), o, progressPrinter(quiet));
  if (!r.complete) return 0;  // a rank > 0: its rows went to rank 0
  if (!a.export_grid.empty()) exportDenseProblem(a, o, r);
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  printBakeReport(o, r, mpi);
  std::cout << "wrote " << out.string() << " in " << total << " s; heatmaps: " << out.string()
            << "/heatmap_fused.png and heatmap_o*.png\n";
  return 0;
}

/// With --mpi: the bake on every rank; a rank's error ends the job (the others would wait for its
/// rows forever), after rank 0 (or the failing rank, naming itself) said what is wrong.
int runBakeCommand(const BakeArgs& a) {
  if (!a.mpi) return runBake(a, nullptr);
  const MpiSession mpi;
  const auto fail = [&](const std::string& what) {
    // One write a line: the ranks share the terminal, and pieces of their lines would mix.
    const std::string line =
        "vantage: " + what +
        (mpi.rank() ? " (rank " + std::to_string(mpi.rank()) + ")" : std::string()) + "\n";
    std::cerr << line << std::flush;
    mpi.abort(1);
  };
  try {
    return runBake(a, &mpi);
  } catch (const Error& e) {
    fail("error: " + forCommandLine(e));
  } catch (const std::bad_alloc&) {
    fail("error: out of memory: the input needs more memory than this machine has");
  } catch (const std::exception& e) {
    fail("internal error: " + printable(e.what()));
  }
  return 1;
}

}  // namespace

Run addBakeCommand(CLI::App& app) {
  auto a = std::make_shared<BakeArgs>();
  CLI::App* c = app.add_subcommand(
      "bake",
      "From a 3D map: container surfaces, the potential location map, viewpoints, which container "
      "cells each viewpoint sees (V) and the viewpoint strengths, written as one bundle folder.");
  c->add_option("map", a->map, "OctoMap (.bt/.ot)")->required();
  c->add_option("--semantics", a->semantics, "semantics.yaml: container classes and objects")
      ->required();
  c->add_option("-o,--output", a->output, "bundle folder to write")->required();
  c->add_option("--config", a->config, "YAML config; its 'bake:' section sets options")
      ->check(CLI::ExistingFile);
  c->add_option("--robot", a->robot,
                "robot profile: a name in maps/robots (turtlebot2_kinect, fetch_head, "
                "pan_tilt_kinect) or a profile file; sets the camera, its mount and tilts and the "
                "robot radius (--config and the flags override it)");
  c->add_option("--object", a->object, "only containers of this object's classes");
  c->add_option("--start", a->starts,
                "X,Y: where searches start, for the coverage ceiling's reachable region "
                "(repeatable; default: the start poses in MAP.bt.json, else the largest "
                "navigable region)");
  c->add_option("--backend", a->backend,
                "embree (target-centric, default), embree-pixel, cpu-dda "
                "(the kernels' DDA), cuda (the same kernels on an NVIDIA GPU) or reference "
                "(OctoMap castRay; slow)");
  c->add_option("--yaws", a->yaws, "orientations K (default 8)");
  c->add_option("--viewpoint-stride", a->stride, "viewpoint grid spacing in m (default 0.10)");
  c->add_option("--device-memory-mb", a->device_memory_mb,
                "cpu-dda, cuda: memory one tile may use (default: 1 GiB on the CPU, 80% of the "
                "free GPU memory)");
  c->add_option("--export-grid", a->export_grid,
                "also write the dense problem (grid, cameras, cells, CPU result) to this folder "
                "for bench/gpu_check");
  c->add_option("--pixel-step", a->pixel_step, "embree-pixel: every n-th pixel (default 1)");
  c->add_flag("--unknown-free", a->unknown_free, "unknown space does not occlude");
  c->add_flag("--force", a->force, "replace an existing bundle");
  c->add_flag("-q,--quiet", a->quiet, "no progress on stderr");
  c->add_flag("--mpi", a->mpi,
              "share the bake out over the ranks of an MPI job (mpirun -np N vantage bake ... "
              "--mpi): each rank computes V for its run of positions with the backend chosen, "
              "rank 0 merges the rows (V identical to one process's) and writes the bundle");
  return [a]() { return runBakeCommand(*a); };
}

}  // namespace vantage::cli
