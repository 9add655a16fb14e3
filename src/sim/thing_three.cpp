#include "fido/sim/thing_three.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "config_check.h"
#include "fido/sim/geometry.h"

namespace fido::sim {

double norm(Vec3 a) { return std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z); }

void ThingThreeConfig::validate() const {
  constexpr const char* kOwner = "ThingThreeConfig";
  detail::require_non_negative(kOwner, "base_height", base_height);
  detail::require_positive(kOwner, "upper_arm", upper_arm);
  detail::require_positive(kOwner, "forearm", forearm);
  detail::require_positive(kOwner, "hand", hand);
  for (std::size_t i = 0; i < kArmJoints; ++i) {
    detail::require_field(std::isfinite(joint_min[i]) && std::isfinite(joint_max[i]) &&
                              joint_min[i] <= 0.0 && joint_max[i] >= 0.0 &&
                              joint_min[i] < joint_max[i],
                          kOwner, "joint_min/joint_max", joint_min[i],
                          "finite, with joint_min <= 0 <= joint_max and min < max");
  }
  detail::require_positive(kOwner, "max_joint_speed", max_joint_speed);
  motors.validate(kOwner);
  detail::require_non_negative(kOwner, "joint_noise", joint_noise);
  detail::require_non_negative(kOwner, "sonar_height", sonar_height);
  detail::require_non_negative(kOwner, "sonar_mount_yaw", sonar_mount_yaw);
  detail::require_field(sonar_beam_half_width > 0.0 && sonar_beam_half_width < kPi / 2, kOwner,
                        "sonar_beam_half_width", sonar_beam_half_width, "in (0, pi/2)");
  detail::require_positive(kOwner, "sonar_max_range", sonar_max_range);
  detail::require_non_negative(kOwner, "sonar_noise", sonar_noise);
}

// In the arm's plane, r is the horizontal distance from the base axis and z the height; each
// link adds its length along its absolute pitch (the sum of the joint angles so far).
ArmPoints forward_kinematics(const ThingThreeConfig& config, const ArmJoints& joints) {
  const double yaw = joints[0];
  auto world = [yaw](double r, double z) { return Vec3{r * std::cos(yaw), r * std::sin(yaw), z}; };
  const double a1 = joints[1], a2 = a1 + joints[2], a3 = a2 + joints[3];
  const double r1 = config.upper_arm * std::cos(a1);
  const double z1 = config.base_height + config.upper_arm * std::sin(a1);
  const double r2 = r1 + config.forearm * std::cos(a2), z2 = z1 + config.forearm * std::sin(a2);
  const double r3 = r2 + config.hand * std::cos(a3), z3 = z2 + config.hand * std::sin(a3);
  return {world(0.0, config.base_height), world(r1, z1), world(r2, z2), world(r3, z3)};
}

