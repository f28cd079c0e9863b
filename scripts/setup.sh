#!/usr/bin/env bash
# Installs what is missing on a Debian 12 machine (Debian packages and the
# npm packages the interoperability tests use). Safe to run again.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)

debs=(
  build-essential cmake pkg-config git ca-certificates
  nlohmann-json3-dev libcli11-dev libfast-float-dev doctest-dev libeigen3-dev
  assimp-utils libassimp-dev zlib1g-dev  # libassimp-dev's CMake config names libz.so; zlib: take chunk CRC32
  libhdf5-dev hdf5-tools  # AnyBody study outputs (.anydata.h5); h5dump/h5ls check our reader in the tests
  libtinygltf-dev  # glTF export (a shared library built with system nlohmann-json and stb)
  libosmesa6-dev libgl-dev  # renderer: OSMesa headless GL (libOSMesa.so.8, llvmpipe), GL/glcorearb.h
  libpng-dev libstb-dev fonts-dejavu-core  # renderer: PNG files, stb_truetype, the embedded label font
  libglm-dev  # renderer and editor: 4x4 transforms, projection, view and picking maths (header-only GLM)
  libwebsockets-dev libusb-1.0-0-dev     # capture: Leap WebSocket client, USB presence of Leap sensors
  libimgui-dev libglfw3-dev libglm-dev  # editor: Dear ImGui 1.86 (core + backend sources), GLFW 3.3 window, GLM
  xvfb xauth                            # editor: the ui tests open the real window under xvfb-run
)
# scripts/test.sh only (ROSEMOTION_SETUP_TESTS=1): the style test's formatter.
[ "${ROSEMOTION_SETUP_TESTS:-0}" = 1 ] && debs+=(clang-format)
# scripts/fuzz.sh only (ROSEMOTION_SETUP_FUZZ=1): clang with libFuzzer and its sanitizer runtimes.
[ "${ROSEMOTION_SETUP_FUZZ:-0}" = 1 ] && debs+=(clang)
# The report test (tests/render_report.cpp): headless Chromium opens
# `rosemotion report`'s HTML and screenshots it. Installed by scripts/test.sh
# (ROSEMOTION_SETUP_TESTS=1) or on its own with ROSEMOTION_SETUP_CHROMIUM=1;
# the demo does not need it.
[ "${ROSEMOTION_SETUP_TESTS:-0}${ROSEMOTION_SETUP_CHROMIUM:-0}" != 00 ] && debs+=(chromium)
need_node=1
if command -v node >/dev/null 2>&1 && command -v npm >/dev/null 2>&1; then need_node=0; fi
[ "$need_node" = 1 ] && debs+=(nodejs npm)

missing=()
for p in "${debs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" = 0 ] || SUDO="sudo"
  $SUDO apt-get update
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi

# npm packages for the independent-reader tests (three.js), from the lock file.
if [ -f "$here/tests/js/package.json" ]; then
  # npm writes node_modules/.package-lock.json; reinstall when the lock file
  # has changed since (a package was added) or nothing is installed yet.
  stamp="$here/tests/js/node_modules/.package-lock.json"
  if [ ! -f "$stamp" ] || [ "$here/tests/js/package-lock.json" -nt "$stamp" ]; then
    echo "setup: npm packages for tests/js"
    # Node keeps its own CA list; also trust the system's (a site CA there).
    if [ -z "${NODE_EXTRA_CA_CERTS:-}" ] && [ -f /etc/ssl/certs/ca-certificates.crt ]; then
      export NODE_EXTRA_CA_CERTS=/etc/ssl/certs/ca-certificates.crt
    fi
    (cd "$here/tests/js" && npm ci --no-audit --no-fund --loglevel=error)
  fi
fi
