// Persistence of the whole KernelQLearner (persist/learner_io.h). Each persisted field is listed
// once below, in its place in the file; archive.h says how to add or remove one. The memory's
// Cholesky factor is stored, not recomputed, so that a loaded learner continues bit for bit.
#include <algorithm>
#include <array>
#include <cmath>

#include "fido/errors.h"
#include "fido/kernel_q_learner.h"
#include "persist/archive.h"
#include "persist/learner_io.h"
#include "persist/model_format.h"
#include "rl/kernel/kernel_q_learner_impl.h"

namespace fido::persist {

template <class Ar, Persisted<KernelQLearnerConfig> C>
void serialize(Ar& ar, C& c) {
  ar(c.state_dims, "state_dims");
  ar(c.action_min, "action_min");
  ar(c.action_max, "action_max");
  ar(c.seed, "seed");
  ar(c.memory_capacity, "memory_capacity");
  ar(c.discount, "discount");
  ar(c.targets_per_reward, "targets_per_reward");
  ar(c.state_length_scales, "state_length_scales");
  ar(c.action_length_scales, "action_length_scales");
  ar(c.linear_weights, "linear_weights");
  ar(c.noise_variances, "noise_variances");
  ar(c.state_degrees, "state_degrees");
  ar.since(3, c.shared_action_weights, "shared_action_weights");
  // Files from before the shared action term load without it, and behave as they did.
  if constexpr (Ar::loading) {
    if (ar.version() < 3) c.shared_action_weights = {0.0};
  }
  ar(c.state_length_prior, "state_length_prior");
  ar(c.state_length_prior_width, "state_length_prior_width");
  ar(c.local_variance, "local_variance");
  ar.since(4, c.local_variance_scales, "local_variance_scales");
  ar.since(4, c.local_variance_prior_width, "local_variance_prior_width");
  // Files from before the searched local scale load with lambda fixed at 1, and behave as they did.
  if constexpr (Ar::loading) {
    if (ar.version() < 4) {
      c.local_variance_scales = {1.0};
      c.local_variance_prior_width = 0;
    }
  }
  ar(c.pure_action_weight, "pure_action_weight");
  ar(c.search_points, "search_points");
  ar.since(6, c.action_length_hold_points, "action_length_hold_points");
  ar(c.exploration, "exploration");
  ar(c.change_window, "change_window");
  ar(c.change_threshold, "change_threshold");
}

void check_loaded(Reader& ar, const KernelQLearnerConfig& c) { validate_loaded(ar, c); }

namespace {

using Eigen::Index;

std::vector<double> columns(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  return {m.data(), m.data() + m.size()};
}

// A std::vector read from a file as a matrix of `rows` rows, or an error.
Eigen::MatrixXd as_matrix(Reader& ar, const std::vector<double>& values, std::size_t rows, const char* what) {
  if (rows == 0 || values.size() % rows != 0) ar.fail(std::string(what) + " does not fit the config");
  const auto r = static_cast<Index>(rows);
  return Eigen::Map<const Eigen::MatrixXd>(values.data(), r, static_cast<Index>(values.size()) / r);
}

Eigen::VectorXd as_vector(const std::vector<double>& values) {
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Index>(values.size()));
}

template <class Ar>
void finite_values(Ar& ar, const std::vector<double>& values, const char* what) {
  for (double v : values) ar.require_finite(v, what);
}

}  // namespace

