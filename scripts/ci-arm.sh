#!/usr/bin/env bash
# CI for small hardware (docs/small-hardware.md), on a Debian 12 x86-64 machine (as root):
#   1. ARMv6 Linux (Pi Zero class): googletest, the library, its unit tests and the `fido` program
#      cross-built for armel (-march=armv6 -mfpu=vfp -mfloat-abi=softfp, static); the unit tests
#      run under `qemu-arm -cpu arm1176`; a small `fido bench` runs under qemu and on x86 with the
#      same seeds, and their iteration figures are compared.
#   2. Bare-metal Cortex-M4F (MPS2-AN386): the mcu_flash firmware runs under qemu-system-arm with
#      -icount shift=0; it must exit 0 (Flash solved on every seed, heap within 64 KiB and within
#      fido::memory_bound), and the budgets below are checked.
#   3. x86: callgrind's instruction counts for the same calls (the firmware's code on a host stub).
# Fails on any build or test failure or missed budget, and prints the figures.
# Environment: FIDO_JOBS (default 2), FIDO_HOST_BUILD (an x86 Release build with the tools;
# default build-host, configured here when missing).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${FIDO_JOBS:-2}
host_build=${FIDO_HOST_BUILD:-build-host}
root=$PWD
t0=$SECONDS

# Budgets (docs/small-hardware.md, "Running on small hardware").
heap_budget=65536             # bytes of heap for Flash on the MCU
core_code_budget=$((96 * 1024))  # bytes: the core library's code in the firmware
reward_budget=1700000         # instructions per reward(), every call (the worst one)
choose_budget=20000           # instructions per choose_action(), worst call

packages=(build-essential cmake ninja-build libeigen3-dev libgtest-dev googletest libcli11-dev
          nlohmann-json3-dev g++-arm-linux-gnueabi qemu-user gcc-arm-none-eabi
          libstdc++-arm-none-eabi-newlib qemu-system-arm valgrind)
source scripts/install-packages.sh
install_packages ci-arm "${packages[@]}"

failures=()
fail() { failures+=("$1"); echo "ci-arm: FAIL: $1"; }
section() { echo; echo "=== $1 ($((SECONDS - t0)) s)"; }

# --- 1. ARMv6 Linux -------------------------------------------------------------------------
section "ARMv6: googletest, library, tests, fido (armel, static)"
armv6_toolchain=$root/cmake/toolchains/armv6-linux-gnueabi.cmake
if [[ ! -f build-armv6-gtest/prefix/lib/cmake/GTest/GTestConfig.cmake ]]; then
  cmake -S /usr/src/googletest -B build-armv6-gtest -G Ninja -DCMAKE_BUILD_TYPE=Release \
        -DCMAKE_TOOLCHAIN_FILE="$armv6_toolchain" -DBUILD_GMOCK=OFF \
        -DCMAKE_INSTALL_PREFIX="$root/build-armv6-gtest/prefix" >/dev/null
  cmake --build build-armv6-gtest -j "$jobs" >/dev/null
  cmake --install build-armv6-gtest >/dev/null
fi
# PRE_TEST: tests are listed (through qemu) when ctest runs, not after each link.
cmake -S . -B build-armv6 -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_TOOLCHAIN_FILE="$armv6_toolchain" \
      -DGTest_DIR="$root/build-armv6-gtest/prefix/lib/cmake/GTest" \
      -DFIDO_BUILD_BENCHMARKS=OFF -DCMAKE_GTEST_DISCOVER_TESTS_DISCOVERY_MODE=PRE_TEST >/dev/null
cmake --build build-armv6 -j "$jobs" 2>&1 | grep -E "error:|FAILED" || true
[[ -x build-armv6/src/cli/fido ]] || fail "ARMv6 build"

section "ARMv6: unit tests under qemu-arm -cpu arm1176 (labels learning and install excluded)"
# learning: the same suites as on x86 but ~20x slower under emulation; install: builds the
# library again as a consumer would, a host concern.
ctest --test-dir build-armv6 -j "$jobs" -LE 'learning|install' --timeout 600 \
      --output-on-failure >build-armv6/ctest.log 2>&1 || fail "ARMv6 unit tests"
