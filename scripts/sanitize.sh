#!/usr/bin/env bash
# The sanitizer build and its checks (tests/fuzz/README.md):
#   1. configures build-sanitize with clang, -DVANTAGE_SANITIZE=ON (ASan + UBSan + libFuzzer's
#      coverage on every target), RelWithDebInfo at -O1 -gline-tables-only (fast to build, stack
#      traces with file:line), a unity build (each target's sources compiled as a few files, so
#      the heavy headers are parsed fewer times), no benchmarks, ROS, Python, CUDA or MPI;
#   2. builds it;
#   3. runs every libFuzzer target fuzz_NAME for $FUZZ_SECONDS (default 60) seconds on a copy of
#      tests/fuzz/corpus/NAME (the committed corpus never grows here), printing its executions
#      and crashes; a crash (or leak, timeout, out-of-memory) fails the script, naming the input;
#   4. runs ctest in build-sanitize under ASan/UBSan (extra arguments go to ctest).
# Environment: FUZZ_SECONDS (60), FUZZ_TARGETS (names, default all), FUZZ_KEEP_GOING=1 (fork mode:
# keep fuzzing after a crash, collecting every crashing input), FUZZ_OUT (where corpora copies and
# crashing inputs go; default a temporary folder, kept when something crashed),
# SANITIZE_BUILD_DIR (build-sanitize), SANITIZE_CTEST_EXCLUDE (a ctest -E regex; default: the
# test that builds a consumer without sanitizers, see below), SKIP_FUZZ=1, SKIP_CTEST=1.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
build=${SANITIZE_BUILD_DIR:-build-sanitize}
seconds=${FUZZ_SECONDS:-60}
jobs=$(nproc)
# install_consumer links an uninstrumented (gcc) consumer against the sanitized static libraries,
# which cannot link.
exclude=${SANITIZE_CTEST_EXCLUDE-^(install_consumer)$}

# Third-party leaks vantage cannot free (tests/fuzz/lsan.supp says which and why).
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/tests/fuzz/lsan.supp}

command -v clang++ > /dev/null || { echo "sanitize: clang++ is not installed (apt-get install clang libclang-rt-dev)" >&2; exit 2; }
timings=()
phase_start=0
start() { phase_start=$(date +%s); echo "== sanitize: $1"; }
done_phase() {
  local t=$(( $(date +%s) - phase_start ))
  timings+=("$(printf '%-28s %6d s' "$1" "$t")")
  echo "== sanitize: $1 took ${t} s"
}

start "configure ($build)"
generator=()
command -v ninja > /dev/null && generator=(-G Ninja)
mkdir -p "$build"
if ! cmake -S . -B "$build" "${generator[@]}" \
    -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DVANTAGE_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_UNITY_BUILD=ON \
    "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only -DNDEBUG" \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only -DNDEBUG" \
    -DVANTAGE_BUILD_TESTS=ON -DVANTAGE_BUILD_BENCH=OFF -DVANTAGE_WITH_ROS=OFF \
    -DVANTAGE_WITH_PYTHON=OFF -DVANTAGE_WITH_CUDA=OFF -DVANTAGE_WITH_MPI=OFF > "$build/sanitize-configure.log" 2>&1; then
  cat "$build/sanitize-configure.log"
  exit 1
fi
done_phase configure

start "build (-j$jobs)"
if ! cmake --build "$build" -j"$jobs" > "$build/sanitize-build.log" 2>&1; then
  tail -60 "$build/sanitize-build.log"
  echo "sanitize: build failed (log: $build/sanitize-build.log)" >&2
  exit 1
fi
done_phase build