template <class Ar, Persisted<KernelQLearner::Impl> M>
void serialize_state(Ar& ar, M& m) {
  const KernelQLearnerConfig& c = m.config;
  const std::size_t dx = m.shape.input_dims();
  ar(m.rng, "random generator");

  // The memory: points, rewards, next states, targets, the factor's lower triangle, alpha.
  std::vector<double> inputs, rewards, next_states, targets, factor, alpha;
  double jitter = 0;
  if constexpr (!Ar::loading) {
    const std::size_t n = m.model.size();
    inputs = columns(m.model.inputs());
    rewards.reserve(n);
    next_states.reserve(n * c.state_dims);
    for (std::size_t i = 0; i < n; ++i) {
      rewards.push_back(m.model.reward(i));
      const auto s = m.model.next_state(i);
      next_states.insert(next_states.end(), s.begin(), s.end());
    }
    targets = columns(m.model.targets());
    factor.resize(n * (n + 1) / 2);
    m.model.factor().lower_triangle(factor.data());
    alpha = columns(m.model.alpha());
    jitter = m.model.jitter();
  }
  ar(jitter, "memory jitter");
  ar(inputs, "memory inputs");
  ar(rewards, "memory rewards");
  ar(next_states, "memory next states");
  ar(targets, "memory targets");
  ar(factor, "memory factor");
  ar(alpha, "memory alpha");
  // Since version 5: how each point was credited (learn_credited); older files have none.
  std::vector<double> noise_scales, credit_weights;
  std::vector<std::uint64_t> groups;
  if constexpr (!Ar::loading) {
    noise_scales = columns(m.model.noise_scales());
    for (std::size_t i = 0; i < m.model.size(); ++i) {
      credit_weights.push_back(m.model.credit_weight(i));
      groups.push_back(m.model.group(i));
    }
  }
  ar.since(5, noise_scales, "memory noise scales");
  ar.since(5, credit_weights, "memory credit weights");
  ar.since(5, groups, "memory credit groups");
  ar.since(5, m.next_group, "next credit group");
  if constexpr (Ar::loading) {
    if (ar.version() < 5) {
      noise_scales.assign(rewards.size(), 1.0);
      credit_weights.assign(rewards.size(), 1.0);
      groups.assign(rewards.size(), 0);
    }
  }

  // The hyperparameter search: the grid point in use, and the sweep in progress. A grid index is
  // written as its first five axes (all that version 2 had) and, since version 3, the later axes
  // apart (kLaterAxes per index): the shared action weight's index and, since version 4, the local
  // scale's.
  using FirstAxes = std::array<std::size_t, 5>;
  constexpr std::size_t kLaterAxes = rl::kernel::kAxes - 5;
  static_assert(kLaterAxes == 2);
  FirstAxes centre{};
  std::vector<FirstAxes> candidates;
  std::vector<std::size_t> centre_later, candidates_later;
  std::vector<double> scores, snapshot_inputs, snapshot_targets, snapshot_noise_scales;
  if constexpr (!Ar::loading) {
    const auto& sweep = m.search.sweep();
    std::copy_n(m.search.centre().begin(), 5, centre.begin());
    centre_later.assign(m.search.centre().begin() + 5, m.search.centre().end());
    for (const rl::kernel::GridIndex& g : sweep.candidates) {
      FirstAxes first{};
      std::copy_n(g.begin(), 5, first.begin());
      candidates.push_back(first);
      candidates_later.insert(candidates_later.end(), g.begin() + 5, g.end());
    }
    scores = sweep.scores;
    const auto points = static_cast<Index>(sweep.points);
    snapshot_inputs = columns(sweep.inputs.leftCols(points));
    snapshot_targets = columns(sweep.targets.head(points));
    snapshot_noise_scales = columns(sweep.noise_scales.head(points));
  }
  ar(centre, "hyperparameter grid index");
  ar(candidates, "hyperparameter candidates");
  ar.since(3, centre_later, "hyperparameter grid index, later axes");
  ar.since(3, candidates_later, "hyperparameter candidates, later axes");
  ar(scores, "hyperparameter scores");
  ar(snapshot_inputs, "hyperparameter snapshot inputs");
  ar(snapshot_targets, "hyperparameter snapshot targets");
  ar.since(5, snapshot_noise_scales, "hyperparameter snapshot noise scales");
  if constexpr (Ar::loading) {
    if (ar.version() < 5) snapshot_noise_scales.assign(snapshot_targets.size(), 1.0);
  }

  if constexpr (Ar::loading) {
    ar.require_finite(jitter, "memory jitter");
    ar.require(jitter >= 0, "the memory's jitter is negative");
    for (const auto* v : {&inputs, &rewards, &next_states, &targets, &factor, &alpha, &snapshot_inputs,
                          &snapshot_targets}) {
      finite_values(ar, *v, "a memory value");
    }
    // A point's noise scale is 1 / its responsibility, which is at least kMinResponsibility.
    for (const auto* v : {&noise_scales, &snapshot_noise_scales}) {
      for (double x : *v) {
        ar.require(x >= 1 && x <= 1 / rl::kernel::kMinResponsibility, "a noise scale is outside [1, 1000]");
      }
    }
    for (double w : credit_weights) ar.require(w > 0 && w <= 1, "a credit weight is outside (0, 1]");
    ar.require(m.next_group >= 1, "the next credit group is 0");
    for (std::uint64_t g : groups) ar.require(g < m.next_group, "a credit group is not yet given");
    for (double s : scores) {
      // A score may be -infinity (a candidate whose matrix did not factor), never NaN or +inf.
      ar.require(!std::isnan(s) && s != std::numeric_limits<double>::infinity(), "a hyperparameter score is not valid");
    }
    const std::size_t n = rewards.size();
    ar.require(n <= c.memory_capacity && inputs.size() == n * dx && next_states.size() == n * c.state_dims &&
                   targets.size() == n && alpha.size() == n && noise_scales.size() == n &&
                   credit_weights.size() == n && groups.size() == n,
               "the memory does not fit the config");
    ar.require(snapshot_noise_scales.size() == snapshot_targets.size(), "the hyperparameter snapshot does not fit");
    if (ar.version() < 3) {
      centre_later.assign(kLaterAxes, 0);
      candidates_later.assign(kLaterAxes * candidates.size(), 0);
    } else if (ar.version() < 4) {
      // One later axis per index (the shared weight's); the local scale's grid is {1}: index 0.
      ar.require(centre_later.size() == 1 && candidates_later.size() == candidates.size(),
                 "the hyperparameter candidates do not fit");
      centre_later.push_back(0);
      std::vector<std::size_t> widened;
      for (std::size_t shared : candidates_later) widened.insert(widened.end(), {shared, 0});
      candidates_later = std::move(widened);
    }
    ar.require(centre_later.size() == kLaterAxes && candidates_later.size() == kLaterAxes * candidates.size(),
               "the hyperparameter candidates do not fit");
    const auto whole = [](const FirstAxes& first, const std::size_t* later) {
      rl::kernel::GridIndex g{};
      std::copy(first.begin(), first.end(), g.begin());
      std::copy_n(later, kLaterAxes, g.begin() + 5);
      return g;
    };
    std::vector<rl::kernel::GridIndex> whole_candidates;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      whole_candidates.push_back(whole(candidates[i], candidates_later.data() + kLaterAxes * i));
    }
    if (!m.search.restore(whole(centre, centre_later.data()), std::move(whole_candidates), std::move(scores),
                          snapshot_inputs.empty() ? Eigen::MatrixXd(static_cast<Index>(dx), 0)
                                                  : as_matrix(ar, snapshot_inputs, dx, "the hyperparameter snapshot"),
                          as_vector(snapshot_targets), as_vector(snapshot_noise_scales))) {
      ar.fail("the hyperparameter search does not fit the config");
    }
    const Eigen::MatrixXd input_matrix =
        n == 0 ? Eigen::MatrixXd(static_cast<Index>(dx), 0) : as_matrix(ar, inputs, dx, "the memory inputs");
    const Eigen::MatrixXd next_matrix = n == 0 ? Eigen::MatrixXd(static_cast<Index>(c.state_dims), 0)
                                               : as_matrix(ar, next_states, c.state_dims, "the memory next states");
    if (!m.model.restore(m.search.current(), jitter, input_matrix, as_vector(rewards), next_matrix,
                         as_vector(targets), factor, as_vector(alpha), as_vector(noise_scales),
                         as_vector(credit_weights), groups)) {
      ar.fail("the memory's factor is not valid");
    }
  }

  ar(m.target_cursor, "target cursor");
  ar(m.change_statistic, "change statistic");
  ar(m.change_run, "change run");
  ar(m.rewards, "reward count");
  ar(m.hyperparameter_moves, "hyperparameter moves");
  ar(m.changes_detected, "changes detected");
  ar(m.last_uncertainty, "uncertainty");
  ar(m.pending, "pending flag");
  ar(m.pending_state, "pending state");
  ar(m.pending_action, "pending action");
  ar(m.prepared, "prepared flag");
  ar(m.prepared_state, "prepared state");
  ar(m.prepared_action, "prepared action");
  ar(m.prepared_uncertainty, "prepared uncertainty");
  if constexpr (Ar::loading) {
    ar.require(m.target_cursor <= c.memory_capacity && m.change_run <= m.rewards, "a counter is out of range");
    ar.require(std::isfinite(m.change_statistic) && m.change_statistic >= 0, "the change statistic is not valid");
    for (double u : {m.last_uncertainty, m.prepared_uncertainty}) {
      ar.require(u >= 0 && u <= 1, "an uncertainty is outside [0, 1]");
    }
    ar.require(m.pending_state.size() == c.state_dims && m.prepared_state.size() == c.state_dims &&
                   m.pending_action.size() == c.action_dims() && m.prepared_action.size() == c.action_dims(),
               "the pending action does not fit the config");
    for (const auto* v : {&m.pending_state, &m.prepared_state}) {
      for (double x : *v) ar.require(std::isfinite(x) && std::abs(x) <= kStateLimit, "a stored state is out of range");
    }
    for (const auto* v : {&m.pending_action, &m.prepared_action}) {
      for (double x : *v) ar.require(x >= -1 && x <= 1, "a stored action is outside the box");
    }
  }
}

}  // namespace fido::persist

namespace fido {

std::vector<std::uint8_t> KernelQLearner::to_bytes() const {
  return persist::encode_model(persist::ModelKind::kernel_q_learner, *impl_);
}

KernelQLearner KernelQLearner::from_bytes(std::span<const std::uint8_t> bytes, const std::string& source) {
  return KernelQLearner(persist::decode_model<Impl>(bytes, persist::ModelKind::kernel_q_learner, source));
}

KernelQLearner KernelQLearner::from_bytes(std::span<const std::uint8_t> bytes) {
  return from_bytes(bytes, "<memory>");
}

#if !defined(FIDO_NO_FILESYSTEM)
void KernelQLearner::save(const std::filesystem::path& file) const {
  persist::write_file_atomically(file, to_bytes());
}

KernelQLearner KernelQLearner::load(const std::filesystem::path& file) {
  return from_bytes(persist::read_file(file), file.string());
}
#endif

}  // namespace fido
