#include "fido/bench/live.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <iomanip>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <utility>

#include "fido/bench/run.h"
#include "fido/bench/statistics.h"
#include "fido/control_system.h"
#include "fido/kernel_q_learner.h"
#include "fido/rng.h"

namespace fido::bench {
namespace {

// The person's draws come from a generator of their own, so that they do not shift when a learner
// draws more or fewer numbers ("liveprsn").
constexpr std::uint64_t kPersonSeedSalt = 0x6c69766570727372ULL;

// The learner for the live pace: the kernel learner in its configuration for the credit rule
// (live_training_config: a larger memory for the rule mixture), any other as in lockstep.
std::unique_ptr<Learner> make_live_learner(const LearnerSpec& spec, const sim::TaskSpec& task,
                                           const LivePersonConfig& person, std::uint64_t seed) {
  std::unique_ptr<Learner> learner = make_learner(spec, task, seed);
  if (const auto* kernel = dynamic_cast<const KernelQLearner*>(learner.get())) {
    const CreditRule rule = person.credit_rule.value_or(default_credit_rule(*kernel));
    return std::make_unique<KernelQLearner>(live_training_config(kernel->config(), rule));
  }
  return learner;
}

bool has_learn(LearnerKind kind) { return kind == LearnerKind::fido || kind == LearnerKind::kernel; }

// The live loop on `task` (reset with `seed` first). Fills `out` when given (the counted phase);
// returns the first reward after which the task was solved.
std::optional<std::size_t> train_live(sim::Task& task, Learner& learner,
                                      const LivePersonConfig& person, std::size_t cap,
                                      std::uint64_t seed, LiveRunResult* out) {
  if (dynamic_cast<ControlSystem*>(&learner) == nullptr && dynamic_cast<KernelQLearner*>(&learner) == nullptr) {
    throw std::invalid_argument("run_live: the live person needs a learner with learn() (fido or kernel)");
  }
  Rng rng(seed ^ kPersonSeedSalt);
  const auto next_interval = [&] {
    return person.interval + rng.uniform(-person.interval_jitter, person.interval_jitter);
  };
  DelayedCreditConfig credit_config = person.credit;
  credit_config.rule = person.credit_rule.value_or(default_credit_rule(learner));
  DelayedCredit credit(credit_config);
  const sim::TaskSpec spec = task.spec();
  LiveExplorer explorer(person.explore ? *person.explore : default_live_explorer(learner, person.credit),
                        spec.action_min, spec.action_max);
  task.reset(seed);
  std::vector<double> state = task.observe(), previous_state, previous_action;
  std::vector<double> step_rewards;  // the task's reward of each step, by step
  double reward_time = next_interval();
  double last_reward_time = 0.0;
  std::size_t given = 0;
  // Generous: the cap of rewards at the longest interval, twice over.
  const double max_steps =
      2.0 * static_cast<double>(cap) * (person.interval + person.interval_jitter) * person.rate +
      10.0;
  for (std::size_t k = 0;; ++k) {
    const double now = static_cast<double>(k) / person.rate;
    // The rewards the person gave since the last tick; the transition of the last step is
    // recorded only now, when its next state has been read.
    while (reward_time <= now) {
      const double delay = rng.uniform(person.delay_min, person.delay_max);
      const double rated = std::floor((reward_time - delay) * person.rate);
      if (rated >= 0.0 && rated < static_cast<double>(step_rewards.size())) {
        const double r = step_rewards[static_cast<std::size_t>(rated)];
        const std::size_t reached = credit.reward(reward_time, r, learner);
        ++given;
        if (out != nullptr) {
          out->rewards_run = given;
          out->learn_calls += reached;
          if (given > 1) out->intervals.push_back(reward_time - last_reward_time);
          out->delays.push_back(delay);
        }
        last_reward_time = reward_time;
        if (task.solved(learner)) {
          if (out != nullptr) {
            out->seconds = reward_time;
            out->steps = k;
          }
          return given;
        }
        if (given >= cap) {
          if (out != nullptr) out->steps = k;
          return std::nullopt;
        }
      }
      reward_time += next_interval();
    }
    if (k > 0) {
      credit.record(static_cast<double>(k - 1) / person.rate, previous_state, previous_action,
                    state);
    }
    if (static_cast<double>(k) > max_steps) return std::nullopt;
    std::vector<double> action = explorer.act(now, state, learner);
    step_rewards.push_back(task.step(action));
    previous_state = std::move(state);
    previous_action = std::move(action);
    state = task.observe();
  }
}

std::optional<double> seconds_median(const std::vector<std::optional<double>>& runs) {
  std::vector<double> solved;
  for (const auto& s : runs) {
    if (s) solved.push_back(*s);
  }
  if (runs.empty()) return std::nullopt;
  const std::size_t rank = (runs.size() + 1) / 2;  // ceil(N / 2)
  if (rank > solved.size()) return std::nullopt;
  std::sort(solved.begin(), solved.end());
  return solved[rank - 1];
}

struct LiveItem {
  LiveRunResult live;
  std::optional<std::size_t> lockstep;
};

}  // namespace

void LivePersonConfig::validate() const {
  const auto fail = [](const std::string& field, double value, const std::string& rule) {
    std::ostringstream text;
    text << "LivePersonConfig: " << field << " must be " << rule << ", got " << value;
    throw std::invalid_argument(text.str());
  };
  if (!std::isfinite(rate) || rate <= 0.0 || rate > 1000.0) fail("rate", rate, "in (0, 1000]");
  if (!std::isfinite(interval) || interval <= 0.0) fail("interval", interval, "finite and > 0");
  if (!std::isfinite(interval_jitter) || interval_jitter < 0.0 || interval_jitter >= interval) {
    fail("interval_jitter", interval_jitter, "in [0, interval)");
  }
  if (!std::isfinite(delay_min) || delay_min < 0.0) fail("delay_min", delay_min, "finite, >= 0");
  if (!std::isfinite(delay_max) || delay_max <= delay_min) {
    fail("delay_max", delay_max, "finite and > delay_min");
  }
  credit.validate();
  if (explore) explore->validate();
}

LiveRunResult run_live(sim::Task& task, Learner& learner, const LivePersonConfig& person,
                       std::size_t cap, std::uint64_t seed) {
  person.validate();
  if (cap == 0) throw std::invalid_argument("run_live: cap must be > 0");
  LiveRunResult result;
  if (std::unique_ptr<sim::Task> first = task.pretraining_task()) {
    result.pretrained = true;
    result.pretraining_rewards = train_live(*first, learner, person, cap, seed, nullptr);
  }
  result.rewards = train_live(task, learner, person, cap, seed, &result);
  return result;
}

const LivePairSummary* LiveBenchResult::find(std::string_view task,
                                             std::string_view learner) const {
  for (const auto& pair : results) {
    if (pair.task == task && pair.learner == learner) return &pair;
  }
  return nullptr;
}

LiveBenchResult run_live_bench(const BenchConfig& config, const LivePersonConfig& person,
                               const ProgressCallback& progress) {
  config.validate();
  person.validate();
  if (config.retrain) throw std::invalid_argument("run_live_bench: retrain is not supported");
  for (const auto& spec : config.learners) {
    if (!has_learn(spec.kind)) {
      throw std::invalid_argument("run_live_bench: learner " + learner_name(spec) +
                                  " has no learn(); the live person needs fido or kernel");
    }
  }
  struct Pair {
    std::string task;
    LearnerSpec spec;
  };
  std::vector<Pair> pairs;
  for (const auto& task : config.tasks) {
    for (const auto& spec : config.learners) pairs.push_back({task, spec});
  }
  const std::size_t total = pairs.size() * config.runs;
  std::vector<LiveItem> items(total);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;  // guards done, error and progress calls
  std::size_t done = 0;
  std::exception_ptr error;
  const auto work = [&] {
    for (;;) {
      const std::size_t item = next.fetch_add(1);
      if (item >= total || stop.load()) return;
      try {
        const Pair& pair = pairs[item / config.runs];
        const std::uint64_t seed = config.base_seed + item % config.runs;
        std::unique_ptr<sim::Task> task = config.make_task(pair.task);
        std::unique_ptr<sim::Task> lockstep_task = config.make_task(pair.task);
        if (!task || !lockstep_task) {
          throw std::runtime_error("run_live_bench: make_task returned no task for " + pair.task);
        }
        std::unique_ptr<Learner> learner = make_live_learner(pair.spec, task->spec(), person, seed);
        items[item].live = run_live(*task, *learner, person, config.cap, seed);
        std::unique_ptr<Learner> lockstep = make_learner(pair.spec, task->spec(), seed);
        items[item].lockstep = run_one(*lockstep_task, *lockstep, config.cap, seed).iterations;
        std::lock_guard lock(mutex);
        ++done;
        if (progress) progress(done, total);
      } catch (...) {
        std::lock_guard lock(mutex);
        if (!error) error = std::current_exception();
        stop.store(true);
        return;
      }
    }
  };
  std::vector<std::thread> workers;
  for (std::size_t t = 0; t < std::min(config.jobs, total); ++t) workers.emplace_back(work);
  for (auto& worker : workers) worker.join();
  if (error) std::rethrow_exception(error);

  LiveBenchResult result;
  result.base_seed = config.base_seed;
  result.runs = config.runs;
  result.cap = config.cap;
  result.person = person;
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    LivePairSummary s;
    s.task = pairs[p].task;
    s.learner = learner_name(pairs[p].spec);
    s.runs = config.runs;
    std::size_t rewards = 0, learn_calls = 0;
    for (std::size_t r = 0; r < config.runs; ++r) {
      const LiveItem& item = items[p * config.runs + r];
      s.rewards.push_back(item.live.rewards);
      s.seconds.push_back(item.live.seconds);
      s.lockstep.push_back(item.lockstep);
      rewards += item.live.rewards_run;
      learn_calls += item.live.learn_calls;
    }
    s.solved = solved_count(s.rewards);
    s.median_rewards = iteration_quantile(s.rewards, 0.5);
    s.p90_rewards = iteration_quantile(s.rewards, 0.9);
    s.median_seconds = seconds_median(s.seconds);
    s.mean_learn_calls_per_reward =
        rewards == 0 ? 0.0 : static_cast<double>(learn_calls) / static_cast<double>(rewards);
    s.lockstep_solved = solved_count(s.lockstep);
    s.lockstep_median = iteration_quantile(s.lockstep, 0.5);
    result.results.push_back(std::move(s));
  }
  return result;
}