grep -E "tests passed|tests failed" build-armv6/ctest.log || true

section "fido bench --task flash --runs 20: ARMv6 (qemu) against x86, same seeds"
if [[ ! -x "$host_build/src/cli/fido" ]]; then
  cmake -S . -B "$host_build" -DCMAKE_BUILD_TYPE=Release -DFIDO_BUILD_BENCHMARKS=OFF >/dev/null
  cmake --build "$host_build" -j "$jobs" >/dev/null
fi
bench_args=(bench --task flash --runs 20 --seed 1 --jobs 1)
# Two things make x86-64's last bits differ from ARMv6's, and either can flip a learner's choice:
# Eigen's SSE2 code sums dot products in a different order from its scalar code (ARMv6 has no
# double-precision SIMD), and glibc picks FMA/AVX2 variants of exp, log, pow, sin and cos on CPUs
# that have them. So the comparison uses an x86 build with Eigen's vectorisation off and the
# generic libm variants: the same arithmetic, which must give the same figures. The default
# x86 build's figures are shown beside it.
if [[ ! -x build-x86-scalar/src/cli/fido ]]; then
  cmake -S . -B build-x86-scalar -G Ninja -DCMAKE_BUILD_TYPE=Release \
        -DCMAKE_CXX_FLAGS=-DEIGEN_DONT_VECTORIZE \
        -DFIDO_BUILD_TESTS=OFF -DFIDO_BUILD_BENCHMARKS=OFF -DFIDO_BUILD_EXAMPLES=OFF \
        -DFIDO_BUILD_SERVE=OFF >/dev/null
fi
cmake --build build-x86-scalar -j "$jobs" --target fido_cli >/dev/null
generic_libm=glibc.cpu.hwcaps=-AVX2,-FMA,-AVX,-FMA4,-AVX512F
GLIBC_TUNABLES=$generic_libm build-x86-scalar/src/cli/fido "${bench_args[@]}" \
  --json build-armv6/bench-x86.json >/dev/null
"$host_build"/src/cli/fido "${bench_args[@]}" --json build-armv6/bench-x86-default.json >/dev/null
qemu-arm -cpu arm1176 build-armv6/src/cli/fido "${bench_args[@]}" \
  --json build-armv6/bench-armv6.json >/dev/null
# Iteration figures only: the timing fields differ by nature.
iteration_fields() {
  grep -oE '"(task|learner|runs|solved|median_iterations|p90_iterations)": ?("[^"]*"|[0-9.]+|null)' "$1"
}
iteration_fields build-armv6/bench-x86.json >build-armv6/bench-x86.txt
iteration_fields build-armv6/bench-armv6.json >build-armv6/bench-armv6.txt
paste -d'|' build-armv6/bench-x86.txt build-armv6/bench-armv6.txt | sed 's/|/   armv6: /; s/^/x86: /'
if cmp -s build-armv6/bench-x86.txt build-armv6/bench-armv6.txt; then
  echo "bench iteration figures: identical on x86 (no SIMD, generic libm) and ARMv6"
else
  fail "bench iteration figures differ between x86 (no SIMD, generic libm) and ARMv6"
fi
iteration_fields build-armv6/bench-x86-default.json >build-armv6/bench-x86-default.txt
if cmp -s build-armv6/bench-x86-default.txt build-armv6/bench-armv6.txt; then
  echo "bench iteration figures: identical with x86's default build too"
else
  echo "bench iteration figures of x86's default build (SSE2, its CPU's libm) differ (rounding):"
  diff build-armv6/bench-x86-default.txt build-armv6/bench-armv6.txt || true
fi

# --- 2. Cortex-M4F ----------------------------------------------------------------------------
section "Cortex-M4F: mcu_flash firmware (MPS2-AN386, float, no file system)"
cmake -S . -B build-mcu -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_TOOLCHAIN_FILE="$root/cmake/toolchains/arm-none-eabi-cortex-m4f.cmake" \
      -DFIDO_BOARD=mps2-an386 >/dev/null
