#include "rl/replay_memory.h"

#include <cmath>
#include <numbers>

#include "fido/assert.h"

namespace fido::rl {

ReplayMemory::ReplayMemory(std::size_t capacity, std::size_t state_dims, std::size_t action_dims)
    : states_(Matrix::Zero(static_cast<Eigen::Index>(state_dims), static_cast<Eigen::Index>(capacity))),
      actions_(Matrix::Zero(static_cast<Eigen::Index>(action_dims), static_cast<Eigen::Index>(capacity))),
      next_states_(Matrix::Zero(static_cast<Eigen::Index>(state_dims), static_cast<Eigen::Index>(capacity))),
      rewards_(Vector::Zero(static_cast<Eigen::Index>(capacity))) {}

void ReplayMemory::push(const Eigen::Ref<const Vector>& state, const Eigen::Ref<const Vector>& action,
                        Scalar reward, const Eigen::Ref<const Vector>& next_state) {
  if (capacity() == 0) return;
  const auto c = static_cast<Eigen::Index>(head_);
  states_.col(c) = state;
  actions_.col(c) = action;
  rewards_[c] = reward;
  next_states_.col(c) = next_state;
  head_ = (head_ + 1) % capacity();
  if (size_ < capacity()) ++size_;
}

std::size_t ReplayMemory::column_of_age(std::size_t age) const {
  FIDO_ASSERT(age < size_);
  return (head_ + capacity() - 1 - age) % capacity();
}

ExperienceView ReplayMemory::at_age(std::size_t age) const {
  const auto c = static_cast<Eigen::Index>(column_of_age(age));
  return {states_.col(c), actions_.col(c), rewards_[c], next_states_.col(c)};
}

std::size_t ReplayMemory::sample_age(Rng& rng, double half_life) const {
  FIDO_ASSERT(size_ > 0);
  // P(j) ∝ λ^j with λ = 2^(-1/h); truncated CDF F(j) = (1 - λ^(j+1)) / (1 - λ^n). Works in ln λ:
  // for a half-life beyond ~1e16, λ itself rounds to 1 and 1 - λ^n to 0 (then 0/0 below).
  const double log_lambda = -std::numbers::ln2 / half_life;
  const double tail = -std::expm1(log_lambda * static_cast<double>(size_));
  const double u = rng.uniform();
  const double j = std::floor(std::log1p(-u * tail) / log_lambda);
  const auto age = static_cast<std::size_t>(j < 0 ? 0 : j);
  return age < size_ ? age : size_ - 1;
}

bool ReplayMemory::restore(Matrix states, Matrix actions, Vector rewards, Matrix next_states,
                           std::size_t size, std::size_t head) {
  const Eigen::Index cap = rewards.size();
  if (states.cols() != cap || actions.cols() != cap || next_states.cols() != cap) return false;
  if (states.rows() != next_states.rows()) return false;
  if (size > static_cast<std::size_t>(cap) || (cap > 0 && head >= static_cast<std::size_t>(cap))) {
    return false;
  }
  if (cap == 0 && (size != 0 || head != 0)) return false;
  states_ = std::move(states);
  actions_ = std::move(actions);
  rewards_ = std::move(rewards);
  next_states_ = std::move(next_states);
  size_ = size;
  head_ = head;
  return true;
}

}  // namespace fido::rl
