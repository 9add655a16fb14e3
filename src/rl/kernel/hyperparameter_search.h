// Choosing the kernel's hyperparameters from the data, with no per-task tuning: maximum a
// posteriori over grids of values, that is, the log marginal likelihood of the stored targets
//   ln p(y | theta) = -1/2 y^T A^-1 y - 1/2 ln det A - n/2 ln 2 pi,   A = K_theta + noise I,
// plus a log-normal prior on the state length-scale, ln p(ls) = -(ln ls - ln median)^2 / (2 w^2)
// (without it, the likelihood picks badly while the states of one trial barely move), and one of
// median 1 on the local part's scale lambda (its prior variance is v * lambda),
// ln p(lambda) = -(ln lambda)^2 / (2 wl^2): a handful of rewards says little about an amplitude,
// and without the prior lambda jumps from grid end to grid end on the quick tasks (flash 8 -> 10
// rewards, docs/algorithm.md).
//
// While the data do not show that the response varies at all, they say nothing about how fast it
// varies, and the marginal likelihood then favours the longest action length-scale for the
// plainest of reasons: a flat response fits flat data. On a task whose first rewards are all -1
// (every corner of the box), that choice spreads those -1s over the untried middle of the box, so
// that optimism goes on trying corners. So while the memory holds at most
// KernelQLearnerConfig::action_length_hold_points (32, as kFullSweepPoints below, by default)
// points, the learner's sweeps leave the action length-scale where it is as long as a constant
// explains the targets at least as well as the model in use (targets_show_variation() below).
// The state length-scale has its prior for the same reason. (Without the limit on points, live
// training's credit, which shrinks each reward about eightfold, made informative targets look
// flat against the absolute noise grid: docs/algorithm.md.)
//
// The search climbs the grid: a sweep scores the current point and its neighbours (one step along
// each axis) and moves to the best. While the memory holds at most kFullSweepPoints points a
// whole sweep runs in one reward; beyond, one candidate is scored per reward on a snapshot of the
// data taken when the sweep began, which keeps reward()'s cost at one factorisation at most.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "rl/kernel/combined_kernel.h"
#include "rl/kernel/transition_model.h"

namespace fido::rl::kernel {

inline constexpr std::size_t kFullSweepPoints = 32;
// state length, action length, linear weight, noise, degree, shared action weight, local scale
inline constexpr std::size_t kAxes = 7;
// The shared action weight's axis is the kernel's structure, not a smooth scale: whether a
// response over the action is shared by every state. Each sweep scores all its values, so that
// the search can jump to the structure the data favour instead of climbing to it one step per
// sweep. Every other axis is smooth: a sweep tries one step either way.
inline constexpr std::size_t kActionLengthAxis = 1;
inline constexpr std::size_t kSharedWeightAxis = 5;
inline constexpr std::size_t kLocalScaleAxis = 6;
inline constexpr std::size_t kStructureAxes = 1;
inline constexpr bool is_structure_axis(std::size_t axis) { return axis == kSharedWeightAxis; }
inline constexpr std::size_t kMaxGridValues = 16;  // the most values of one axis (validate())
// The most candidates of one sweep: the centre, two neighbours on each smooth axis, and every
// other value of each structure axis.
inline constexpr std::size_t kMaxCandidates =
    1 + 2 * (kAxes - kStructureAxes) + kStructureAxes * (kMaxGridValues - 1);
using GridIndex = std::array<std::size_t, kAxes>;

struct HyperparameterAxes {
  std::vector<double> state_lengths, action_lengths, linear_weights, noise_variances;
  std::vector<std::size_t> state_degrees;
  std::vector<double> shared_weights;
  std::vector<double> local_scales = {1.0};
  double state_length_prior = 0.7;
  double state_length_prior_width = 0.3;  // 0: no prior
  double local_scale_prior_width = 0;     // of ln lambda, median 1; 0: no prior

