#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test (ctest, all tiers).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
ROSEMOTION_SETUP_TESTS=1 bash "$here/scripts/setup.sh"
bash "$here/scripts/build.sh"
cd "$here/build"
ctest --output-on-failure -j"$(nproc)" "$@"
