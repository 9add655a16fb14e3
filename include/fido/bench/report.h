// What `fido bench` shows: tables in the paper's layout (Table 1 per learner, Table 2 Fido vs the
// discrete baseline), an ablation table, the JSON file of BENCHMARK.md ("Output"), and an SVG plot
// of the learning curves.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "fido/bench/bench.h"

namespace fido::bench {

// "12", or "> 500" (cap) when the median is undefined.
std::string format_median(std::optional<std::size_t> median, std::size_t cap);

// Table 2's ratio, discrete median / Fido median, with one decimal: "5.3". When the discrete
// median is undefined it is at least cap / fido: "> 100.0". When only Fido's is undefined it is
// at most discrete / cap: "< 0.1". When both are undefined: "n/a".
std::string format_ratio(std::optional<std::size_t> fido, std::optional<std::size_t> discrete,
                         std::size_t cap);

// Table 1 layout for one learner: task, learning iterations (median), action selection time,
// training time per iteration; then runs solved and the 90th percentile. Only the tasks without
// a paper table of their own (TaskSpec::paper, the simulated tasks). "" when there are none.
std::string learner_table(const BenchResult& result, std::string_view learner);
// The layout of the paper's Tables 3-5 for one learner and one of those tables ("Table 4: Thing
// Two"): Table 1's columns for each of its tasks, each beside the paper's figure, and the paper's
// name for the task; a footer on pretraining (pretraining_text). "" when no task of it was run.
std::string paper_table(const BenchResult& result, std::string_view table,
                        std::string_view learner);
// "limping-line-following: first trained on its pretraining task, which it solved in 398/400
// runs (median 17 rewards, not counted)."; "" for a task without pretraining.
std::string pretraining_text(const PairSummary& summary, std::size_t cap);
// Table 2 layout: task, Fido median, discrete median, ratio. "" unless both were run.
std::string comparison_table(const BenchResult& result);
// Fido's median per task next to each ablation's. "" when no ablation was run.
std::string ablation_table(const BenchResult& result);
// Every table that applies, then the discrete learner's settings when it was run.
std::string report_text(const BenchResult& result);

// The JSON document of BENCHMARK.md: base_seed, runs, cap, results[] with task, learner, runs,
// solved, median_iterations, p90_iterations (null when undefined), mean/p99 action and train
// times in µs. Each result also has "ablation" (null for none), and, for a task with pretraining,
// "pretraining": {"solved", "median_iterations"}; when the discrete learner was run, the document
// has "discrete_settings".
std::string bench_json(const BenchResult& result, int indent = 2);

// A self-contained SVG: share of runs solved against reward iteration, one line per
// task × learner, with axes, tick labels, axis titles and a legend.
std::string learning_curves_svg(const BenchResult& result);

}  // namespace fido::bench
