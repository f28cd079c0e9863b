#!/usr/bin/env bash
# The main job on the bundled default: install, build, convert the bundled
# real Leap recording to BVH and CSV and print a summary.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bash "$here/scripts/setup.sh"
bash "$here/scripts/build.sh"
out="$here/build/demo"
mkdir -p "$out"
"$here/build/rosemotion" info "$here/assets/pinch-57fps.json.lz"
"$here/build/rosemotion" convert "$here/assets/pinch-57fps.json.lz" "$out/pinch.bvh"
"$here/build/rosemotion" convert "$here/assets/pinch-57fps.json.lz" "$out/pinch.csv"
"$here/build/rosemotion" info "$out/pinch.bvh"
echo "demo: wrote $out/pinch.bvh and $out/pinch.csv"
