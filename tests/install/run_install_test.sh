#!/usr/bin/env bash
# Install test: build and install Fido into a temporary prefix, then build and run a separate
# project (consumer/) that finds it with find_package(fido CONFIG). Exits non-zero on any failure.
#   usage: run_install_test.sh <fido source dir>
# Environment: CMAKE_GENERATOR etc. are honoured by cmake; FIDO_INSTALL_TEST_JOBS (default 2)
# sets the build parallelism.
set -euo pipefail

src=${1:?usage: run_install_test.sh <fido source dir>}
src=$(cd "$src" && pwd)
jobs=${FIDO_INSTALL_TEST_JOBS:-2}
consumer_src="$src/tests/install/consumer"

work=$(mktemp -d "${TMPDIR:-/tmp}/fido-install-test.XXXXXX")
cleanup() { rm -rf "$work"; }
trap cleanup EXIT

build="$work/build"
prefix="$work/prefix"
consumer_build="$work/consumer-build"

echo "== configure fido ($src)"
cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=Release \
  -DFIDO_BUILD_TESTS=OFF -DFIDO_BUILD_BENCHMARKS=OFF -DFIDO_BUILD_EXAMPLES=OFF -DFIDO_BUILD_TOOLS=OFF \
  -DCMAKE_INSTALL_PREFIX="$prefix"
echo "== build fido"
cmake --build "$build" --config Release --parallel "$jobs"
echo "== install fido into $prefix"
cmake --install "$build" --config Release

echo "== configure consumer"
# Only the prefix: the consumer must not see Fido's source or build tree.
cmake -S "$consumer_src" -B "$consumer_build" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
echo "== build consumer"
cmake --build "$consumer_build" --config Release --parallel "$jobs"

echo "== run consumer"
exe="$consumer_build/fido_consumer"
[[ -x "$exe" ]] || exe="$consumer_build/Release/fido_consumer"
"$exe"
echo "== install test passed"
