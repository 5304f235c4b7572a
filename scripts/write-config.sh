#!/usr/bin/env bash
# Writes config/<section>.yaml from the defaults in code (`ara config print SECTION --yaml`), after a
# parameter was added or a default changed; the cli test fails while they differ. Usage:
# scripts/write-config.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
ara="${1:-build}/bin/ara"
empty=$(mktemp -d)
trap 'rm -rf "$empty"' EXIT
for section in $(ARA_DATA_DIR="$empty" "$ara" --json config print --robot config/robot.yaml | jq -r '[.parameters[].key | split(".")[0]] | unique[] | select(. != "robot")'); do
  ARA_DATA_DIR="$empty" "$ara" config print "$section" --yaml >"config/$section.yaml"
  echo "config/$section.yaml"
done
