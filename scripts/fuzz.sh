#!/usr/bin/env bash
# Fuzzes every parser of outside input with libFuzzer (docs/fuzzing.md): installs the clang-16
# toolchain when missing, builds the fuzz/ targets in build-fuzz/ (ARA_FUZZ=ON: ASan, UBSan) and runs
# each on a copy of its seed corpus fuzz/corpus/<name>/ (the repository's corpus is never written).
# Fails on any crash, sanitizer report, leak, uncaught exception, failed property, input slower than
# 10 s or over the memory limit; the input that did it is kept in $ARA_FUZZ_OUT.
#
# A run is a number of inputs from a seed, not a time: the same build gives the same run at any load
# (a checkout at another path builds a slightly different binary, docs/fuzzing.md). ARA_FUZZ_SECONDS
# searches by time instead (a longer, exploratory run).
#
#   ARA_FUZZ_RUNS     inputs per target (default 20000)            ARA_FUZZ_TARGETS  names (default all)
#   ARA_FUZZ_SEED     libFuzzer's seed (default 1)                 ARA_FUZZ_OUT      findings (default out/fuzz)
#   ARA_FUZZ_SECONDS  per target, instead of ARA_FUZZ_RUNS         ARA_FUZZ_LIMIT    safety net per target in
#   ARA_FUZZ_BUILD_DIR (default build-fuzz)                          seconds (default 600; reaching it fails)
#   ARA_FUZZ_JOBS     build jobs (default 2)
set -euo pipefail
cd "$(dirname "$0")/.."

runs=${ARA_FUZZ_RUNS:-20000}
seconds=${ARA_FUZZ_SECONDS:-}
limit=${ARA_FUZZ_LIMIT:-600}
if [ -n "$seconds" ]; then budget=(-max_total_time="$seconds"); else budget=(-runs="$runs" -max_total_time="$limit"); fi
seed=${ARA_FUZZ_SEED:-1}
build=${ARA_FUZZ_BUILD_DIR:-build-fuzz}
out=${ARA_FUZZ_OUT:-out/fuzz}

# clang-16: clang-14 cannot compile libstdc++ 12's <ranges>. libomp: the configure of bench/ wants
# OpenMP from clang too. llvm-16: its symbolizer names the lines in a finding's stack.
./scripts/install-deps.sh clang-16 libclang-rt-16-dev libomp-16-dev llvm-16

if [ ! -f "$build/CMakeCache.txt" ]; then  # later builds re-configure themselves when CMakeLists change
  mkdir -p "$build"
  cmake -S . -B "$build" -DCMAKE_CXX_COMPILER=clang++-16 -DARA_FUZZ=ON -DARA_BUILD_TESTS=OFF \
    -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS=-O1 > "$build/configure.log" 2>&1 || { cat "$build/configure.log"; exit 1; }
fi
# Only the fuzz targets and the libraries they parse with: no tests, apps or libtorch code.
cmake --build "$build" --target fuzz_all -j "${ARA_FUZZ_JOBS:-2}"
bin=$(cd "$build/fuzz" && pwd)

if [ -n "${ARA_FUZZ_TARGETS:-}" ]; then
  read -r -a targets <<< "$ARA_FUZZ_TARGETS"
else
  targets=()
  for src in fuzz/fuzz_*.cpp; do targets+=("$(basename "$src" .cpp | sed 's/^fuzz_//')"); done
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$out"
out=$(cd "$out" && pwd)
root=$PWD
export ASAN_SYMBOLIZER_PATH=/usr/lib/llvm-16/bin/llvm-symbolizer
export UBSAN_OPTIONS=print_stacktrace=1
export LSAN_OPTIONS=suppressions=$PWD/fuzz/lsan.supp:print_suppressions=0

# Without address space randomisation: libFuzzer learns from the values the code compares, pointers
# among them, so with it two runs of the same seed drifted apart (model_header: 260 features or 261).
fixed=(setarch "$(uname -m)" -R)
if ! "${fixed[@]}" true 2>/dev/null; then
  echo "fuzz: setarch -R is refused here: the runs keep address space randomisation and may differ slightly" >&2
  fixed=()
fi

failed=()
start=$SECONDS
for name in "${targets[@]}"; do
  [ -d "fuzz/corpus/$name" ] || { echo "fuzz: no seed corpus fuzz/corpus/$name" >&2; exit 1; }
  mkdir -p "$work/corpus/$name"
  cp fuzz/corpus/"$name"/* "$work/corpus/$name/"
  dict=()
  [ -f "fuzz/dict/$name.dict" ] && dict=(-dict="$root/fuzz/dict/$name.dict")
  log="$work/$name.log"
  rc=0
  t0=$SECONDS
  # In a directory of its own (fuzz_pcd writes its input there), with -reload=0 (no re-reading of the
  # corpus directory every second): nothing the run learns from depends on the clock or a temporary path.
  mkdir -p "$work/run/$name"
  (cd "$work/run/$name" && "${fixed[@]}" "$bin/fuzz_$name" "$work/corpus/$name" "${dict[@]}" "${budget[@]}" -reload=0 \
    -timeout=10 -rss_limit_mb=2048 -detect_leaks=1 -seed="$seed" -print_final_stats=1 -artifact_prefix="$out/$name-") \
    > "$log" 2>&1 || rc=$?
  # Both count every input run, the corpus replay included: -runs bounds that total.
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  done_runs=$(sed -n 's/^Done \([0-9]*\) runs.*/\1/p' "$log")
  if [ "$rc" -eq 0 ] && [ -z "$seconds" ] && [ "${done_runs:-0}" -lt "$runs" ]; then
    printf 'fuzz %-18s FAIL  the %s s safety limit stopped it after %s of %s inputs\n' "$name" "$limit" "${done_runs:-?}" "$runs"
    failed+=("$name")
  elif [ "$rc" -eq 0 ]; then  # the coverage reached: two runs of the same code and seed print the same
    reached=$(sed -n 's/^#[0-9]*[[:space:]]*DONE[[:space:]]*cov: \([0-9]*\) ft: \([0-9]*\).*/cov \1 ft \2/p' "$log")
    printf 'fuzz %-18s ok    %9s executions in %3s s  %s\n' "$name" "${execs:-?}" "$((SECONDS - t0))" "$reached"
  else
    printf 'fuzz %-18s FAIL  (exit %s) after %s executions; the input is in %s/%s-*\n' "$name" "$rc" "${execs:-?}" "$out" "$name"
    grep -E -A40 'ERROR:|SUMMARY|fuzz property failed|terminate called|deadly signal|timeout' "$log" | head -60
    failed+=("$name")
  fi
done
echo "fuzz: ${#targets[@]} targets in $((SECONDS - start)) s, ${#failed[@]} failed${failed:+: ${failed[*]}}"
[ ${#failed[@]} -eq 0 ]