namespace {

std::string count_text(const std::optional<std::size_t>& value) {
  return value ? std::to_string(*value) : std::string(">cap");
}

}  // namespace

std::string live_report_text(const LiveBenchResult& result) {
  const LivePersonConfig& p = result.person;
  std::ostringstream out;
  out << std::fixed << std::setprecision(1);
  out << "Live person: the learner acts at " << p.rate << " Hz without waiting; a reward every "
      << p.interval << " +- " << p.interval_jitter << " s for the action taken "
      << std::setprecision(2) << p.delay_min << "-" << p.delay_max
      << " s before. Credit: window " << p.credit.window_min << "-" << p.credit.window_max
      << " s, rule "
      << (p.credit_rule ? std::string(credit_rule_name(*p.credit_rule))
                        : std::string("by default (fido: relative, kernel: scaled)"))
      << "; exploring "
      << (p.explore ? std::string(explore_mode_name(p.explore->mode))
                    : std::string("by default (fido: offset, kernel: every)"));
  if (p.explore && p.explore->mode != ExploreMode::every) {
    out << " (hold " << p.explore->hold << " s)";
  }
  out << ".\n"
      << result.runs << " runs (seeds " << result.base_seed << "-"
      << result.base_seed + result.runs - 1 << "), cap " << result.cap << " rewards.\n\n";
  out << std::left << std::setw(22) << "task" << std::setw(10) << "learner" << std::right
      << std::setw(8) << "solved" << std::setw(8) << "median" << std::setw(7) << "p90"
      << std::setw(11) << "median s" << std::setw(11) << "lockstep" << std::setw(8) << "ratio"
      << std::setw(12) << "learns/rwd" << '\n';
  for (const auto& s : result.results) {
    std::string ratio = "-";
    if (s.median_rewards && s.lockstep_median && *s.lockstep_median > 0) {
      std::ostringstream r;
      r << std::fixed << std::setprecision(2)
        << static_cast<double>(*s.median_rewards) / static_cast<double>(*s.lockstep_median);
      ratio = r.str();
    }
    std::string seconds = "-";
    if (s.median_seconds) {
      std::ostringstream t;
      t << std::fixed << std::setprecision(1) << *s.median_seconds;
      seconds = t.str();
    }
    out << std::left << std::setw(22) << s.task << std::setw(10) << s.learner << std::right
        << std::setw(8) << (std::to_string(s.solved) + "/" + std::to_string(s.runs))
        << std::setw(8) << count_text(s.median_rewards) << std::setw(7)
        << count_text(s.p90_rewards) << std::setw(11) << seconds << std::setw(11)
        << count_text(s.lockstep_median) << std::setw(8) << ratio << std::setw(12)
        << std::setprecision(1) << s.mean_learn_calls_per_reward << '\n';
  }
  out << "\nmedian, p90: rewards until solved (unsolved runs count as infinite); median s: "
         "simulated seconds until solved; lockstep: the median rewards of the same learner, task "
         "and seeds in lockstep (docs/benchmark.md); ratio: median / lockstep; learns/rwd: "
         "transitions each reward reached, on average.\n";
  return out.str();
}