std::optional<ArmJoints> inverse_kinematics(const ThingThreeConfig& config, Vec3 tool,
                                            double hand_pitch) {
  const double yaw = std::atan2(tool.y, tool.x);
  const double r = std::hypot(tool.x, tool.y) - config.hand * std::cos(hand_pitch);
  const double z = tool.z - config.hand * std::sin(hand_pitch) - config.base_height;
  const double l1 = config.upper_arm, l2 = config.forearm;
  const double c2 = (r * r + z * z - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
  if (!(c2 >= -1.0 && c2 <= 1.0)) return std::nullopt;
  const double elbow = -std::acos(c2);  // bent down: the elbow stays above the shoulder-wrist line
  const double shoulder =
      std::atan2(z, r) - std::atan2(l2 * std::sin(elbow), l1 + l2 * std::cos(elbow));
  const ArmJoints joints = {yaw, shoulder, elbow, hand_pitch - shoulder - elbow, 0.0};
  for (std::size_t i = 0; i < kArmJoints; ++i) {
    if (joints[i] < config.joint_min[i] || joints[i] > config.joint_max[i]) return std::nullopt;
  }
  return joints;
}

ThingThree::ThingThree(const ThingThreeConfig& config, std::uint64_t seed)
    : config_(detail::validated(config)), noise_(seed), motors_(kMotors, config.motors, noise_) {
  set_joints({});
}

ArmJoints ThingThree::clamped(const ArmJoints& joints) const {
  ArmJoints out{};
  for (std::size_t i = 0; i < kArmJoints; ++i) {
    out[i] = std::clamp(joints[i], config_.joint_min[i], config_.joint_max[i]);
  }
  return out;
}

void ThingThree::set_joints(const ArmJoints& joints) {
  for (double j : joints) {
    if (!std::isfinite(j)) throw std::invalid_argument("ThingThree::set_joints: non-finite joint");
  }
  joints_ = clamped(joints);
  motors_.stop();
  reading_ = read(&noise_);
}

void ThingThree::place_ball(const ArmBall& ball) {
  if (!std::isfinite(ball.position.x) || !std::isfinite(ball.position.y) ||
      !std::isfinite(ball.position.z) || !std::isfinite(ball.radius) || ball.radius < 0.0) {
    throw std::invalid_argument(
        "ThingThree::place_ball: the ball's position or radius is not finite");
  }
  ball_ = ball;
  reading_ = read(&noise_);
}

void ThingThree::step(std::span<const double> commands) {
  motors_.command(commands);  // validates first
  const std::size_t ticks = motors_.config().ticks_per_step;
  const double per_tick = config_.max_joint_speed / static_cast<double>(ticks);
  for (std::size_t t = 0; t < ticks; ++t) {
    for (std::size_t i = 0; i < kArmJoints; ++i) joints_[i] += per_tick * motors_.drive(i, t);
    joints_ = clamped(joints_);
  }
  reading_ = read(&noise_);
}

std::size_t ThingThree::move_to(const ArmJoints& target) {
  for (double j : target) {
    if (!std::isfinite(j)) throw std::invalid_argument("ThingThree::move_to: non-finite joint");
  }
  const ArmJoints goal = clamped(target);
  double farthest = 0.0;
  for (std::size_t i = 0; i < kArmJoints; ++i) {
    farthest = std::max(farthest, std::abs(goal[i] - joints_[i]));
  }
  const auto steps = static_cast<std::size_t>(std::ceil(farthest / config_.max_joint_speed - 1e-9));
  joints_ = goal;
  motors_.stop();
  reading_ = read(&noise_);
  return steps;
}

double sonar_yaw(const ThingThreeConfig& config, double base_yaw, std::size_t index) {
  if (index > 1) {
    throw std::out_of_range("Thing Three has no range sensor " + std::to_string(index));
  }
  return base_yaw + (index == 0 ? config.sonar_mount_yaw : -config.sonar_mount_yaw);
}

double ThingThree::sonar_range(std::size_t index) const {
  const double axis = sonar_yaw(config_, joints_[0], index);
  if (!ball_.present) return config_.sonar_max_range;
  const Vec3 d = ball_.position - Vec3{0.0, 0.0, config_.sonar_height};
  const double off_axis = wrap_angle(std::atan2(d.y, d.x) - axis);
  const double range = norm(d) - ball_.radius;
  if (std::abs(off_axis) > config_.sonar_beam_half_width || range > config_.sonar_max_range) {
    return config_.sonar_max_range;
  }
  return std::max(range, 0.0);
}

ThingThreeReading ThingThree::read(Rng* noise) const {
  ThingThreeReading r;
  r.joints = joints_;
  for (std::size_t i = 0; i < 2; ++i) r.sonar[i] = sonar_range(i);
  if (noise == nullptr) return r;
  // A fixed order of draws keeps runs reproducible.
  for (double& j : r.joints) j = noisy(j, config_.joint_noise, *noise);
  for (double& s : r.sonar) {
    if (s < config_.sonar_max_range) {
      s = std::clamp(noisy(s, config_.sonar_noise, *noise), 0.0, config_.sonar_max_range);
    }
  }
  return r;
}

}  // namespace fido::sim
