// The JSON document (docs/benchmark.md, "Output"), the tables' bounds for undefined medians, Table
// 2's geometric mean, the retraining table, and the SVG plot.
#include "fido/bench/report.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "fido/bench/latency_stats.h"

namespace {

using namespace fido::bench;
using Runs = std::vector<std::optional<std::size_t>>;
constexpr auto kUnsolved = std::nullopt;

// A hand-made result: flash, where both learners have a median, and drive, where the discrete
// learner's is undefined; plus one ablation.
BenchResult sample_result() {
  LatencyStats action, train;
  for (int i = 1; i <= 100; ++i) {
    action.add(1.0 + i * 0.01);
    train.add(300.0 + i);
  }
  BenchResult r;
  r.base_seed = 1;
  r.runs = 4;
  r.cap = 500;
  r.tasks = {"flash", "drive"};
  r.learners = {{LearnerKind::fido}, {LearnerKind::discrete}, {LearnerKind::fido, Ablation::replay}};
  const LearnerSpec fido{LearnerKind::fido}, discrete{LearnerKind::discrete},
      no_replay{LearnerKind::fido, Ablation::replay};
  r.results.push_back(summarize("flash", fido, Runs{3, 5, 4, 9}, 500, action, train));
  r.results.push_back(summarize("flash", discrete, Runs{16, 20, 12, 30}, 500, action, train));
  r.results.push_back(summarize("flash", no_replay, Runs{6, 8, 7, kUnsolved}, 500, action, train));
  r.results.push_back(summarize("drive", fido, Runs{5, 5, 6, kUnsolved}, 500, action, train));
  r.results.push_back(
      summarize("drive", discrete, Runs{40, kUnsolved, kUnsolved, kUnsolved}, 500, action, train));
  r.results.push_back(
      summarize("drive", no_replay, Runs{kUnsolved, kUnsolved, kUnsolved, kUnsolved}, 500, action,
                train));
  return r;
}

// Two hardware tasks of one paper table beside a simulated one; one with pretraining.
BenchResult hardware_result() {
  LatencyStats action, train;
  action.add(2.0);
  train.add(400.0);
  BenchResult r;
  r.runs = 3;
  r.cap = 500;
  r.tasks = {"flash", "line-following", "limping"};
  r.specs.resize(3);
  r.specs[0].name = "flash";
  r.specs[1].name = "line-following";
  r.specs[1].paper = {"Table 4: Thing Two", "Line Following", 15.0, 21.0, 398.0};
  r.specs[2].name = "limping";
  r.specs[2].paper = {"Table 4: Thing Two", "Limping Line Following", 6.0, 20.0, 464.0};
  const LearnerSpec fido{LearnerKind::fido};
  r.learners = {fido};
  r.results.push_back(summarize("flash", fido, Runs{3, 4, 5}, 500, action, train));
  r.results.push_back(
      summarize("line-following", fido, Runs{20, 30, kUnsolved}, 500, action, train));
  r.results.push_back(summarize("limping", fido, Runs{7, 9, 11}, 500, action, train));
  r.results.back().pretraining_iterations = Runs{12, kUnsolved, 30};
  return r;
}

TEST(Tables, HardwareTasksGetThePapersTableBesideOurs) {
  const BenchResult r = hardware_result();
  const std::string table = paper_table(r, "Table 4: Thing Two", "fido");
  EXPECT_NE(table.find("Table 4: Thing Two tasks: fido"), std::string::npos);
  EXPECT_NE(table.find("Limping Line Following"), std::string::npos);
  EXPECT_NE(table.find("398 ms"), std::string::npos);  // the paper's training time
  EXPECT_NE(table.find("21 ms"), std::string::npos);
  EXPECT_NE(table.find("2/3"), std::string::npos);     // line-following solved
  EXPECT_EQ(table.find("flash"), std::string::npos);
  EXPECT_NE(table.find("limping: first trained on its pretraining task, which it solved in 2/3 "
                       "runs (median 30 rewards, not counted)."),
            std::string::npos);
  // Table 1 keeps the simulated task only.
  const std::string table1 = learner_table(r, "fido");
  EXPECT_NE(table1.find("flash"), std::string::npos);
  EXPECT_EQ(table1.find("line-following"), std::string::npos);
  EXPECT_EQ(paper_table(r, "Table 5: Thing Three", "fido"), "");
  const std::string text = report_text(r);
  EXPECT_NE(text.find("Table 1: fido"), std::string::npos);
  EXPECT_NE(text.find("Table 4: Thing Two tasks: fido"), std::string::npos);
}

TEST(Json, PretrainingIsReportedOnlyWhereThereIsSome) {
  const auto doc = nlohmann::json::parse(bench_json(hardware_result()));
  const auto& results = doc.at("results");
  EXPECT_FALSE(results[1].contains("pretraining"));
  ASSERT_TRUE(results[2].contains("pretraining"));
  EXPECT_EQ(results[2].at("pretraining").at("solved"), 2);
  EXPECT_EQ(results[2].at("pretraining").at("median_iterations"), 30);
}

TEST(Format, UndefinedMedianIsShownAsAboveTheCap) {
  EXPECT_EQ(format_median(12, 500), "12");
  EXPECT_EQ(format_median(std::nullopt, 500), "> 500");
}

TEST(Format, RatioIsABoundWhenAMedianIsUndefined) {
  EXPECT_EQ(format_ratio(3, 16, 500), "5.3");
  EXPECT_EQ(format_ratio(5, std::nullopt, 500), "> 100.0");
  EXPECT_EQ(format_ratio(std::nullopt, 50, 500), "< 0.1");
  EXPECT_EQ(format_ratio(std::nullopt, std::nullopt, 500), "n/a");
}

TEST(Tables, ComparisonShowsBoundsNotNumbersForUndefinedMedians) {
  const std::string table = comparison_table(sample_result());
  EXPECT_NE(table.find("Table 2"), std::string::npos);
  EXPECT_NE(table.find("flash"), std::string::npos);
  EXPECT_NE(table.find("> 500"), std::string::npos);    // drive's discrete median
  EXPECT_NE(table.find("> 100.0"), std::string::npos);  // drive's ratio: 500 / 5
  EXPECT_NE(table.find("4.0"), std::string::npos);      // flash: 16 / 4
}

TEST(Tables, LearnerTableHasTheTable1Columns) {
  const std::string table = learner_table(sample_result(), "fido");
  EXPECT_NE(table.find("Learning iterations (median)"), std::string::npos);
  EXPECT_NE(table.find("Action selection"), std::string::npos);
  EXPECT_NE(table.find("Training time per iteration"), std::string::npos);
  EXPECT_NE(table.find("µs"), std::string::npos);
  EXPECT_EQ(learner_table(sample_result(), "nobody"), "");
}

TEST(Tables, ReportHasEveryTableAndTheDiscreteSettings) {
  const std::string text = report_text(sample_result());
  EXPECT_NE(text.find("Table 1: fido"), std::string::npos);
  EXPECT_NE(text.find("Table 1: discrete"), std::string::npos);
  EXPECT_NE(text.find("Table 2"), std::string::npos);
  EXPECT_NE(text.find("Ablations"), std::string::npos);
  EXPECT_NE(text.find("fido-no-replay"), std::string::npos);
  EXPECT_NE(text.find("discrete: 5 levels"), std::string::npos);
}

TEST(Json, HasEveryFieldOfTheSchemaWithNullsWhenUndefined) {
  const auto doc = nlohmann::json::parse(bench_json(sample_result()));
  EXPECT_EQ(doc.at("base_seed"), 1);
  EXPECT_EQ(doc.at("runs"), 4);
  EXPECT_EQ(doc.at("cap"), 500);
  const auto& results = doc.at("results");
  ASSERT_EQ(results.size(), 6u);
  for (const auto& r : results) {
    for (const char* field : {"task", "learner", "runs", "solved", "median_iterations",
                              "p90_iterations", "mean_action_us", "p99_action_us",
                              "mean_train_us", "p99_train_us"}) {
      EXPECT_TRUE(r.contains(field)) << field;
    }
    EXPECT_TRUE(r.at("task").is_string());
    EXPECT_TRUE(r.at("mean_action_us").is_number());
    EXPECT_TRUE(r.at("p99_train_us").is_number());
  }
  const auto& flash_fido = results[0];
  EXPECT_EQ(flash_fido.at("task"), "flash");
  EXPECT_EQ(flash_fido.at("learner"), "fido");
  EXPECT_EQ(flash_fido.at("solved"), 4);
  EXPECT_EQ(flash_fido.at("median_iterations"), 4);  // nearest rank: 2nd of {3, 4, 5, 9}
  EXPECT_EQ(flash_fido.at("p90_iterations"), 9);
  EXPECT_TRUE(flash_fido.at("ablation").is_null());
  EXPECT_NEAR(flash_fido.at("mean_train_us").get<double>(), 350.5, 1e-9);

  const auto& drive_discrete = results[4];
  EXPECT_EQ(drive_discrete.at("learner"), "discrete");
  EXPECT_EQ(drive_discrete.at("solved"), 1);
  EXPECT_TRUE(drive_discrete.at("median_iterations").is_null());
  EXPECT_TRUE(drive_discrete.at("p90_iterations").is_null());
  const auto& drive_fido = results[3];
  EXPECT_EQ(drive_fido.at("median_iterations"), 5);
  EXPECT_TRUE(drive_fido.at("p90_iterations").is_null());
  EXPECT_EQ(results[2].at("learner"), "fido-no-replay");
  EXPECT_EQ(results[2].at("ablation"), "replay");
  EXPECT_TRUE(doc.at("discrete_settings").is_object());
  EXPECT_EQ(doc.at("discrete_settings").at("levels_per_dimension"), 5);
}

// Four tasks, one learner per median: fido's ratios (discrete / fido) are 4, 1, a bound, 16, and
// fido-no-replay (standing in for a third learner kind) has 2, 0.5, a bound, 8.
BenchResult ratio_result() {
  const LatencyStats none;
  BenchResult r;
  r.runs = 1;
  r.cap = 500;
  r.tasks = {"t1", "t2", "t3", "t4"};
  const LearnerSpec fido{LearnerKind::fido}, discrete{LearnerKind::discrete},
      no_replay{LearnerKind::fido, Ablation::replay};
  r.learners = {fido, no_replay, discrete};
  const std::vector<std::optional<std::size_t>> fido_medians = {2, 10, 5, 3},
                                                no_replay_medians = {4, 20, kUnsolved, 6},
                                                discrete_medians = {8, 10, kUnsolved, 48};
  for (std::size_t t = 0; t < r.tasks.size(); ++t) {
    r.results.push_back(summarize(r.tasks[t], fido, Runs{fido_medians[t]}, 500, none, none));
    r.results.push_back(
        summarize(r.tasks[t], no_replay, Runs{no_replay_medians[t]}, 500, none, none));
    r.results.push_back(
        summarize(r.tasks[t], discrete, Runs{discrete_medians[t]}, 500, none, none));
  }
  return r;
}

TEST(GeometricMean, IsTheNthRootOfTheProduct) {
  EXPECT_DOUBLE_EQ(*geometric_mean(std::vector<double>{4.0, 1.0, 16.0}), 4.0);
  EXPECT_DOUBLE_EQ(*geometric_mean(std::vector<double>{2.5}), 2.5);
  EXPECT_FALSE(geometric_mean(std::vector<double>{}).has_value());
  EXPECT_THROW(geometric_mean(std::vector<double>{1.0, 0.0}), std::invalid_argument);
}

TEST(Comparison, GeometricMeanCoversTheTasksWhereBothMediansAreDefined) {
  const BenchResult r = ratio_result();
  const Comparison c = compare_with_baseline(r, {LearnerKind::fido});
  ASSERT_EQ(c.rows.size(), 4u);
  EXPECT_DOUBLE_EQ(*c.rows[0].ratio(), 4.0);
  EXPECT_FALSE(c.rows[2].ratio().has_value());
  EXPECT_EQ(c.in_mean, (std::vector<std::string>{"t1", "t2", "t4"}));
  EXPECT_EQ(c.left_out, (std::vector<std::string>{"t3"}));
  ASSERT_TRUE(c.geometric_mean.has_value());
  EXPECT_NEAR(*c.geometric_mean, 4.0, 1e-12);
  const Comparison second = compare_with_baseline(r, {LearnerKind::fido, Ablation::replay});
  EXPECT_NEAR(*second.geometric_mean, 2.0, 1e-12);
  // Only the plain kinds other than the baseline go into Table 2.
  const auto learners = compared_learners(r);
  ASSERT_EQ(learners.size(), 1u);
  EXPECT_EQ(learners[0], (LearnerSpec{LearnerKind::fido}));
}

TEST(Tables, ComparisonHasAColumnPairPerLearnerAndItsGeometricMean) {
  const BenchResult r = ratio_result();
  const std::vector<LearnerSpec> learners = {{LearnerKind::fido},
                                             {LearnerKind::fido, Ablation::replay}};
  const std::string table = comparison_table(r, learners);
  EXPECT_NE(table.find("Table 2: Fido and fido-no-replay vs discrete Q-learning"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("discrete / fido "), std::string::npos) << table;
  EXPECT_NE(table.find("discrete / fido-no-replay"), std::string::npos) << table;
  EXPECT_NE(table.find("geometric mean"), std::string::npos);
  EXPECT_NE(table.find("4.0 (3 of 4 tasks)"), std::string::npos) << table;
  EXPECT_NE(table.find("2.0 (3 of 4 tasks)"), std::string::npos) << table;
  EXPECT_NE(table.find("> 100.0 *"), std::string::npos) << table;  // t3: 500 / 5, a bound
  EXPECT_NE(table.find("n/a *"), std::string::npos) << table;      // t3: both undefined
  EXPECT_NE(table.find("* Left out of fido's geometric mean: t3"), std::string::npos) << table;
  EXPECT_NE(table.find("* Left out of fido-no-replay's geometric mean: t3"), std::string::npos);
  EXPECT_NE(table.find("0.5"), std::string::npos);  // t2: 10 / 20
  // The report's own Table 2 has fido alone; the ablation is in the ablation table.
  const std::string text = report_text(r);
  EXPECT_NE(text.find("Table 2: Fido vs discrete Q-learning"), std::string::npos) << text;
  EXPECT_EQ(text.find("discrete / fido-no-replay"), std::string::npos);
  EXPECT_NE(text.find("Ablations: Fido with one mechanism switched off"), std::string::npos);
}

TEST(Tables, ComparisonIsEmptyWithoutTheBaseline) {
  BenchResult r = hardware_result();  // fido alone
  EXPECT_EQ(comparison_table(r), "");
  EXPECT_TRUE(compared_learners(r).empty());
  EXPECT_FALSE(nlohmann::json::parse(bench_json(r)).contains("comparison"));
}

TEST(Json, ComparisonHasTheRatiosAndTheGeometricMean) {
  const auto doc = nlohmann::json::parse(bench_json(ratio_result()));
  ASSERT_EQ(doc.at("comparison").size(), 1u);
  const auto& c = doc.at("comparison")[0];
  EXPECT_EQ(c.at("learner"), "fido");
  EXPECT_EQ(c.at("baseline"), "discrete");
  ASSERT_EQ(c.at("tasks").size(), 4u);
  EXPECT_EQ(c.at("tasks")[0].at("ratio"), 4.0);
  EXPECT_EQ(c.at("tasks")[2].at("learner_median"), 5);
  EXPECT_TRUE(c.at("tasks")[2].at("baseline_median").is_null());
  EXPECT_TRUE(c.at("tasks")[2].at("ratio").is_null());
  EXPECT_EQ(c.at("geometric_mean"), 4.0);
  EXPECT_EQ(c.at("in_mean"), (std::vector<std::string>{"t1", "t2", "t4"}));
  EXPECT_EQ(c.at("left_out"), (std::vector<std::string>{"t3"}));
  EXPECT_EQ(doc.at("results")[0].at("kind"), "fido");
  EXPECT_EQ(doc.at("results")[1].at("kind"), "fido");  // fido-no-replay
  EXPECT_EQ(doc.at("results")[2].at("kind"), "discrete");
  EXPECT_FALSE(doc.contains("retraining"));
}

BenchResult retraining_result() {
  BenchResult r = ratio_result();
  r.runs = 4;
  r.retraining.push_back(summarize_retraining(
      "t1", {LearnerKind::fido},
      {{3, false, 10, 5}, {4, true, 1, 6}, {std::nullopt, false, std::nullopt, 7},
       {5, false, 12, 8}}));
  r.retraining.push_back(summarize_retraining(
      "t1", {LearnerKind::discrete},
      {{3, false, std::nullopt, 5}, {4, false, std::nullopt, 6},
       {std::nullopt, false, std::nullopt, 7}, {5, false, 30, std::nullopt}}));
  return r;
}

TEST(Tables, RetrainingShowsAgainFreshAndTheirRatio) {
  const std::string table = retraining_table(retraining_result());
  EXPECT_NE(table.find("Retraining: the task's actions mirrored"), std::string::npos) << table;
  for (const char* column : {"Solved first", "Old policy passes", "Solved again", "Median again",
                             "Solved fresh", "Median fresh", "Again / fresh"}) {
    EXPECT_NE(table.find(column), std::string::npos) << column;
  }
  // fido: again {1, 10, 12, inf} -> 10, fresh {5, 6, 7, 8} -> 6, ratio 1.7; discrete: again
  // undefined, fresh {5, 6, 7, inf} -> 6: "> 83.3".
  EXPECT_NE(table.find("1.7"), std::string::npos) << table;
  EXPECT_NE(table.find("> 83.3"), std::string::npos) << table;
  EXPECT_NE(table.find("3/4"), std::string::npos);
  EXPECT_NE(table.find("1/4"), std::string::npos);  // fido's old policy passed once
  EXPECT_NE(report_text(retraining_result()).find("Retraining"), std::string::npos);
  EXPECT_EQ(retraining_table(ratio_result()), "");
  EXPECT_EQ(report_text(ratio_result()).find("Retraining"), std::string::npos);
}

TEST(Json, RetrainingHasOneObjectPerPair) {
  const auto doc = nlohmann::json::parse(bench_json(retraining_result()));
  ASSERT_EQ(doc.at("retraining").size(), 2u);
  const auto& fido = doc.at("retraining")[0];
  EXPECT_EQ(fido.at("task"), "t1");
  EXPECT_EQ(fido.at("learner"), "fido");
  EXPECT_EQ(fido.at("change"), "mirrored");
  EXPECT_EQ(fido.at("runs"), 4);
  EXPECT_EQ(fido.at("first_solved"), 3);
  EXPECT_EQ(fido.at("old_policy_passes"), 1);
  EXPECT_EQ(fido.at("again_solved"), 3);
  EXPECT_EQ(fido.at("median_again"), 10);
  EXPECT_EQ(fido.at("fresh_solved"), 4);
  EXPECT_EQ(fido.at("median_fresh"), 6);
  EXPECT_EQ(fido.at("ratio_again_fresh"), 1.667);
  const auto& discrete = doc.at("retraining")[1];
  EXPECT_TRUE(discrete.at("median_again").is_null());
  EXPECT_TRUE(discrete.at("ratio_again_fresh").is_null());
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(Svg, HasAxesALinePerPairAndALegend) {
  const std::string svg = learning_curves_svg(sample_result());
  ASSERT_FALSE(svg.empty());
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_EQ(count(svg, "<svg "), 1u);
  EXPECT_EQ(count(svg, "</svg>"), 1u);
  EXPECT_EQ(count(svg, "<polyline"), 6u);
  EXPECT_NE(svg.find("reward iteration"), std::string::npos);
  EXPECT_NE(svg.find("runs solved"), std::string::npos);
  EXPECT_NE(svg.find("drive / discrete"), std::string::npos);
  EXPECT_NE(svg.find("100%"), std::string::npos);
  // Every element opened is closed: text elements pair up, the rest self-close.
  EXPECT_EQ(count(svg, "<text"), count(svg, "</text>"));
  EXPECT_EQ(count(svg, "<"), 2 * count(svg, "</text>") + count(svg, "/>") + 2 /* xml, svg */ +
                                 1 /* </svg> */);
  EXPECT_EQ(svg.find("nan"), std::string::npos);
}

TEST(Svg, TheLegendWidensForLongNames) {
  // "flash / fido-no-replay" fits the 250 px legend; "limping-line-following-fresh / discrete"
  // (39 characters) needs 60 + 7·39 = 333 px.
  EXPECT_NE(learning_curves_svg(sample_result()).find("width=\"900\""), std::string::npos);
  BenchResult r = hardware_result();
  r.results[2].task = "limping-line-following-fresh";
  r.results[2].learner = "discrete";
  EXPECT_NE(learning_curves_svg(r).find("width=\"983\""), std::string::npos);
}

}  // namespace