std::string live_bench_json(const LiveBenchResult& result) {
  using json = nlohmann::ordered_json;
  const auto opt = [](const auto& value) { return value ? json(*value) : json(nullptr); };
  json j;
  j["person"] = "live";
  j["base_seed"] = result.base_seed;
  j["runs"] = result.runs;
  j["cap"] = result.cap;
  const LivePersonConfig& p = result.person;
  j["rate_hz"] = p.rate;
  j["interval_s"] = p.interval;
  j["interval_jitter_s"] = p.interval_jitter;
  j["delay_s"] = {p.delay_min, p.delay_max};
  j["credit_window_s"] = {p.credit.window_min, p.credit.window_max};
  j["credit_rule"] = p.credit_rule ? std::string(credit_rule_name(*p.credit_rule)) : "default";
  j["explore"] = p.explore ? std::string(explore_mode_name(p.explore->mode)) : "default";
  j["explore_hold_s"] = p.explore ? json(p.explore->hold) : json(nullptr);
  json results = json::array();
  for (const auto& s : result.results) {
    json r;
    r["task"] = s.task;
    r["learner"] = s.learner;
    r["runs"] = s.runs;
    r["solved"] = s.solved;
    r["median_rewards"] = opt(s.median_rewards);
    r["p90_rewards"] = opt(s.p90_rewards);
    r["median_seconds"] = opt(s.median_seconds);
    r["learn_calls_per_reward"] = s.mean_learn_calls_per_reward;
    r["lockstep_solved"] = s.lockstep_solved;
    r["lockstep_median_rewards"] = opt(s.lockstep_median);
    json runs = json::array();
    for (std::size_t i = 0; i < s.rewards.size(); ++i) {
      runs.push_back({{"rewards", opt(s.rewards[i])},
                      {"seconds", opt(s.seconds[i])},
                      {"lockstep_rewards", opt(s.lockstep[i])}});
    }
    r["per_run"] = std::move(runs);
    results.push_back(std::move(r));
  }
  j["results"] = std::move(results);
  return j.dump(2) + "\n";
}

}  // namespace fido::bench
