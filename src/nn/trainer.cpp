#include "fido/nn/trainer.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "fido/assert.h"
#include "util/checks.h"

namespace fido::nn {
namespace {

void require(bool ok, const char* field, double value, const char* rule) {
  util::require_field(ok, "TrainerConfig", field, value, std::string("must be ") + rule);
}

}  // namespace

void TrainerConfig::validate() const {
  const auto k = static_cast<unsigned>(kind);
  if (k > static_cast<unsigned>(TrainerKind::adam)) {
    throw std::invalid_argument("TrainerConfig.kind = " + std::to_string(k) + ": unknown trainer");
  }
  require(std::isfinite(learning_rate) && learning_rate > 0, "learning_rate", learning_rate, "> 0");
  require(momentum >= 0 && momentum < 1, "momentum", momentum, "in [0, 1)");
  require(rho > 0 && rho < 1, "rho", rho, "in (0, 1)");
  require(std::isfinite(epsilon) && epsilon > 0, "epsilon", epsilon, "> 0");
  require(beta1 >= 0 && beta1 < 1, "beta1", beta1, "in [0, 1)");
  require(beta2 >= 0 && beta2 < 1, "beta2", beta2, "in [0, 1)");
}

Trainer::Trainer(TrainerConfig config) : config_(config) { config_.validate(); }

void Trainer::ensure_state(const Parameters& params) {
  if (first_.same_shape(params)) return;
  FIDO_ASSERT(first_.layer_count() == 0 && "trainer state out of step with the network");
  first_.zeros_like(params);
  second_.zeros_like(params);
}

void Trainer::step(Parameters& params, const Parameters& gradient, Parameters* applied) {
  FIDO_ASSERT(params.same_shape(gradient));
  ensure_state(params);
  // The step is written into `applied` when given, else into reused scratch: no allocation.
  Parameters& delta = applied != nullptr ? *applied : scratch_;
  if (!delta.same_shape(params)) delta.zeros_like(params);
  ++steps_;
  const auto lr = static_cast<Scalar>(config_.learning_rate);
  const auto eps = static_cast<Scalar>(config_.epsilon);
  // Adam's bias corrections, in the scalar's precision: a float build on a single-precision FPU
  // would otherwise emulate two double pow() per step (double builds are unchanged).
  const auto t = static_cast<Scalar>(steps_);
  const Scalar adam_c1 = Scalar(1) - std::pow(static_cast<Scalar>(config_.beta1), t);
  const Scalar adam_c2 = Scalar(1) - std::pow(static_cast<Scalar>(config_.beta2), t);

  // One elementwise rule for weights and biases alike: `p` parameters, `g` gradient, `a`/`b` the
  // two state arrays, `d` receives the change made to `p`.
  auto update = [&](auto p, auto g, auto a, auto b, auto d) {
    switch (config_.kind) {
      case TrainerKind::sgd: {
        const auto mu = static_cast<Scalar>(config_.momentum);
        a = mu * a - lr * g;  // velocity
        d = a;
        break;
      }
      case TrainerKind::adadelta: {
        // Zeiler 2012, Algorithm 1: E[g²] ← ρE[g²] + (1-ρ)g²; Δx = -RMS[Δx]/RMS[g]·g;
        // E[Δx²] ← ρE[Δx²] + (1-ρ)Δx².
        const auto rho = static_cast<Scalar>(config_.rho);
        a = rho * a + (Scalar(1) - rho) * g.square();
        d = -lr * ((b + eps).sqrt() / (a + eps).sqrt()) * g;
        b = rho * b + (Scalar(1) - rho) * d.square();
        break;
      }
      case TrainerKind::adam: {
        const auto b1 = static_cast<Scalar>(config_.beta1);
        const auto b2 = static_cast<Scalar>(config_.beta2);
        a = b1 * a + (Scalar(1) - b1) * g;
        b = b2 * b + (Scalar(1) - b2) * g.square();
        d = -lr * (a / adam_c1) / ((b / adam_c2).sqrt() + eps);
        break;
      }
    }
    p += d;
  };

  for (std::size_t l = 0; l < params.layer_count(); ++l) {
    update(params.weights[l].array(), gradient.weights[l].array(), first_.weights[l].array(),
           second_.weights[l].array(), delta.weights[l].array());
    update(params.biases[l].array(), gradient.biases[l].array(), first_.biases[l].array(),
           second_.biases[l].array(), delta.biases[l].array());
  }
}

void Trainer::reshape(const std::function<void(Parameters&)>& edit) {
  if (first_.layer_count() == 0) return;  // no state yet: it will be sized on first use
  edit(first_);
  edit(second_);
}

void Trainer::reset() {
  first_ = Parameters{};
  second_ = Parameters{};
  steps_ = 0;
}

}  // namespace fido::nn
