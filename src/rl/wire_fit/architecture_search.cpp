#include "rl/wire_fit/architecture_search.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace fido::rl {
namespace {

std::size_t clamp_units(double value, std::size_t lo, std::size_t hi) {
  const double r = std::round(value);
  if (r <= static_cast<double>(lo)) return lo;
  if (r >= static_cast<double>(hi)) return hi;
  return static_cast<std::size_t>(r);
}

// J: train `model` briefly on `train`, then its mean squared TD error on `score`.
double trained_error(WireFitQ& model, const ReplayMemory& memory, const std::vector<std::size_t>& train,
                     const std::vector<std::size_t>& score, std::size_t epochs) {
  for (std::size_t e = 0; e < epochs; ++e) {
    for (std::size_t age : train) {
      const ExperienceView x = memory.at_age(age);
      model.update(x.state, x.action, x.reward, x.next_state);
    }
  }
  nn::Network::Workspace ws;
  double total = 0;
  for (std::size_t age : score) {
    const ExperienceView x = memory.at_age(age);
    total += model.squared_error(x.state, x.action, x.reward, x.next_state, ws);
  }
  return total / static_cast<double>(score.size());
}

}  // namespace

void resize_model(WireFitQ& model, std::size_t hidden, std::size_t wires, Rng& rng) {
  for (std::size_t l = 0; l < model.network().hidden_layers(); ++l) {
    const std::size_t h = model.network().hidden_width(l);
    if (hidden > h) model.add_neurons(l, hidden - h, rng);
    if (hidden < h) model.prune_neurons(l, h - hidden);
  }
  const std::size_t w = model.wire_count();
  if (wires > w) model.add_wires(wires - w, rng);
  if (wires < w) model.remove_wires(w - wires);
}

bool ArchitectureSearch::step(WireFitQ& model, const ReplayMemory& memory, Rng& rng,
                              const SpsaSettings& s) {
  if (memory.size() < s.sample || s.sample < 2) return false;
  const double n = static_cast<double>(iteration_++);
  const double a_n = s.gain / std::pow(n + 1.0, 0.602);  // Spall's recommended decay exponents
  const double c_n = std::max(1.0, std::round(s.perturbation / std::pow(n + 1.0, 0.101)));
  const double delta_h = rng.coin() ? 1.0 : -1.0;  // Bernoulli ±1 perturbation Δ_n
  const double delta_w = rng.coin() ? 1.0 : -1.0;

  // Disjoint halves of a sample without replacement (a partial Fisher-Yates shuffle of the ages),
  // so that J is scored only on experiences the candidate did not train on.
  std::vector<std::size_t> ages(memory.size());
  for (std::size_t i = 0; i < ages.size(); ++i) ages[i] = i;
  for (std::size_t i = 0; i < s.sample; ++i) std::swap(ages[i], ages[i + rng.below(ages.size() - i)]);
  const auto half = static_cast<std::ptrdiff_t>(s.sample / 2);
  const std::vector<std::size_t> train(ages.begin(), ages.begin() + half);
  const std::vector<std::size_t> score(ages.begin() + half, ages.begin() + static_cast<std::ptrdiff_t>(s.sample));

  const std::size_t h = model.hidden_width();
  const std::size_t w = model.wire_count();
  auto evaluate = [&](double sign) {
    WireFitQ candidate = model;
    resize_model(candidate,
                 clamp_units(static_cast<double>(h) + sign * c_n * delta_h, s.min_hidden, s.max_hidden),
                 clamp_units(static_cast<double>(w) + sign * c_n * delta_w, s.min_wires, s.max_wires),
                 rng);
    return trained_error(candidate, memory, train, score, s.epochs);
  };
  const double j_plus = evaluate(+1.0);
  const double j_minus = evaluate(-1.0);
  const double mean = 0.5 * (j_plus + j_minus);
  if (!(mean > 0) || !std::isfinite(mean)) return false;
  const double relative = (j_plus - j_minus) / mean;

  hidden_ -= a_n * relative / (2.0 * c_n * delta_h);
  wires_ -= a_n * relative / (2.0 * c_n * delta_w);
  hidden_ = std::clamp(hidden_, static_cast<double>(s.min_hidden), static_cast<double>(s.max_hidden));
  wires_ = std::clamp(wires_, static_cast<double>(s.min_wires), static_cast<double>(s.max_wires));

  const std::size_t new_h = model.network().hidden_layers() > 0
                                ? clamp_units(hidden_, s.min_hidden, s.max_hidden)
                                : 0;
  const std::size_t new_w = clamp_units(wires_, s.min_wires, s.max_wires);
  const bool changed = (model.network().hidden_layers() > 0 && new_h != h) || new_w != w;
  if (changed) resize_model(model, model.network().hidden_layers() > 0 ? new_h : 0, new_w, rng);
  model.restart_sensitivity();
  return changed;
}

}  // namespace fido::rl
