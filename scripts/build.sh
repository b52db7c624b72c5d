#!/usr/bin/env bash
# Configures and builds vantage in ./build (Release). Extra arguments go to cmake.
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
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "${cuda[@]}" "${py[@]}" "$@" > build.log 2>&1 || { cat build.log; exit 1; }
cmake --build build -j"$(nproc)" >> build.log 2>&1 || { tail -50 build.log; exit 1; }
echo "build: ok (log in build.log)"