failed=()
if [[ "${SKIP_FUZZ:-0}" != 1 ]]; then
  start "fuzz (${seconds} s per target, $jobs at a time)"
  out=${FUZZ_OUT:-$(mktemp -d "${TMPDIR:-/tmp}/vantage-sanitize.XXXXXX")}
  mkdir -p "$out"
  read -r -a targets <<< "${FUZZ_TARGETS:-$(tr '\n' ' ' < "$build/tests/fuzz/targets.txt")}"
  # One target: its corpus copied, run for $seconds, its line written to $out/NAME/summary.
  fuzz_one() {
    local name=$1 bin="$build/tests/fuzz/fuzz_$1" work="$out/$1"
    rm -rf "$work"
    mkdir -p "$work/artifacts" "$work/corpus"
    cp -r "tests/fuzz/corpus/$name/." "$work/corpus/"
    local mode=()
    [[ "${FUZZ_KEEP_GOING:-0}" == 1 ]] && mode=(-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1)
    local t0 rc=0
    t0=$(date +%s)
    # Leaks count as crashes (libFuzzer's -detect_leaks=1 is on with ASan by default).
    ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1} UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      "$bin" "${mode[@]}" -max_total_time="$seconds" -rss_limit_mb=2048 -malloc_limit_mb=1024 \
      -timeout=10 -print_final_stats=1 -artifact_prefix="$work/artifacts/" "$work/corpus" \
      > "$work/fuzz.log" 2>&1 || rc=$?
    local t=$(( $(date +%s) - t0 )) execs
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/fuzz.log" | tail -1)
    # Fork mode prints no final stats: the last "#N" status line has the count.
    [[ -n "$execs" ]] || execs=$(sed -n 's/^#\([0-9][0-9]*\).*/\1/p' "$work/fuzz.log" | tail -1)
    local crashes
    mapfile -t crashes < <(find "$work/artifacts" -type f \( -name 'crash-*' -o -name 'leak-*' \
                                -o -name 'timeout-*' -o -name 'oom-*' \) | sort)
    {
      printf '%-16s %6d s  %10s executions  %d crashes\n' "$name" "$t" "${execs:-?}" "${#crashes[@]}"
      if [[ ${#crashes[@]} -gt 0 || ( $rc -ne 0 && "${FUZZ_KEEP_GOING:-0}" != 1 ) ]]; then
        grep -m1 -E '^==[0-9]+==ERROR|^fuzz: |^SUMMARY|deadly signal|libFuzzer: (timeout|out-of-memory|fuzz target exited)' \
          "$work/fuzz.log" | sed 's/^/    /' || true
        for c in "${crashes[@]}"; do echo "    crashing input: $c"; done
        [[ ${#crashes[@]} -gt 0 ]] || echo "    exit status $rc without an artifact; log: $work/fuzz.log"
        echo "    log: $work/fuzz.log (rerun: $bin ${crashes[0]:-})"
        echo "FAILED"
      fi
    } > "$work/summary"
  }
  for name in "${targets[@]}"; do
    [[ -x "$build/tests/fuzz/fuzz_$name" ]] || { echo "sanitize: no fuzz target fuzz_$name" >&2; exit 1; }
  done
  # $jobs targets at a time, each on one core (libFuzzer runs one process, one thread).
  running=0
  for name in "${targets[@]}"; do
    fuzz_one "$name" &
    running=$((running + 1))
    if [[ $running -ge $jobs ]]; then wait -n || true; running=$((running - 1)); fi
  done
  wait || true
  summary=()
  for name in "${targets[@]}"; do
    summary+=("$(head -1 "$out/$name/summary")")
    if grep -q '^FAILED$' "$out/$name/summary"; then
      failed+=("fuzz_$name")
      grep -v '^FAILED$' "$out/$name/summary"
    fi
  done
  done_phase fuzz
  printf '%s\n' "== sanitize: fuzz summary" "${summary[@]}"
  if [[ ${#failed[@]} -eq 0 && -z "${FUZZ_OUT:-}" ]]; then rm -rf "$out"; fi
fi

if [[ "${SKIP_CTEST:-0}" != 1 ]]; then
  start "ctest"
  ex=()
  [[ -n "$exclude" ]] && ex=(-E "$exclude")
  rc=0
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir "$build" --output-on-failure -j"$jobs" "${ex[@]}" "$@" || rc=$?
  [[ $rc -eq 0 ]] || failed+=("ctest")
  done_phase ctest
fi

echo "== sanitize: timings"
printf '  %s\n' "${timings[@]}"
if [[ ${#failed[@]} -gt 0 ]]; then
  echo "sanitize: FAILED: ${failed[*]}" >&2
  exit 1
fi
echo "sanitize: ok"
