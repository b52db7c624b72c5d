#!/usr/bin/env bash
# Configures and builds vantage in ./build (Release, a unity build). Extra arguments go to cmake.
# Where nvcc is found (PATH or /usr/local/cuda/bin), the cuda backend is built too, so that it
# always compiles and links; pass -DVANTAGE_WITH_CUDA=OFF to leave it out.
set -euo pipefail
cd "$(dirname "$0")/.."
cuda=()
if [[ " $* " != *"VANTAGE_WITH_CUDA"* ]]; then
  nvcc_path="$(command -v nvcc || true)"
  [[ -z "$nvcc_path" && -x /usr/local/cuda/bin/nvcc ]] && nvcc_path=/usr/local/cuda/bin/nvcc
  if [[ -n "$nvcc_path" ]]; then
    cuda=(-DVANTAGE_WITH_CUDA=ON "-DCMAKE_CUDA_COMPILER=$nvcc_path")
    echo "build: nvcc at $nvcc_path: building the cuda backend"
  fi
fi
# The Python module builds for .venv's Python (scripts/install-deps.sh makes it, with nanobind).
py=()
if [[ " $* " != *"Python_EXECUTABLE"* && -x .venv/bin/python ]]; then
  py=("-DPython_EXECUTABLE=$PWD/.venv/bin/python")
fi
# A unity build (each target's sources compiled a few at a time, so the heavy headers, PCL, CLI11,
# nlohmann/json, are parsed fewer times): half the compile time from scratch (the compiler runs
# summed to 956 s against 1,988 s on 2 cores; 8 min of wall time). For editing one file at a
# time, -DCMAKE_UNITY_BUILD=OFF recompiles only that file.
unity=()
[[ " $* " == *"CMAKE_UNITY_BUILD"* ]] || unity=(-DCMAKE_UNITY_BUILD=ON)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "${unity[@]}" "${cuda[@]}" "${py[@]}" "$@" > build.log 2>&1 || { cat build.log; exit 1; }
cmake --build build -j"$(nproc)" >> build.log 2>&1 || { tail -50 build.log; exit 1; }
echo "build: ok (log in build.log)"
