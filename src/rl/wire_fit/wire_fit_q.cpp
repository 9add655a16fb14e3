#include "rl/wire_fit/wire_fit_q.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "fido/assert.h"

namespace fido::rl {
namespace {

// Largest move of one wire's action per Eq. 6 step, in normalised units. ∂Q/∂a_i grows like
// 1/k near a wire, so unclipped steps would throw wires across the box.
constexpr Scalar kMaxWireMove = 0.25;

// Output weights start this much smaller than Glorot's when the wires are spread, so that the
// initial wires sit at their spread positions whatever the state.
constexpr Scalar kSpreadOutputScale = Scalar(0.1);

bool is_prime(std::size_t n) {
  for (std::size_t f = 2; f * f <= n; ++f) {
    if (n % f == 0) return false;
  }
  return n >= 2;
}

// The i-th point (i >= 1) of the Halton sequence in `dims` dimensions, in [0, 1)^dims: dimension
// d uses the d-th prime as its base.
void halton_point(std::size_t i, std::size_t dims, Eigen::Ref<Vector> out) {
  std::size_t prime = 1;
  for (std::size_t d = 0; d < dims; ++d) {
    do {
      ++prime;
    } while (!is_prime(prime));
    double f = 1.0, r = 0.0;
    for (std::size_t n = i; n > 0; n /= prime) {
      f /= static_cast<double>(prime);
      r += f * static_cast<double>(n % prime);
    }
    out[static_cast<Eigen::Index>(d)] = static_cast<Scalar>(r);
  }
}

}  // namespace

WireFitQ::WireFitQ(const ModelShape& shape, const nn::TrainerConfig& trainer,
                   const WireFitter& fitter, const QUpdateConfig& update,
                   bool spread_initial_wires, Rng& rng)
    : trainer_(trainer), fitter_(fitter), update_(update), action_dims_(shape.action_dims) {
  nn::NetworkShape ns;
  ns.inputs = shape.state_dims;
  ns.hidden = shape.hidden;
  ns.outputs = shape.wires * (shape.action_dims + 1);
  ns.hidden_activation = shape.hidden_activation;
  ns.output_activation = nn::Activation::linear;
  net_ = nn::Network(ns, rng);
  if (spread_initial_wires) {
    net_.parameters().weights.back() *= kSpreadOutputScale;
    Vector& bias = net_.parameters().biases.back();
    const auto stride = static_cast<Eigen::Index>(action_dims_ + 1);
    Vector point(static_cast<Eigen::Index>(action_dims_));
    for (std::size_t w = 0; w < shape.wires; ++w) {
      halton_point(w + 1, action_dims_, point);
      bias.segment(static_cast<Eigen::Index>(w) * stride, stride - 1) =
          (point.array() * Scalar(1.6) - Scalar(0.8)).matrix();
      bias[static_cast<Eigen::Index>(w) * stride + stride - 1] = 0;
    }
  }
  restart_sensitivity();
}

Eigen::Map<const Matrix> WireFitQ::wires(const Eigen::Ref<const Vector>& state,
                                         nn::Network::Workspace& ws) const {
  const Vector& out = net_.forward(state, ws);
  return Eigen::Map<const Matrix>(out.data(), static_cast<Eigen::Index>(action_dims_ + 1),
                                  static_cast<Eigen::Index>(wire_count()));
}

Scalar WireFitQ::max_q(const Eigen::Ref<const Vector>& state, nn::Network::Workspace& ws) const {
  return wires(state, ws).row(static_cast<Eigen::Index>(action_dims_)).maxCoeff();
}

void WireFitQ::descend_wires(const Eigen::Ref<const Vector>& action, Scalar target, Matrix& w) {
  const auto dims = static_cast<Eigen::Index>(action_dims_);
  for (std::size_t step = 0; step < update_.wire_steps; ++step) {
    const Scalar q = fitter_.value_and_gradient(action, w, wire_gradient_);
    const Scalar error = target - q;
    if (std::abs(error) < Scalar(1e-9)) break;
    // w ← w - η ∂(target - Q)²/∂w = w + 2η (target - Q) ∂Q/∂w
    wire_gradient_.topRows(dims) *= Scalar(2) * update_.wire_action_step_size * error;
    wire_gradient_.row(dims) *= Scalar(2) * update_.wire_step_size * error;
    for (Eigen::Index i = 0; i < w.cols(); ++i) {
      auto move = wire_gradient_.col(i).head(dims);
      const Scalar norm = move.norm();
      if (norm > kMaxWireMove) move *= kMaxWireMove / norm;
    }
    w += wire_gradient_;
    w.topRows(dims) = w.topRows(dims).cwiseMax(Scalar(-1)).cwiseMin(Scalar(1));
  }
}

void WireFitQ::fit_network(const Eigen::Ref<const Vector>& state, const Matrix& target_wires,
                           bool state_forwarded) {
  const Eigen::Map<const Vector> target(target_wires.data(), target_wires.size());
  for (std::size_t step = 0; step < update_.network_steps; ++step) {
    // The first step's forward pass is the one update() ran for the old wires (same weights, same
    // state): reusing it gives the same numbers and saves a quarter of an update's passes.
    const Vector& out = step == 0 && state_forwarded ? ws_.activations.back()
                                                     : net_.forward(state, ws_);
    output_gradient_.noalias() = out - target;  // ∂/∂out of ½|out - target|²
    gradient_.zeros_like(net_.parameters());
    net_.backward(ws_, output_gradient_, gradient_);
    if (!gradient_.all_finite()) return;  // never let an overflow into the weights
    trainer_.step(net_.parameters(), gradient_, &applied_);
    // Eq. 10 records Σ_b ∂E/∂w · Δw(b) for every weight.
    for (std::size_t l = 0; l < gradient_.layer_count(); ++l) {
      sensitivity_sum_.weights[l].array() += gradient_.weights[l].array() * applied_.weights[l].array();
      sensitivity_sum_.biases[l].array() += gradient_.biases[l].array() * applied_.biases[l].array();
    }
  }
}

double WireFitQ::update(const Eigen::Ref<const Vector>& state, const Eigen::Ref<const Vector>& action,
                        Scalar reward, const Eigen::Ref<const Vector>& next_state) {
  const Scalar future = update_.discount > 0 ? max_q(next_state, ws_next_) : Scalar(0);
  old_wires_ = wires(state, ws_);
  const Scalar q = fitter_.value(action, old_wires_);
  // Eq. 3: Q(s,a) ← (1-α) Q(s,a) + α (R + γ max Q(s', ·))
  const Scalar target = (Scalar(1) - update_.learning_rate) * q +
                        update_.learning_rate * (reward + update_.discount * future);
  // A diverged or poisoned model must not spread NaN into the weights: skip such an update.
  if (!std::isfinite(target) || !old_wires_.allFinite()) return std::numeric_limits<double>::quiet_NaN();
  new_wires_ = old_wires_;
  descend_wires(action, target, new_wires_);
  if (!new_wires_.allFinite()) return std::numeric_limits<double>::quiet_NaN();
  fit_network(state, new_wires_, /*state_forwarded=*/true);  // ws_ still holds wires(state)
  return static_cast<double>((new_wires_ - old_wires_).squaredNorm() /
                             static_cast<Scalar>(new_wires_.size()));
}

double WireFitQ::squared_error(const Eigen::Ref<const Vector>& state,
                               const Eigen::Ref<const Vector>& action, Scalar reward,
                               const Eigen::Ref<const Vector>& next_state,
                               nn::Network::Workspace& ws) const {
  const Scalar future = update_.discount > 0 ? max_q(next_state, ws) : Scalar(0);
  const Scalar q = fitter_.value(action, wires(state, ws));
  const Scalar e = reward + update_.discount * future - q;
  return static_cast<double>(e * e);
}

void WireFitQ::edit_shapes(const std::function<void(nn::Parameters&)>& edit) {
  trainer_.reshape(edit);
  edit(sensitivity_sum_);
  edit(period_start_);
}

void WireFitQ::add_neurons(std::size_t layer, std::size_t count, Rng& rng) {
  for (std::size_t n = 0; n < count; ++n) {
    const std::size_t index = net_.add_hidden_neuron(layer, rng);
    edit_shapes([&](nn::Parameters& p) { nn::insert_hidden_neuron(p, layer, index); });
  }
}

Vector WireFitQ::neuron_sensitivity(std::size_t layer) const {
  // Eq. 10 per weight: S = Σ_b ∂E/∂w Δw(b) · w_f / (w_f - w_i). A weight that has not moved has no
  // estimate; it counts as 0.
  auto estimate = [](const auto& sum, const auto& final_w, const auto& initial_w) {
    const auto moved = (final_w - initial_w).eval();
    return (moved.abs() > Scalar(1e-12))
        .select(sum * final_w / moved, Scalar(0))
        .abs()
        .eval();
  };
  const nn::Parameters& p = net_.parameters();
  const auto in = estimate(sensitivity_sum_.weights[layer].array(), p.weights[layer].array(),
                           period_start_.weights[layer].array());
  const auto bias = estimate(sensitivity_sum_.biases[layer].array(), p.biases[layer].array(),
                             period_start_.biases[layer].array());
  const auto out = estimate(sensitivity_sum_.weights[layer + 1].array(), p.weights[layer + 1].array(),
                            period_start_.weights[layer + 1].array());
  return (in.rowwise().sum() + bias + out.colwise().sum().transpose()).matrix();
}

void WireFitQ::prune_neurons(std::size_t layer, std::size_t count) {
  for (std::size_t n = 0; n < count && net_.hidden_width(layer) > 1; ++n) {
    Eigen::Index weakest = 0;
    neuron_sensitivity(layer).minCoeff(&weakest);
    const auto index = static_cast<std::size_t>(weakest);
    net_.remove_hidden_neuron(layer, index);
    edit_shapes([&](nn::Parameters& p) { nn::erase_hidden_neuron(p, layer, index); });
  }
}

void WireFitQ::add_wires(std::size_t count, Rng& rng) {
  const auto stride = static_cast<Eigen::Index>(action_dims_ + 1);
  for (std::size_t n = 0; n < count; ++n) {
    const Vector& bias = net_.parameters().biases.back();
    Scalar mean_q = 0;
    for (Eigen::Index w = 0; w < bias.size() / stride; ++w) mean_q += bias[w * stride + stride - 1];
    mean_q /= static_cast<Scalar>(bias.size() / stride);
    Vector fresh(stride);
    for (Eigen::Index d = 0; d + 1 < stride; ++d) fresh[d] = static_cast<Scalar>(rng.uniform(-1, 1));
    fresh[stride - 1] = mean_q;
    const std::size_t index = net_.outputs();
    net_.insert_outputs(index, fresh);
    edit_shapes([&](nn::Parameters& p) { nn::insert_outputs(p, index, fresh.size()); });
  }
}

void WireFitQ::remove_wires(std::size_t count) {
  const auto stride = static_cast<Eigen::Index>(action_dims_ + 1);
  for (std::size_t n = 0; n < count && wire_count() > 1; ++n) {
    const Vector& bias = net_.parameters().biases.back();
    Eigen::Index lowest = 0;
    for (Eigen::Index w = 1; w < bias.size() / stride; ++w) {
      if (bias[w * stride + stride - 1] < bias[lowest * stride + stride - 1]) lowest = w;
    }
    const auto index = static_cast<std::size_t>(lowest * stride);
    net_.remove_outputs(index, static_cast<std::size_t>(stride));
    edit_shapes([&](nn::Parameters& p) { nn::erase_outputs(p, index, static_cast<std::size_t>(stride)); });
  }
}

void WireFitQ::restart_sensitivity() {
  sensitivity_sum_.zeros_like(net_.parameters());
  period_start_ = net_.parameters();
}

}  // namespace fido::rl
