#!/usr/bin/env bash
# Installs the Debian packages, configures and builds (Release) into ${ARA_BUILD_DIR:-build}.
# Warnings are errors when CI is set.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
build_dir="${ARA_BUILD_DIR:-build}"
werror=OFF
[ -n "${CI:-}" ] && werror=ON
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DARA_WERROR="$werror" >/dev/null
cmake --build "$build_dir" -j"$(nproc)"
