#include "rl/kernel/hyperparameter_search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Cholesky>

#include "fido/assert.h"

namespace fido::rl::kernel {

using Eigen::Index;

std::size_t HyperparameterAxes::axis_size(std::size_t axis) const {
  switch (axis) {
    case 0: return state_lengths.size();
    case 1: return action_lengths.size();
    case 2: return linear_weights.size();
    case 3: return noise_variances.size();
    case 4: return state_degrees.size();
    case 5: return shared_weights.size();
    default: return local_scales.size();
  }
}

Hyperparameters HyperparameterAxes::at(const GridIndex& i) const {
  return {state_lengths[i[0]], action_lengths[i[1]], linear_weights[i[2]], noise_variances[i[3]],
          state_degrees[i[4]], shared_weights[i[5]], local_scales[i[6]]};
}

namespace {

// The index of the grid value nearest `target` in log scale (the first of a tie).
std::size_t nearest_in_log(const std::vector<double>& grid, double target) {
  std::size_t best = 0;
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const double gap = std::abs(std::log(grid[i] / target));
    if (gap < nearest) {
      nearest = gap;
      best = i;
    }
  }
  return best;
}

}  // namespace

GridIndex HyperparameterAxes::start() const {
  GridIndex index{};
  for (std::size_t axis = 1; axis < kAxes; ++axis) index[axis] = (axis_size(axis) - 1) / 2;
  index[0] = nearest_in_log(state_lengths, state_length_prior);
  index[kLocalScaleAxis] = nearest_in_log(local_scales, 1.0);
  return index;
}

double log_posterior(const KernelShape& shape, const HyperparameterAxes& axes, const Hyperparameters& h,
                     const Eigen::Ref<const Eigen::MatrixXd>& inputs,
                     const Eigen::Ref<const Eigen::VectorXd>& targets, Eigen::MatrixXd& gram,
                     Eigen::VectorXd& scratch, const Eigen::Ref<const Eigen::VectorXd>& noise_scales) {
  const Index n = inputs.cols();
  FIDO_ASSERT(noise_scales.size() == 0 || noise_scales.size() == n);
  auto a = gram.topLeftCorner(n, n);
  for (Index j = 0; j < n; ++j) {
    for (Index i = j; i < n; ++i) a(i, j) = kernel(shape, h, inputs.col(i).data(), inputs.col(j).data());
    a(j, j) += noise_scales.size() == 0 ? h.noise_variance : h.noise_variance * noise_scales(j);
  }
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(a);
  if (llt.info() != Eigen::Success) return -std::numeric_limits<double>::infinity();
  auto z = scratch.head(n);
  z = targets;
  llt.matrixL().solveInPlace(z);
  double log_det_half = 0;
  for (Index i = 0; i < n; ++i) log_det_half += std::log(a(i, i));
  double lp = -0.5 * z.squaredNorm() - log_det_half -
              0.5 * static_cast<double>(n) * std::log(2 * std::numbers::pi);
  if (axes.state_length_prior_width > 0) {
    const double g = std::log(h.state_length / axes.state_length_prior) / axes.state_length_prior_width;
    lp -= 0.5 * g * g;
  }
  if (axes.local_scale_prior_width > 0) {
    const double g = std::log(h.local_scale) / axes.local_scale_prior_width;
    lp -= 0.5 * g * g;
  }
  return std::isfinite(lp) ? lp : -std::numeric_limits<double>::infinity();
}

double constant_log_likelihood(const Eigen::Ref<const Eigen::VectorXd>& targets, double noise_variance) {
  const auto n = static_cast<double>(targets.size());
  if (targets.size() == 0) return 0;
  const double sum = targets.sum(), squares = targets.squaredNorm();
  const double t = std::max(0.0, (sum * sum / n - noise_variance) / n);
  const double quadratic = (squares - t * sum * sum / (noise_variance + n * t)) / noise_variance;
  const double log_det = n * std::log(noise_variance) + std::log1p(n * t / noise_variance);
  return -0.5 * quadratic - 0.5 * log_det - 0.5 * n * std::log(2 * std::numbers::pi);
}

bool targets_show_variation(const TransitionModel& model) {
  if (model.size() < 2) return false;
  const double noise = model.hyperparameters().noise_variance + model.jitter();
  return model.log_likelihood() > constant_log_likelihood(model.targets(), noise);
}

HyperparameterSearch::HyperparameterSearch(const KernelShape& shape, HyperparameterAxes axes,
                                           std::size_t capacity)
    : shape_(shape),
      axes_(std::move(axes)),
      capacity_(capacity),
      centre_(axes_.start()),
      gram_(static_cast<Index>(capacity), static_cast<Index>(capacity)),
      scratch_(static_cast<Index>(capacity)) {
  sweep_.candidates.reserve(kMaxCandidates);
  sweep_.scores.reserve(kMaxCandidates);
  sweep_.inputs.resize(static_cast<Index>(shape.input_dims()), static_cast<Index>(capacity));
  sweep_.targets.resize(static_cast<Index>(capacity));
  sweep_.noise_scales.resize(static_cast<Index>(capacity));
}

