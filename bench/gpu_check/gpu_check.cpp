// The standalone GPU check: loads a dense problem exported by `vantage bake --export-grid DIR`,
// runs the cuda backend (and, with --cpu, the CPU executor of the same kernels in the same run),
// compares V with the CPU result shipped in DIR, and prints rays/s. Needs only CMake and nvcc.
// Usage: gpu_check DIR [--runs N] [--cpu | --cpu-only] [--device-memory-mb M]
// --cpu-only checks the export and the CPU executor where no GPU is (CI does).
// Exit: 0 when V equals the CPU result, 1 when it differs, 2 on bad input or no device.
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

#include "vantage/core/error.h"
#include "vantage/densebake/problem.h"
#include "vantage/densebake/problem_io.h"

using namespace vantage;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

/// Pairs in exactly one of a and b.
int64_t mismatches(const CsrPattern& a, const CsrPattern& b) {
  int64_t diff = 0;
  for (int64_t r = 0; r < std::min(a.rows, b.rows); ++r) {
    auto x = a.indices.begin() + a.indptr[r], xe = a.indices.begin() + a.indptr[r + 1];
    auto y = b.indices.begin() + b.indptr[r], ye = b.indices.begin() + b.indptr[r + 1];
    while (x != xe || y != ye) {
      if (y == ye || (x != xe && *x < *y))
        ++diff, ++x;
      else if (x == xe || *y < *x)
        ++diff, ++y;
      else
        ++x, ++y;
    }
  }
  return diff;
}

void report(const char* what, const densebake::RunStats& s, const std::vector<double>& wall,
            const std::vector<double>& kernel) {
  std::cout << std::fixed << std::setprecision(3) << what << " (" << s.device_name
            << "): " << s.tiles << " tile(s), " << s.pairs << " pairs, " << s.rays
            << " rays; median wall " << median(wall) << " s, passes " << median(kernel) << " s; "
            << std::setprecision(1) << s.rays / median(kernel) / 1e6 << " M rays/s (passes), "
            << s.rays / median(wall) / 1e6 << " M rays/s (wall)\n";
}

/// Runs the problem `runs` times on `options`' device and reports; returns the last V.
CsrPattern timed(const char* what, const densebake::Problem& p,
                 const densebake::RunOptions& options, int runs,
                 std::vector<double>* wall_out = nullptr) {
  CsrPattern v;
  densebake::RunStats s;
  std::vector<double> wall, kernel;
  for (int k = 0; k < runs; ++k) {
    v = densebake::computeVisibility(p, options, &s);
    wall.push_back(s.seconds);
    kernel.push_back(s.kernel_seconds);
  }
  report(what, s, wall, kernel);
  if (wall_out) *wall_out = wall;
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help")) {
    std::cerr << "usage: gpu_check DIR [--runs N] [--cpu | --cpu-only] [--device-memory-mb M]\n"
                 "  DIR: written by vantage bake MAP --semantics S -o BUNDLE --export-grid DIR\n";
    return 2;
  }
  int runs = 3;
  bool cpu = false, cpu_only = false;
  double memory_mb = 0;
  for (int i = 2; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--runs") && i + 1 < argc)
      runs = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--cpu"))
      cpu = true;
    else if (!std::strcmp(argv[i], "--cpu-only"))
      cpu_only = true;
    else if (!std::strcmp(argv[i], "--device-memory-mb") && i + 1 < argc)
      memory_mb = std::atof(argv[++i]);
    else {
      std::cerr << "gpu_check: unknown option '" << argv[i] << "' (see --help)\n";
      return 2;
    }
  }
  try {
    CsrPattern expected;
    const densebake::Problem p = densebake::readProblem(argv[1], &expected);
    std::cout << "problem " << argv[1] << ": grid " << p.grid.size[0] << " x " << p.grid.size[1]
              << " x " << p.grid.size[2] << " at " << p.grid.resolution_m << " m, "
              << p.cameras.size() << " positions x " << p.orientations() << " orientations, "
              << p.targets.size() << " cells; expected V " << expected.nnz() << " pairs\n";
    if (cpu_only) {
      const CsrPattern on_cpu = timed("cpu", p, densebake::RunOptions{}, runs);
      const bool same = on_cpu == expected;
      std::cout << (same ? "MATCH" : "MISMATCH") << ": the CPU's V has " << on_cpu.nnz()
                << " pairs, the shipped " << expected.nnz() << "; " << mismatches(on_cpu, expected)
                << " pairs in only one of them\n";
      return same ? 0 : 1;
    }
    std::string why;
    if (!densebake::cudaAvailable(&why)) {
      std::cerr << "gpu_check: " << why << "\n";
      return 2;
    }
    densebake::RunOptions gpu;
    gpu.device = densebake::Device::kCuda;
    gpu.memory_budget_bytes = static_cast<size_t>(memory_mb * 1048576.0);
    std::vector<double> wall, cw;
    const CsrPattern got = timed("cuda", p, gpu, runs, &wall);
    if (cpu) {
      const CsrPattern on_cpu = timed("cpu ", p, densebake::RunOptions{}, runs, &cw);
      std::cout << "cuda / cpu speed-up (wall): " << std::setprecision(1)
                << median(cw) / median(wall) << "x\n";
      if (!(on_cpu == expected))
        std::cout << "note: this machine's CPU result differs from the shipped one in "
                  << mismatches(on_cpu, expected) << " pairs\n";
    }
    const int64_t diff = mismatches(got, expected);
    const bool same = got == expected;
    std::cout << (same ? "MATCH" : "MISMATCH") << ": cuda V has " << got.nnz()
              << " pairs, the CPU's " << expected.nnz() << "; " << diff
              << " pairs in only one of them\n";
    return same ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "gpu_check: " << e.what() << "\n";
    return 2;
  }
}
