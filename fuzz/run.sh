#!/usr/bin/env bash
# Builds the fuzz targets (fuzz/CMakeLists.txt: libFuzzer, ASan, UBSan, Debian's clang 14) into
# build-fuzz/ and runs each one, seeded from fuzz/corpus/<target>/ and fuzz/regressions/<target>/,
# for a bounded time. Exits non-zero on any finding (a crash, a sanitizer report, a leak, a
# violated property, a timeout); the input that caused it is left in build-fuzz/findings/, and
# belongs, once fixed, in fuzz/regressions/<target>/ (docs/reliability.md).
#   bash fuzz/run.sh [TARGET...]          every target (build-fuzz/fuzz_targets.txt) by default
# Environment: FIDO_FUZZ_SECONDS per target (default 60), or FIDO_FUZZ_RUNS executions per target
# instead; FIDO_JOBS targets at a time (default 2, one per core); FIDO_FUZZ_BUILD, the build folder
# (default build-fuzz; its name stands for it below).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${FIDO_JOBS:-2}
seconds=${FIDO_FUZZ_SECONDS:-60}
runs=${FIDO_FUZZ_RUNS:-}
out=${FIDO_FUZZ_BUILD:-build-fuzz}
t0=$SECONDS

source scripts/install-packages.sh
install_packages fuzz build-essential cmake libeigen3-dev libcli11-dev nlohmann-json3-dev \
  libboost-dev libcpp-httplib-dev libqrencode-dev pkg-config clang-14 libfuzzer-14-dev libclang-rt-14-dev

cmake -S fuzz -B "$out" -DCMAKE_CXX_COMPILER=clang++-14 >/dev/null
mapfile -t targets < <(if (($#)); then printf '%s\n' "$@"; else cat $out/fuzz_targets.txt; fi)
cmake --build "$out" -j "$jobs" --target "${targets[@]}" 2>&1 | grep -E "error|warning:" || true
for t in "${targets[@]}"; do
  [[ -x $out/$t ]] || { echo "fuzz: $t did not build"; exit 1; }
done
echo "fuzz: built ${#targets[@]} targets in $((SECONDS - t0)) s"

mkdir -p $out/findings
if [[ -n $runs ]]; then limit=(-runs="$runs"); else limit=(-max_total_time="$seconds"); fi
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1} UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1}
# One target: its working corpus (what the fuzzer adds) lives in $out/corpus/, so the
# repository's seeds are read, never written.
fuzz_one() {
  local t=$1 seeds=()
  for d in fuzz/corpus/"$t" fuzz/regressions/"$t"; do [[ -d $d ]] && seeds+=("$d"); done
  mkdir -p $out/corpus/"$t"
  local status=0
  $out/"$t" "${limit[@]}" -timeout=30 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix=$out/findings/"$t"- $out/corpus/"$t" "${seeds[@]}" \
    >$out/"$t".log 2>&1 || status=$?
  echo "$status" >$out/"$t".status
}
failed=()
for t in "${targets[@]}"; do
  rm -f $out/"$t".status
  fuzz_one "$t" &
  while (($(jobs -rp | wc -l) >= jobs)); do wait -n || true; done
done
wait
for t in "${targets[@]}"; do
  [[ $(cat $out/"$t".status 2>/dev/null) == 0 ]] || failed+=("$t")
  executions=$(sed -n 's/^stat::number_of_executed_units: *//p' $out/"$t".log)
  echo "fuzz: $t: ${executions:-?} executions, corpus $(ls $out/corpus/"$t" | wc -l) inputs"
done
for t in "${failed[@]}"; do
  echo "fuzz: FINDING in $t ($out/$t.log; input in $out/findings/):"
  grep -E "ERROR|SUMMARY|property violated" $out/"$t".log | head -5
done
echo "fuzz: $((SECONDS - t0)) s"
((${#failed[@]} == 0))
