#include "fido/bench/report.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "fido/bench/learners.h"
#include "fido/bench/statistics.h"

namespace fido::bench {
namespace {

using Row = std::vector<std::string>;

std::string printf_string(const char* format, double value) {
  std::array<char, 64> buffer{};
  std::snprintf(buffer.data(), buffer.size(), format, value);
  return buffer.data();
}

// Display width: UTF-8 code points ("µs" is two).
std::size_t display_width(std::string_view text) {
  return static_cast<std::size_t>(std::count_if(
      text.begin(), text.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

// A plain-text table: the first column left-aligned, the others right-aligned.
std::string render_table(const std::string& title, const Row& header, const std::vector<Row>& rows,
                         const std::string& footer = "") {
  std::vector<std::size_t> widths(header.size(), 0);
  auto widen = [&](const Row& row) {
    for (std::size_t c = 0; c < row.size() && c < widths.size(); ++c) {
      widths[c] = std::max(widths[c], display_width(row[c]));
    }
  };
  widen(header);
  for (const auto& row : rows) widen(row);

  std::ostringstream out;
  auto line = [&](const Row& row) {
    for (std::size_t c = 0; c < widths.size(); ++c) {
      const std::string cell = c < row.size() ? row[c] : "";
      const std::string pad(widths[c] - display_width(cell), ' ');
      if (c > 0) out << "  ";
      out << (c == 0 ? cell + pad : pad + cell);
    }
    out << '\n';
  };
  out << title << '\n';
  line(header);
  std::size_t total = 0;
  for (auto w : widths) total += w;
  out << std::string(total + 2 * (widths.size() - 1), '-') << '\n';
  for (const auto& row : rows) line(row);
  if (!footer.empty()) out << footer << '\n';
  return out.str();
}

std::string format_time(double us) {
  if (us >= 1000.0) return printf_string("%.2f ms", us / 1000.0);
  return printf_string("%.1f µs", us);
}

std::string format_time_pair(double mean_us, double p99_us) {
  return format_time(mean_us) + " (p99 " + format_time(p99_us) + ")";
}

std::string setup_line(const BenchResult& r) {
  return std::to_string(r.runs) + " runs per task, cap " + std::to_string(r.cap) +
         " reward iterations, base seed " + std::to_string(r.base_seed);
}

bool has_learner(const BenchResult& r, const LearnerSpec& spec) {
  return std::find(r.learners.begin(), r.learners.end(), spec) != r.learners.end();
}

// The paper's table for a task ("Table 4: Thing Two"), or "" when it is one of Table 1's (or the
// result does not know its spec).
std::string paper_table_of(const BenchResult& r, std::string_view task) {
  const sim::TaskSpec* spec = r.spec(task);
  return spec == nullptr ? std::string() : spec->paper.table;
}

// The paper's tables among the result's tasks, in task order, each once.
std::vector<std::string> paper_tables(const BenchResult& r) {
  std::vector<std::string> tables;
  for (const auto& task : r.tasks) {
    const std::string table = paper_table_of(r, task);
    if (!table.empty() && std::find(tables.begin(), tables.end(), table) == tables.end()) {
      tables.push_back(table);
    }
  }
  return tables;
}

std::string format_paper(const std::optional<double>& value, const char* unit) {
  if (!value) return "-";
  return printf_string("%g", *value) + unit;
}

// Three decimals, as the nearest double to the decimal, so that the JSON shows "3.57", not
// "3.5700000000000003".
double round_3(double value) { return std::strtod(printf_string("%.3f", value).c_str(), nullptr); }

nlohmann::ordered_json optional_json(const std::optional<std::size_t>& value) {
  return value ? nlohmann::ordered_json(*value) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json discrete_settings_json() {
  const DiscreteQLearnerConfig c;
  nlohmann::ordered_json j;
  j["levels_per_dimension"] = kDiscreteLevels;
  j["hidden_layers"] = c.hidden_layers;
  j["trainer"] = c.trainer.kind == nn::TrainerKind::adam       ? "adam"
                 : c.trainer.kind == nn::TrainerKind::adadelta ? "adadelta"
                                                               : "sgd";
  j["trainer_learning_rate"] = c.trainer.learning_rate;
  j["learning_rate"] = c.learning_rate;
  j["discount"] = c.discount;
  j["network_steps"] = c.network_steps;
  j["exploration"] = c.exploration == Exploration::boltzmann ? "boltzmann" : "epsilon_greedy";
  j["temperature"] = c.temperature;
  j["epsilon"] = c.epsilon;
  j["experience_replay"] = c.experience_replay;
  j["replay_capacity"] = c.replay_capacity;
  j["replays_per_reward"] = c.replays_per_reward;
  j["text"] = discrete_settings_text();
  return j;
}

nlohmann::ordered_json optional_json(const std::optional<double>& value) {
  return value ? nlohmann::ordered_json(round_3(*value)) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json comparison_json(const BenchResult& result, const LearnerSpec& spec);
nlohmann::ordered_json retraining_json(const RetrainSummary& s);

std::string xml_escape(std::string_view text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// 1, 2 or 5 times a power of ten, at least `raw`.
double nice_step(double raw) {
  const double magnitude = std::pow(10.0, std::floor(std::log10(std::max(raw, 1e-12))));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * magnitude >= raw) return m * magnitude;
  }
  return 10.0 * magnitude;
}

}  // namespace

std::string format_median(std::optional<std::size_t> median, std::size_t cap) {
  return median ? std::to_string(*median) : "> " + std::to_string(cap);
}

std::string format_ratio(std::optional<std::size_t> fido, std::optional<std::size_t> discrete,
                         std::size_t cap) {
  const auto c = static_cast<double>(cap);
  if (fido && discrete) {
    return printf_string("%.1f", static_cast<double>(*discrete) / static_cast<double>(*fido));
  }
  if (fido) return "> " + printf_string("%.1f", c / static_cast<double>(*fido));
  if (discrete) return "< " + printf_string("%.1f", static_cast<double>(*discrete) / c);
  return "n/a";
}

std::string learner_table(const BenchResult& result, std::string_view learner) {
  std::vector<Row> rows;
  for (const auto& task : result.tasks) {
    const PairSummary* s = result.find(task, learner);
    if (s == nullptr || !paper_table_of(result, task).empty()) continue;
    rows.push_back({s->task, format_median(s->median_iterations, result.cap),
                    format_time_pair(s->mean_action_us, s->p99_action_us),
                    format_time_pair(s->mean_train_us, s->p99_train_us),
                    std::to_string(s->solved) + "/" + std::to_string(s->runs),
                    format_median(s->p90_iterations, result.cap)});
  }
  if (rows.empty()) return "";
  return render_table("Table 1: " + std::string(learner) + " (" + setup_line(result) + ")",
                      {"Task", "Learning iterations (median)", "Action selection",
                       "Training time per iteration", "Solved", "p90 iterations"},
                      rows);
}

std::string paper_table(const BenchResult& result, std::string_view table,
                        std::string_view learner) {
  std::vector<Row> rows;
  std::string footer;
  for (const auto& task : result.tasks) {
    const PairSummary* s = result.find(task, learner);
    if (s == nullptr || paper_table_of(result, task) != table) continue;
    const sim::PaperRow& paper = result.spec(task)->paper;
    rows.push_back({s->task, paper.task.empty() ? "-" : paper.task,
                    format_median(s->median_iterations, result.cap),
                    format_paper(paper.iterations, ""),
                    format_time_pair(s->mean_action_us, s->p99_action_us),
                    format_paper(paper.action_ms, " ms"),
                    format_time_pair(s->mean_train_us, s->p99_train_us),
                    format_paper(paper.training_ms, " ms"),
                    std::to_string(s->solved) + "/" + std::to_string(s->runs),
                    format_median(s->p90_iterations, result.cap)});
    const std::string pretraining = pretraining_text(*s, result.cap);
    if (!pretraining.empty()) footer += (footer.empty() ? "" : "\n") + pretraining;
  }
  if (rows.empty()) return "";
  return render_table(std::string(table) + " tasks: " + std::string(learner) + " (" +
                          setup_line(result) + ")",
                      {"Task", "Paper's task", "Learning iterations (median)", "Paper",
                       "Action selection", "Paper", "Training time per iteration", "Paper",
                       "Solved", "p90 iterations"},
                      rows,
                      footer.empty() ? "Paper: Fido's figures in the paper (25 trials by hand)."
                                     : footer +
                                           "\nPaper: Fido's figures in the paper (25 trials by "
                                           "hand).");
}

std::string pretraining_text(const PairSummary& s, std::size_t cap) {
  if (s.pretraining_iterations.empty()) return "";
  return s.task + ": first trained on its pretraining task, which it solved in " +
         std::to_string(solved_count(s.pretraining_iterations)) + "/" +
         std::to_string(s.pretraining_iterations.size()) + " runs (median " +
         format_median(iteration_quantile(s.pretraining_iterations, 0.5), cap) +
         " rewards, not counted).";
}

std::optional<double> geometric_mean(std::span<const double> ratios) {
  if (ratios.empty()) return std::nullopt;
  double log_sum = 0.0;
  for (double r : ratios) {
    if (!std::isfinite(r) || r <= 0.0) {
      throw std::invalid_argument("geometric_mean: ratio " + printf_string("%g", r) +
                                  " is not finite and > 0");
    }
    log_sum += std::log(r);
  }
  return std::exp(log_sum / static_cast<double>(ratios.size()));
}

std::optional<double> ComparisonRow::ratio() const {
  if (!learner_median || !baseline_median) return std::nullopt;
  return static_cast<double>(*baseline_median) / static_cast<double>(*learner_median);
}

Comparison compare_with_baseline(const BenchResult& result, const LearnerSpec& learner) {
  const std::string baseline = learner_name({kBaselineKind});
  Comparison c;
  c.learner = learner;
  std::vector<double> ratios;
  for (const auto& task : result.tasks) {
    const PairSummary* l = result.find(task, learner_name(learner));
    const PairSummary* b = result.find(task, baseline);
    if (l == nullptr || b == nullptr) continue;
    c.rows.push_back({task, l->median_iterations, b->median_iterations});
    if (const auto ratio = c.rows.back().ratio()) {
      ratios.push_back(*ratio);
      c.in_mean.push_back(task);
    } else {
      c.left_out.push_back(task);
    }
  }
  c.geometric_mean = geometric_mean(ratios);
  return c;
}

std::vector<LearnerSpec> compared_learners(const BenchResult& result) {
  std::vector<LearnerSpec> learners;
  if (!has_learner(result, {kBaselineKind})) return learners;
  for (const auto& spec : result.learners) {
    if (spec.ablation == Ablation::none && spec.kind != kBaselineKind) learners.push_back(spec);
  }
  return learners;
}

std::string comparison_table(const BenchResult& result) {
  const std::vector<LearnerSpec> learners = compared_learners(result);
  return comparison_table(result, learners);
}

std::string comparison_table(const BenchResult& result, std::span<const LearnerSpec> learners) {
  const std::string baseline = learner_name({kBaselineKind});
  std::vector<Comparison> comparisons;
  for (const auto& spec : learners) {
    Comparison c = compare_with_baseline(result, spec);
    if (!c.rows.empty()) comparisons.push_back(std::move(c));
  }
  if (comparisons.empty()) return "";

  Row header = {"Task"};
  for (const auto& c : comparisons) header.push_back(learner_name(c.learner));
  header.push_back(baseline);
  for (const auto& c : comparisons) {
    header.push_back(baseline + " / " + learner_name(c.learner));
  }
  std::vector<Row> rows;
  for (const auto& task : result.tasks) {
    const PairSummary* b = result.find(task, baseline);
    if (b == nullptr) continue;
    Row medians = {task}, ratios;
    bool any = false;
    for (const auto& c : comparisons) {
      const auto row = std::find_if(c.rows.begin(), c.rows.end(),
                                    [&task](const ComparisonRow& r) { return r.task == task; });
      if (row == c.rows.end()) {
        medians.push_back("");
        ratios.push_back("");
        continue;
      }
      any = true;
      medians.push_back(format_median(row->learner_median, result.cap));
      ratios.push_back(format_ratio(row->learner_median, row->baseline_median, result.cap) +
                       (row->ratio() ? "" : " *"));
    }
    if (!any) continue;
    medians.push_back(format_median(b->median_iterations, result.cap));
    medians.insert(medians.end(), ratios.begin(), ratios.end());
    rows.push_back(std::move(medians));
  }
  Row mean_row = {"geometric mean"};
  mean_row.resize(comparisons.size() + 2);
  std::string left_out;
  for (const auto& c : comparisons) {
    const std::string of = std::to_string(c.in_mean.size()) + " of " +
                           std::to_string(c.rows.size()) + " tasks";
    mean_row.push_back(
        (c.geometric_mean ? printf_string("%.1f", *c.geometric_mean) : std::string("n/a")) +
        " (" + of + ")");
    if (!c.left_out.empty()) {
      std::string tasks;
      for (std::size_t i = 0; i < c.left_out.size(); ++i) {
        tasks += (i ? ", " : "") + c.left_out[i];
      }
      left_out += "\n* Left out of " + learner_name(c.learner) + "'s geometric mean: " + tasks +
                  " (a median undefined, so the ratio is only a bound).";
    }
  }
  rows.push_back(std::move(mean_row));

  std::string titles;
  for (std::size_t i = 0; i < comparisons.size(); ++i) {
    const LearnerSpec& spec = comparisons[i].learner;
    titles += (i == 0 ? "" : i + 1 == comparisons.size() ? " and " : ", ") +
              (spec.ablation == Ablation::none ? std::string(kind_info(spec.kind).title)
                                               : learner_name(spec));
  }
  return render_table(
      "Table 2: " + titles + " vs " + std::string(kind_info(kBaselineKind).title) +
          ", median learning iterations (" + setup_line(result) + ")",
      header, rows,
      "\"> " + std::to_string(result.cap) +
          "\": more than half of the runs unsolved within the cap; the ratio is then a bound.\n"
          "The geometric mean is over the tasks where both medians are defined." +
          left_out);
}

std::string ablation_table(const BenchResult& result, LearnerKind kind) {
  std::vector<LearnerSpec> columns;
  const LearnerSpec plain{kind, Ablation::none};
  if (has_learner(result, plain)) columns.push_back(plain);
  bool any_ablation = false;
  for (Ablation a : ablations_of(kind)) {
    const LearnerSpec spec{kind, a};
    if (has_learner(result, spec)) {
      columns.push_back(spec);
      any_ablation = true;
    }
  }
  if (!any_ablation) return "";

  Row header = {"Task"};
  for (const auto& spec : columns) header.push_back(learner_name(spec));
  std::vector<Row> rows;
  for (const auto& task : result.tasks) {
    Row row = {task};
    for (const auto& spec : columns) {
      const PairSummary* s = result.find(task, learner_name(spec));
      row.push_back(s == nullptr ? "" : format_median(s->median_iterations, result.cap) + " (" +
                                            std::to_string(s->solved) + " solved)");
    }
    rows.push_back(std::move(row));
  }
  std::string footer = "Median learning iterations (runs solved). ";
  for (std::size_t i = 0; i < columns.size(); ++i) {
    footer += (i ? "; " : "") + learner_name(columns[i]) + ": " +
              std::string(ablation_description(columns[i].ablation));
  }
  return render_table("Ablations: " + std::string(kind_info(kind).title) +
                          " with one mechanism switched off (" + setup_line(result) + ")",
                      header, rows, footer + ".");
}

std::string ablation_table(const BenchResult& result) {
  std::string out;
  for (const auto& info : learner_kinds()) {
    const std::string table = ablation_table(result, info.kind);
    if (table.empty()) continue;
    out += (out.empty() ? "" : "\n") + table;
  }
  return out;
}

std::string retraining_table(const BenchResult& result) {
  if (result.retraining.empty()) return "";
  std::vector<Row> rows;
  for (const auto& s : result.retraining) {
    auto of_runs = [&s](std::size_t n) { return std::to_string(n) + "/" + std::to_string(s.runs); };
    rows.push_back({s.task, s.learner, of_runs(s.first_solved), of_runs(s.old_policy_passes),
                    of_runs(s.again_solved), format_median(s.median_again, result.cap),
                    of_runs(s.fresh_solved), format_median(s.median_fresh, result.cap),
                    format_ratio(s.median_fresh, s.median_again, result.cap)});
  }
  return render_table(
      "Retraining: the task's actions mirrored after the first solve (" + setup_line(result) +
          ")",
      {"Task", "Learner", "Solved first", "Old policy passes", "Solved again", "Median again",
       "Solved fresh", "Median fresh", "Again / fresh"},
      rows,
      "Again: the first solve's learner, trained on with every action reflected in its box "
      "(a' = min + max - a),\niterations counted from 1 again; a run not solved first is "
      "unsolved again. Fresh: a new learner on the\nmirrored task. Old policy passes: the first "
      "solve's greedy policy already passed the mirrored task, so\nthe mirror did not make it "
      "wrong there.");
}

std::string report_text(const BenchResult& result) {
  std::string out;
  auto add = [&out](const std::string& part) {
    if (part.empty()) return;
    if (!out.empty()) out += '\n';
    out += part;
  };
  for (const auto& spec : result.learners) {
    if (spec.ablation != Ablation::none) continue;
    add(learner_table(result, learner_name(spec)));
    for (const auto& table : paper_tables(result)) {
      add(paper_table(result, table, learner_name(spec)));
    }
  }
  add(comparison_table(result));
  add(ablation_table(result));
  add(retraining_table(result));
  if (has_learner(result, {LearnerKind::discrete, Ablation::none})) {
    add(discrete_settings_text() + "\n");
  }
  return out;
}

namespace {

nlohmann::ordered_json comparison_json(const BenchResult& result, const LearnerSpec& spec) {
  const Comparison c = compare_with_baseline(result, spec);
  nlohmann::ordered_json j;
  j["learner"] = learner_name(spec);
  j["baseline"] = learner_name({kBaselineKind});
  auto tasks = nlohmann::ordered_json::array();
  for (const auto& row : c.rows) {
    tasks.push_back({{"task", row.task},
                     {"learner_median", optional_json(row.learner_median)},
                     {"baseline_median", optional_json(row.baseline_median)},
                     {"ratio", optional_json(row.ratio())}});
  }
  j["tasks"] = std::move(tasks);
  j["geometric_mean"] = optional_json(c.geometric_mean);
  j["in_mean"] = c.in_mean;
  j["left_out"] = c.left_out;
  return j;
}

nlohmann::ordered_json retraining_json(const RetrainSummary& s) {
  nlohmann::ordered_json j;
  j["task"] = s.task;
  j["learner"] = s.learner;
  j["kind"] = kind_name(s.spec.kind);
  j["change"] = "mirrored";
  j["runs"] = s.runs;
  j["first_solved"] = s.first_solved;
  j["old_policy_passes"] = s.old_policy_passes;
  j["again_solved"] = s.again_solved;
  j["median_again"] = optional_json(s.median_again);
  j["fresh_solved"] = s.fresh_solved;
  j["median_fresh"] = optional_json(s.median_fresh);
  j["ratio_again_fresh"] =
      s.median_again && s.median_fresh
          ? optional_json(std::optional<double>(static_cast<double>(*s.median_again) /
                                                static_cast<double>(*s.median_fresh)))
          : nlohmann::ordered_json(nullptr);
  return j;
}

}  // namespace

std::string bench_json(const BenchResult& result, int indent) {
  nlohmann::ordered_json doc;
  doc["base_seed"] = result.base_seed;
  doc["runs"] = result.runs;
  doc["cap"] = result.cap;
  auto results = nlohmann::ordered_json::array();
  for (const auto& s : result.results) {
    nlohmann::ordered_json j;
    j["task"] = s.task;
    j["learner"] = s.learner;
    j["runs"] = s.runs;
    j["solved"] = s.solved;
    j["median_iterations"] = optional_json(s.median_iterations);
    j["p90_iterations"] = optional_json(s.p90_iterations);
    j["mean_action_us"] = round_3(s.mean_action_us);
    j["p99_action_us"] = round_3(s.p99_action_us);
    j["mean_train_us"] = round_3(s.mean_train_us);
    j["p99_train_us"] = round_3(s.p99_train_us);
    j["kind"] = kind_name(s.spec.kind);
    j["ablation"] = s.spec.ablation == Ablation::none
                        ? nlohmann::ordered_json(nullptr)
                        : nlohmann::ordered_json(std::string(ablation_name(s.spec.ablation)));
    if (!s.pretraining_iterations.empty()) {
      j["pretraining"] = {
          {"solved", solved_count(s.pretraining_iterations)},
          {"median_iterations", optional_json(iteration_quantile(s.pretraining_iterations, 0.5))}};
    }
    results.push_back(std::move(j));
  }
  doc["results"] = std::move(results);
  if (has_learner(result, {LearnerKind::discrete, Ablation::none})) {
    doc["discrete_settings"] = discrete_settings_json();
  }
  if (has_learner(result, {kBaselineKind})) {
    auto comparisons = nlohmann::ordered_json::array();
    for (const auto& spec : compared_learners(result)) {
      comparisons.push_back(comparison_json(result, spec));
    }
    doc["comparison"] = std::move(comparisons);
  }
  if (!result.retraining.empty()) {
    auto retraining = nlohmann::ordered_json::array();
    for (const auto& s : result.retraining) retraining.push_back(retraining_json(s));
    doc["retraining"] = std::move(retraining);
  }
  return doc.dump(indent) + "\n";
}

std::string learning_curves_svg(const BenchResult& result) {
  constexpr double kLeft = 70, kTop = 40, kBottom = 60;
  constexpr double kPlotW = 580, kPlotH = 420;
  // The legend is as wide as its longest entry needs (about 7 px per character at 12 px), and at
  // least 250 px.
  std::size_t longest = 0;
  for (const auto& s : result.results) {
    longest = std::max(longest, display_width(s.task + " / " + s.learner));
  }
  const double legend_width = std::max(250.0, 60.0 + 7.0 * static_cast<double>(longest));
  const double width = kLeft + kPlotW + legend_width;
  constexpr double kLegendRow = 18;  // px per legend entry; a long legend makes the image taller
  const double height = std::max(kTop + kPlotH + kBottom,
                                  kTop + 20 + kLegendRow * static_cast<double>(result.results.size()));
  constexpr std::array<const char*, 10> kColors = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                                   "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
                                                   "#bcbd22", "#17becf"};
  constexpr std::array<const char*, 4> kDashes = {"", "6 4", "2 3", "8 3 2 3"};
  const double cap = static_cast<double>(std::max<std::size_t>(result.cap, 1));
  auto x_of = [&](double iteration) { return kLeft + kPlotW * iteration / cap; };
  auto y_of = [&](double share) { return kTop + kPlotH * (1.0 - share); };
  auto num = [](double v) { return printf_string("%.2f", v); };

  std::ostringstream svg;
  svg << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\""
      << height << "\" viewBox=\"0 0 " << width << ' ' << height
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << kLeft + kPlotW / 2 << "\" y=\"22\" text-anchor=\"middle\" "
      << "font-size=\"15\">Share of runs solved by reward iteration (" << result.runs
      << " runs, base seed " << result.base_seed << ")</text>\n";

  // Grid, ticks and tick labels.
  const double x_step = nice_step(cap / 5.0);
  for (double x = 0; x <= cap + 1e-9; x += x_step) {
    svg << "<line x1=\"" << num(x_of(x)) << "\" y1=\"" << kTop << "\" x2=\"" << num(x_of(x))
        << "\" y2=\"" << kTop + kPlotH << "\" stroke=\"#e0e0e0\"/>\n"
        << "<text x=\"" << num(x_of(x)) << "\" y=\"" << kTop + kPlotH + 18
        << "\" text-anchor=\"middle\">" << x << "</text>\n";
  }
  for (int i = 0; i <= 4; ++i) {
    const double share = i / 4.0;
    svg << "<line x1=\"" << kLeft << "\" y1=\"" << num(y_of(share)) << "\" x2=\""
        << kLeft + kPlotW << "\" y2=\"" << num(y_of(share)) << "\" stroke=\"#e0e0e0\"/>\n"
        << "<text x=\"" << kLeft - 8 << "\" y=\"" << num(y_of(share) + 4)
        << "\" text-anchor=\"end\">" << i * 25 << "%</text>\n";
  }
  // Axes and titles.
  svg << "<line x1=\"" << kLeft << "\" y1=\"" << kTop + kPlotH << "\" x2=\"" << kLeft + kPlotW
      << "\" y2=\"" << kTop + kPlotH << "\" stroke=\"black\"/>\n"
      << "<line x1=\"" << kLeft << "\" y1=\"" << kTop << "\" x2=\"" << kLeft << "\" y2=\""
      << kTop + kPlotH << "\" stroke=\"black\"/>\n"
      << "<text x=\"" << kLeft + kPlotW / 2 << "\" y=\"" << kTop + kPlotH + 45
      << "\" text-anchor=\"middle\">reward iteration</text>\n"
      << "<text x=\"18\" y=\"" << kTop + kPlotH / 2 << "\" text-anchor=\"middle\" "
      << "transform=\"rotate(-90 18 " << kTop + kPlotH / 2 << ")\">runs solved</text>\n";

  // One line per pair: colour by task, dash by learner; legend on the right.
  double legend_y = kTop + 8;
  for (const auto& s : result.results) {
    const auto task_index = static_cast<std::size_t>(
        std::find(result.tasks.begin(), result.tasks.end(), s.task) - result.tasks.begin());
    const auto learner_index = static_cast<std::size_t>(
        std::find(result.learners.begin(), result.learners.end(), s.spec) -
        result.learners.begin());
    const char* color = kColors[task_index % kColors.size()];
    const char* dash = kDashes[learner_index % kDashes.size()];
    const std::string dash_attr =
        *dash ? std::string(" stroke-dasharray=\"") + dash + "\"" : std::string();

    svg << "<polyline fill=\"none\" stroke=\"" << color << "\" stroke-width=\"1.8\"" << dash_attr
        << " points=\"" << num(x_of(0)) << ',' << num(y_of(0));
    double previous = 0.0;
    for (std::size_t i = 1; i <= s.solved_share.size(); ++i) {
      const double share = s.solved_share[i - 1];
      if (share != previous || i == s.solved_share.size()) {
        // A step: hold the previous share up to this iteration, then rise.
        svg << ' ' << num(x_of(static_cast<double>(i))) << ',' << num(y_of(previous)) << ' '
            << num(x_of(static_cast<double>(i))) << ',' << num(y_of(share));
        previous = share;
      }
    }
    svg << "\"/>\n";

    const double lx = kLeft + kPlotW + 20;
    svg << "<line x1=\"" << lx << "\" y1=\"" << legend_y << "\" x2=\"" << lx + 30 << "\" y2=\""
        << legend_y << "\" stroke=\"" << color << "\" stroke-width=\"1.8\"" << dash_attr << "/>\n"
        << "<text x=\"" << lx + 38 << "\" y=\"" << legend_y + 4 << "\">"
        << xml_escape(s.task + " / " + s.learner) << "</text>\n";
    legend_y += kLegendRow;
  }
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace fido::bench
