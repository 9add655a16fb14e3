// A bounded ring buffer of experiences (paper §3.4): the state before, the action taken
// (normalised), the reward, and the state after. Storage is allocated once at construction
// (capacity columns per matrix), so storing and sampling never allocate.
#pragma once

#include <cstddef>

#include "fido/rng.h"
#include "fido/scalar.h"

namespace fido::rl {

struct ExperienceView {
  Eigen::Ref<const Vector> state;
  Eigen::Ref<const Vector> action;
  Scalar reward;
  Eigen::Ref<const Vector> next_state;
};

class ReplayMemory {
 public:
  ReplayMemory() = default;
  ReplayMemory(std::size_t capacity, std::size_t state_dims, std::size_t action_dims);

  // Stores one experience; when full, overwrites the oldest.
  void push(const Eigen::Ref<const Vector>& state, const Eigen::Ref<const Vector>& action,
            Scalar reward, const Eigen::Ref<const Vector>& next_state);

  // age 0 is the newest experience; age must be < size().
  ExperienceView at_age(std::size_t age) const;

  // Draws an age with P(age) ∝ 2^(-age / half_life), truncated to [0, size()), by inverting the
  // geometric distribution's CDF: O(1). Requires size() > 0.
  std::size_t sample_age(Rng& rng, double half_life) const;

  std::size_t size() const { return size_; }
  std::size_t capacity() const { return static_cast<std::size_t>(rewards_.size()); }
  bool empty() const { return size_ == 0; }
  void clear() { size_ = 0; head_ = 0; }

  // Raw storage, for persistence. Column (head_ - 1 - age) mod capacity holds `age`.
  std::size_t head() const { return head_; }
  const Matrix& states() const { return states_; }
  const Matrix& actions() const { return actions_; }
  const Vector& rewards() const { return rewards_; }
  const Matrix& next_states() const { return next_states_; }
  // Restores raw storage; returns false when the pieces do not fit together.
  bool restore(Matrix states, Matrix actions, Vector rewards, Matrix next_states, std::size_t size,
               std::size_t head);

 private:
  std::size_t column_of_age(std::size_t age) const;

  Matrix states_, actions_, next_states_;
  Vector rewards_;
  std::size_t size_ = 0;
  std::size_t head_ = 0;  // the column the next push writes
};

}  // namespace fido::rl