  std::size_t axis_size(std::size_t axis) const;
  Hyperparameters at(const GridIndex& index) const;
  // Where the search starts: the state length nearest its prior's median, the local scale nearest
  // 1, and the middle (lower middle) of every other axis.
  GridIndex start() const;
};

// The log posterior (up to a constant) of hyperparameters h for targets y at inputs x (one
// column each), using `gram` (at least n x n) as scratch. noise_scales: each point's multiplier of
// the noise variance (TransitionModel::noise_scale), or empty for 1 everywhere.
double log_posterior(const KernelShape& shape, const HyperparameterAxes& axes, const Hyperparameters& h,
                     const Eigen::Ref<const Eigen::MatrixXd>& inputs,
                     const Eigen::Ref<const Eigen::VectorXd>& targets, Eigen::MatrixXd& gram,
                     Eigen::VectorXd& scratch,
                     const Eigen::Ref<const Eigen::VectorXd>& noise_scales = Eigen::VectorXd());

// ln p(y) for the model that ignores the inputs: y ~ N(0, t 1 1^T + noise I), one unknown
// constant of prior variance t on top of the noise, at the t that maximises it,
// t = max(0, ((sum y)^2 / n - noise) / n). By the matrix determinant lemma and Sherman-Morrison:
//   ln p = -1/2 (y.y - t (sum y)^2 / (noise + n t)) / noise - 1/2 (n ln noise + ln(1 + n t / noise))
//          - n/2 ln 2 pi.
// 0 for no targets.
double constant_log_likelihood(const Eigen::Ref<const Eigen::VectorXd>& targets, double noise_variance);

// True when the model explains its targets better than a constant does at the same noise
// (TransitionModel::log_likelihood() > constant_log_likelihood()); false for fewer than 2 points.
bool targets_show_variation(const TransitionModel& model);

class HyperparameterSearch {
 public:
  HyperparameterSearch(const KernelShape& shape, HyperparameterAxes axes, std::size_t capacity);

  const HyperparameterAxes& axes() const { return axes_; }
  const GridIndex& centre() const { return centre_; }
  Hyperparameters current() const { return axes_.at(centre_); }

  // One step of the search on the model's data; true when the centre moved (the caller then sets
  // the model's hyperparameters to current()). hold_action_length: a sweep that begins at this
  // step does not try the action length-scale's neighbours (a sweep in progress goes on as begun).
  bool step(const TransitionModel& model, bool hold_action_length = false);
  void reset();
  // Drops the sweep in progress (its snapshot no longer describes the memory).
  void abandon_sweep();

  // The sweep in progress, for persistence.
  struct Sweep {
    std::vector<GridIndex> candidates;  // [0] is the centre
    std::vector<double> scores;         // of candidates[0 .. scores.size())
    std::size_t points = 0;             // the data snapshot's size (0: a one-reward sweep)
    Eigen::MatrixXd inputs;             // input_dims x capacity: the snapshot in its first points
    Eigen::VectorXd targets;            // capacity
    Eigen::VectorXd noise_scales;       // capacity: the snapshot's, in its first points
  };
  const Sweep& sweep() const { return sweep_; }
  // False when the state does not fit the axes or the capacity.
  bool restore(const GridIndex& centre, std::vector<GridIndex> candidates, std::vector<double> scores,
               const Eigen::MatrixXd& inputs, const Eigen::VectorXd& targets,
               const Eigen::VectorXd& noise_scales);

 private:
  void begin_sweep(bool hold_action_length);
  // Moves to the best candidate scored; true when that is not the centre.
  bool finish_sweep();
  double score(const GridIndex& index, const Eigen::Ref<const Eigen::MatrixXd>& inputs,
               const Eigen::Ref<const Eigen::VectorXd>& targets,
               const Eigen::Ref<const Eigen::VectorXd>& noise_scales);

  KernelShape shape_;
  HyperparameterAxes axes_;
  std::size_t capacity_;
  GridIndex centre_;
  Sweep sweep_;
  Eigen::MatrixXd gram_;     // capacity x capacity
  Eigen::VectorXd scratch_;  // capacity
};

}  // namespace fido::rl::kernel
