# Google Benchmark micro-benchmarks of the learners' per-step cost (see learner_bench.cpp).
#   fido_bench_micro --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
find_package(benchmark REQUIRED)

add_executable(fido_bench_micro learner_bench.cpp)
# Our own main() (it adds the scalar type and build type to the report's context).
target_link_libraries(fido_bench_micro PRIVATE fido::fido benchmark::benchmark)
target_compile_definitions(fido_bench_micro PRIVATE
  FIDO_BENCH_BUILD_TYPE="$<IF:$<BOOL:$<CONFIG>>,$<CONFIG>,none>")
fido_set_warnings(fido_bench_micro)