cmake --build build-mcu -j "$jobs" 2>&1 | grep -E "error:|FAILED" || true
elf=build-mcu/examples/mcu_flash/mcu_flash.elf
[[ -f $elf ]] || fail "MCU build"
arm-none-eabi-size "$elf"
# The core's code in the firmware: what the linker kept from libfido.a (text, rodata and unwind
# tables), from the link map.
core_code=$(awk '
  function hex(s,   i, v) {
    s = tolower(substr(s, 3)); v = 0
    for (i = 1; i <= length(s); ++i) v = v * 16 + index("0123456789abcdef", substr(s, i, 1)) - 1
    return v
  }
  /^Linker script and memory map/ { in_map = 1 }
  in_map && /libfido\.a\(/ {
    for (i = 1; i < NF; ++i) if ($i ~ /^0x[0-9a-f]+$/ && $(i + 1) ~ /^0x[0-9a-f]+$/) {
      addr = hex($i); size = hex($(i + 1))
      if (addr > 0 && addr < 536870912) total += size  # below RAM (0x20000000): code memory
      break
    }
  }
  END { print total + 0 }' build-mcu/mcu_flash.map)
echo "core_code_bytes $core_code (libfido.a's sections kept in the firmware)"

section "Cortex-M4F: qemu-system-arm -M mps2-an386 -icount shift=0"
set +e
timeout 300 qemu-system-arm -M mps2-an386 -nographic -semihosting -icount shift=0 \
  -kernel "$elf" >build-mcu/mcu_flash.txt 2>&1
mcu_status=$?
set -e
cat build-mcu/mcu_flash.txt
((mcu_status == 0)) || fail "firmware exited with status $mcu_status"
figure() { awk -v k="$1" '$1 == k { print $2 }' build-mcu/mcu_flash.txt; }
check() {  # name value limit
  if [[ -z "$2" ]]; then fail "$1: no figure"; return; fi
  if (($2 <= $3)); then echo "budget ok: $1 = $2 <= $3"
  else fail "$1 = $2 exceeds $3 by $(($2 - $3))"; fi
}
check heap_high_water_bytes "$(figure heap_high_water_bytes)" "$heap_budget"
check core_code_bytes "$core_code" "$core_code_budget"
check reward_instructions_max "$(figure reward_instructions_max)" "$reward_budget"
check choose_action_instructions_max "$(figure choose_action_instructions_max)" "$choose_budget"
echo "architecture steps (adapt_architecture, between control steps): $(figure architecture_steps)" \
     "calls, mean $(figure architecture_step_instructions_mean), worst" \
     "$(figure architecture_step_instructions_max) instructions"
learner=$(figure learner_heap_bytes)
bound=$(figure memory_bound_bytes)
check "learner_heap_bytes (<= memory_bound)" "$learner" "$bound"

# --- 3. x86 callgrind -------------------------------------------------------------------------
section "x86: callgrind instruction counts for the same calls (mcu_flash on a host stub)"
cmake --build "$host_build" -j "$jobs" --target mcu_flash_host >/dev/null
valgrind --tool=callgrind --callgrind-out-file=build-mcu/callgrind.out \
  "$host_build"/examples/mcu_flash_host >build-mcu/mcu_flash_host.txt 2>/dev/null ||
  fail "mcu_flash_host under callgrind"
calls=$(awk '$1 == "calls" { print $2 }' build-mcu/mcu_flash_host.txt)
callgrind_annotate --inclusive=yes --threshold=100 build-mcu/callgrind.out 2>/dev/null |
  awk -v calls="$calls" '
    /fido::ControlSystem::reward\(double/ && !r { gsub(",", "", $1); r = $1 }
    /fido::ControlSystem::choose_action\(std::span/ && !c { gsub(",", "", $1); c = $1 }
    END {
      printf "x86 (callgrind, double): %d calls; choose_action %d Ir/call; reward %d Ir/call\n",
             calls, c / calls, r / calls
    }'

section "done"
echo "ci-arm: $((SECONDS - t0)) s"
if ((${#failures[@]})); then
  printf 'ci-arm: FAILED: %s\n' "${failures[@]}"
  exit 1
fi
echo "ci-arm: all checks passed"
