#!/usr/bin/env bash
# The whole test suite built with AddressSanitizer + UndefinedBehaviorSanitizer (-fno-sanitize-recover:
# the first report fails the test) in ${ARA_ASAN_BUILD_DIR:-build-asan}. Run by .ci/run after the
# README's test command. Suppressions for libraries we do not build are in tests/sanitizers/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
build_dir="${ARA_ASAN_BUILD_DIR:-build-asan}"
# -O1 -g1: a sanitized build on 2 cores that CI can afford, with line numbers in the reports.
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="-O1 -g1" -DARA_SANITIZE=ON -DARA_WERROR=ON >/dev/null
cmake --build "$build_dir" -j"$(nproc)"
supp="$PWD/tests/sanitizers"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$supp/ubsan.supp"
export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0"
# determinism_under_load is left out: it runs test_planning twice more (15-20 min under ASan beside
# its busy loops), which this run already runs once under the sanitizers; what it checks, identical
# results under load, test.sh's run checks.
(cd "$build_dir" && ctest --output-on-failure -j"$(nproc)" --timeout 1500 -E '^determinism_under_load$')
