#!/usr/bin/env bash
# CI for the float build (FIDO_SCALAR=float, the microcontroller's scalar) on the host: builds
# the library, tools and tests with the single-precision scalar and runs every test, learning ones
# included (tolerances follow the scalar: tests/scalar_tolerance.h). The install test is left out:
# it installs and consumes the default (double) library, which the main CI covers.
# Environment: FIDO_JOBS (default 2).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${FIDO_JOBS:-2}
t0=$SECONDS
cmake -S . -B build-float -DCMAKE_BUILD_TYPE=Release -DFIDO_SCALAR=float \
      -DFIDO_BUILD_BENCHMARKS=OFF -DFIDO_BUILD_EXAMPLES=OFF >/dev/null
cmake --build build-float -j "$jobs"
# The browser and load tests exercise the HTTP server and the page, which the scalar does not
# touch; the default build ran them. So do the two end-to-end robot trainings (robots_train_*):
# `fido serve` trains the kernel learner there, which computes in double in every build, so the
# float build would only repeat them (about 40 s each).
ctest --test-dir build-float --output-on-failure -j "$jobs" -LE 'install|browser|load' -E '^robots_train_'
echo "ci-float: $((SECONDS - t0)) s"