void HyperparameterSearch::reset() {
  centre_ = axes_.start();
  abandon_sweep();
}

void HyperparameterSearch::abandon_sweep() {
  sweep_.candidates.clear();
  sweep_.scores.clear();
  sweep_.points = 0;
}

void HyperparameterSearch::begin_sweep(bool hold_action_length) {
  sweep_.candidates.clear();
  sweep_.scores.clear();
  sweep_.candidates.push_back(centre_);
  for (std::size_t axis = 0; axis < kAxes; ++axis) {
    if (is_structure_axis(axis)) {
      for (std::size_t i = 0; i < axes_.axis_size(axis); ++i) {
        if (i == centre_[axis]) continue;
        GridIndex other = centre_;
        other[axis] = i;
        sweep_.candidates.push_back(other);
      }
      continue;
    }
    if (hold_action_length && axis == kActionLengthAxis) continue;
    if (centre_[axis] > 0) {
      GridIndex lower = centre_;
      --lower[axis];
      sweep_.candidates.push_back(lower);
    }
    if (centre_[axis] + 1 < axes_.axis_size(axis)) {
      GridIndex upper = centre_;
      ++upper[axis];
      sweep_.candidates.push_back(upper);
    }
  }
}

double HyperparameterSearch::score(const GridIndex& index, const Eigen::Ref<const Eigen::MatrixXd>& inputs,
                                   const Eigen::Ref<const Eigen::VectorXd>& targets,
                                   const Eigen::Ref<const Eigen::VectorXd>& noise_scales) {
  return log_posterior(shape_, axes_, axes_.at(index), inputs, targets, gram_, scratch_, noise_scales);
}

bool HyperparameterSearch::finish_sweep() {
  std::size_t best = 0;
  for (std::size_t i = 1; i < sweep_.scores.size(); ++i) {
    if (sweep_.scores[i] > sweep_.scores[best]) best = i;
  }
  const bool moved = best != 0;
  centre_ = sweep_.candidates[best];
  sweep_.candidates.clear();
  sweep_.scores.clear();
  sweep_.points = 0;
  return moved;
}

bool HyperparameterSearch::step(const TransitionModel& model, bool hold_action_length) {
  const std::size_t n = model.size();
  if (n < 2) return false;
  if (sweep_.candidates.empty()) {
    begin_sweep(hold_action_length);
    if (sweep_.candidates.size() == 1) {  // every axis has one value: nothing to search
      sweep_.candidates.clear();
      return false;
    }
    if (n <= kFullSweepPoints) {
      for (const GridIndex& c : sweep_.candidates) {
        sweep_.scores.push_back(score(c, model.inputs(), model.targets(), model.noise_scales()));
      }
      return finish_sweep();
    }
    const auto points = static_cast<Index>(n);
    sweep_.points = n;
    sweep_.inputs.leftCols(points) = model.inputs();
    sweep_.targets.head(points) = model.targets();
    sweep_.noise_scales.head(points) = model.noise_scales();
  }
  const auto points = static_cast<Index>(sweep_.points);
  const GridIndex& next = sweep_.candidates[sweep_.scores.size()];
  sweep_.scores.push_back(score(next, sweep_.inputs.leftCols(points), sweep_.targets.head(points),
                                sweep_.noise_scales.head(points)));
  if (sweep_.scores.size() < sweep_.candidates.size()) return false;
  return finish_sweep();
}

bool HyperparameterSearch::restore(const GridIndex& centre, std::vector<GridIndex> candidates,
                                   std::vector<double> scores, const Eigen::MatrixXd& inputs,
                                   const Eigen::VectorXd& targets, const Eigen::VectorXd& noise_scales) {
  const auto fits = [&](const GridIndex& index) {
    for (std::size_t axis = 0; axis < kAxes; ++axis) {
      if (index[axis] >= axes_.axis_size(axis)) return false;
    }
    return true;
  };
  if (!fits(centre) || candidates.size() > kMaxCandidates || scores.size() >= std::max<std::size_t>(candidates.size(), 1) ||
      static_cast<std::size_t>(inputs.cols()) > capacity_ ||
      (inputs.cols() > 0 && inputs.rows() != static_cast<Index>(shape_.input_dims())) ||
      targets.size() != inputs.cols() || noise_scales.size() != inputs.cols() ||
      (!candidates.empty() && inputs.cols() == 0)) {
    return false;
  }
  for (const GridIndex& c : candidates) {
    if (!fits(c)) return false;
  }
  centre_ = centre;
  sweep_.candidates = std::move(candidates);
  sweep_.scores = std::move(scores);
  sweep_.candidates.reserve(kMaxCandidates);
  sweep_.scores.reserve(kMaxCandidates);
  sweep_.points = static_cast<std::size_t>(inputs.cols());
  sweep_.inputs.leftCols(inputs.cols()) = inputs;
  sweep_.targets.head(targets.size()) = targets;
  sweep_.noise_scales.head(noise_scales.size()) = noise_scales;
  return true;
}

}  // namespace fido::rl::kernel
