#!/usr/bin/env bash
# Sets everything up on a fresh Debian 12 machine (as root) and runs the main job.
#   1. installs the Debian packages the build and the tests need (skipped when they are all
#      present): compilers and libraries, Debian's chromium for the training page's browser test,
#      Node.js and npm where the machine has no node, and the browser test's pinned npm package,
#   2. configures and builds into build/ (Release), with the Python package fido for Debian's
#      python3, and installs that package into its site-packages (`import fido` works afterwards),
#   3. runs the main job: `fido bench --quick`, the paper's five tasks for Fido and the discrete
#      baseline (100 seeded runs each, about 15 s on 2 cores).
# Environment: FIDO_BUILD_DIR (default build), FIDO_JOBS (default: number of cores),
# FIDO_SKIP_MAIN=1 to stop after building, FIDO_PYTHON (default /usr/bin/python3, the interpreter
# the Debian packages below are for) to build the Python package for another interpreter.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(build-essential cmake git pkg-config libeigen3-dev libgtest-dev libgmock-dev
          libbenchmark-dev libcli11-dev nlohmann-json3-dev libboost-dev libcpp-httplib-dev
          libqrencode-dev chromium curl)
# The browser test runs on Node.js; a machine that already has node (and npm with it) keeps it.
command -v node >/dev/null 2>&1 || packages+=(nodejs)
command -v npm >/dev/null 2>&1 || packages+=(npm)
# The Python package: pybind11, the interpreter's headers, NumPy, and pytest for its tests.
packages+=(python3-dev python3-numpy python3-pytest pybind11-dev)
source scripts/install-packages.sh
install_packages bootstrap "${packages[@]}"

# playwright-core, pinned by tests/browser/package-lock.json (npm ci); it drives Debian's chromium.
bash tests/browser/setup.sh

build=${FIDO_BUILD_DIR:-build}
jobs=${FIDO_JOBS:-$(nproc)}
python=${FIDO_PYTHON:-/usr/bin/python3}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DFIDO_BUILD_PYTHON=ON -DPython3_EXECUTABLE="$python"
cmake --build "$build" -j "$jobs"
cmake --install "$build" --component python

if [[ "${FIDO_SKIP_MAIN:-0}" != 1 ]]; then
  "$build"/src/cli/fido bench --quick
fi
