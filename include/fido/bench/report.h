// What `fido bench` shows: tables in the paper's layout (Table 1 per learner, Table 2 every learner
// vs the discrete baseline), an ablation table per learner kind, the retraining table, the JSON
// file of docs/benchmark.md ("Output"), and an SVG plot of the learning curves.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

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
// The geometric mean of positive ratios; nullopt for none. Throws std::invalid_argument for a
// ratio that is not finite and > 0.
std::optional<double> geometric_mean(std::span<const double> ratios);

// Table 2 for one learner: its median and the baseline's (kBaselineKind) per task, and the
// geometric mean of the ratios baseline / learner over the tasks where both medians are defined.
struct ComparisonRow {
  std::string task;
  std::optional<std::size_t> learner_median, baseline_median;  // nullopt: more than half unsolved
  // baseline / learner when both medians are defined.
  std::optional<double> ratio() const;
};
struct Comparison {
  LearnerSpec learner;
  std::vector<ComparisonRow> rows;       // the tasks where both were run, in task order
  std::optional<double> geometric_mean;  // over in_mean; nullopt when it is empty
  std::vector<std::string> in_mean;      // tasks whose ratio is defined
  std::vector<std::string> left_out;     // tasks whose ratio is only a bound (or n/a)
};
Comparison compare_with_baseline(const BenchResult& result, const LearnerSpec& learner);

// The learners Table 2 compares with the baseline: every learner kind that was run other than
// the baseline, without ablations, in the result's order. Empty unless the baseline was run.
std::vector<LearnerSpec> compared_learners(const BenchResult& result);

// Table 2 layout: task, each learner's median, the baseline's median, and for each learner the
// ratio baseline / learner; a last row with each ratio's geometric mean and the number of tasks
// it covers, and a footer naming the tasks each mean leaves out. The first form compares
// compared_learners(result); the second any learners of the result (ablations too). "" when
// there is nothing to compare.
std::string comparison_table(const BenchResult& result);
std::string comparison_table(const BenchResult& result, std::span<const LearnerSpec> learners);
// One kind's median per task next to each of its ablations'. "" when no ablation of it was run.
std::string ablation_table(const BenchResult& result, LearnerKind kind);
// ablation_table of every kind, in the order of learner_kinds(). "" when no ablation was run.
std::string ablation_table(const BenchResult& result);
// The retraining scenario (BenchResult::retraining): per task × learner, runs solved first, how
// many old policies already passed the mirrored task, runs solved again and fresh, the medians
// and the ratio again / fresh. "" without retraining figures.
std::string retraining_table(const BenchResult& result);
// Every table that applies, then the discrete learner's settings when it was run.
std::string report_text(const BenchResult& result);

// The JSON document of docs/benchmark.md: base_seed, runs, cap, results[] with task, learner,
// runs, solved, median_iterations, p90_iterations (null when undefined), mean/p99 action and
// train times in µs. Each result also has "kind" (the learner's kind name), "ablation" (null for
// none), and, for a task with pretraining, "pretraining": {"solved", "median_iterations"}; when
// the discrete learner was run, the document has "discrete_settings" and "comparison" (Table 2:
// per compared learner, its tasks with both medians and the ratio, the geometric mean and the
// tasks it covers and leaves out); with retraining figures, "retraining": one object per
// task × learner (retraining_table's columns, medians null when undefined).
std::string bench_json(const BenchResult& result, int indent = 2);

// A self-contained SVG: share of runs solved against reward iteration, one line per
// task × learner, with axes, tick labels, axis titles and a legend.
std::string learning_curves_svg(const BenchResult& result);

}  // namespace fido::bench
