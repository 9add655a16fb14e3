// "Thing Three" (the paper's §4.2.3): a four-axis arm (base yaw, shoulder, elbow, wrist) with a
// fifth servo that turns the paddle (or pen) about the hand's axis, and two ultrasonic range
// sensors on the turning base. Units: 1 px = 1 mm, angles in radians, time in control steps.
//
// Frames: the base axis is the world z axis through the origin, z up, the table at z = 0. Yaw 0
// faces +x. The shoulder, elbow and wrist are pitch joints in the arm's vertical plane: the
// shoulder angle is the upper arm's elevation above horizontal, the elbow and wrist angles are
// relative to the previous link (positive raises the next link). The tool point (paddle or pen
// centre) is `hand` px along the hand link from the wrist. Its servos, driven by velocity
// commands, have the imperfections of motors.h, on by default.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "fido/rng.h"
#include "fido/sim/motors.h"

namespace fido::sim {

struct Vec3 {
  double x = 0.0, y = 0.0, z = 0.0;  // px

  friend Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
  friend Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
  friend Vec3 operator*(double k, Vec3 a) { return {k * a.x, k * a.y, k * a.z}; }
  friend bool operator==(Vec3, Vec3) = default;
};
double norm(Vec3 a);

inline constexpr std::size_t kArmJoints = 5;  // base yaw, shoulder, elbow, wrist, paddle
using ArmJoints = std::array<double, kArmJoints>;  // rad

struct ThingThreeConfig {
  double base_height = 80.0;  // px: the shoulder axis above the table, on the base axis
  double upper_arm = 120.0;   // px: shoulder to elbow
  double forearm = 120.0;     // px: elbow to wrist
  double hand = 60.0;         // px: wrist to the tool point
  // Joint limits, rad: the AX-12A servo turns through 300°.
  ArmJoints joint_min = {-2.6, -0.2, -2.4, -1.9, -2.6};
  ArmJoints joint_max = {2.6, 1.8, 0.3, 1.9, 2.6};
  double max_joint_speed = 0.15;  // rad/step of a joint driven at 1
  MotorImperfections motors;
  double joint_noise = 0.005;  // std. dev. of each joint position reading, rad
  // The two ultrasonic sensors sit on the base axis at sonar_height and turn with the base; they
  // look sonar_mount_yaw to the left and to the right of the arm's yaw, horizontally.
  double sonar_height = 40.0;           // px above the table
  double sonar_mount_yaw = 0.3;         // rad
  double sonar_beam_half_width = 0.35;  // rad: the beam's half angle, in yaw
  double sonar_max_range = 500.0;       // px: read when no object is in the beam
  double sonar_noise = 3.0;             // std. dev. of a range, px

  // Throws std::invalid_argument naming the field and the bad value.
  void validate() const;
};

// The arm's joints' positions in the world, by forward kinematics.
struct ArmPoints {
  Vec3 shoulder, elbow, wrist, tool;
};
ArmPoints forward_kinematics(const ThingThreeConfig& config, const ArmJoints& joints);

// Joints that put the tool point at `tool` with the hand link at pitch `hand_pitch` (rad above
// horizontal; -pi/2 points it straight down), the elbow above the line from shoulder to wrist, the
// paddle servo at 0. nullopt when the point is out of reach or a joint would leave its limits.
std::optional<ArmJoints> inverse_kinematics(const ThingThreeConfig& config, Vec3 tool,
                                            double hand_pitch);

// The yaw (rad, world frame) that range sensor `index` (0 left, 1 right) looks along when the base
// is at `base_yaw`. Throws std::out_of_range for another index.
double sonar_yaw(const ThingThreeConfig& config, double base_yaw, std::size_t index);

// A ball the sonars can see (ping-pong).
struct ArmBall {
  Vec3 position;
  double radius = 20.0;  // px
  bool present = false;
};

struct ThingThreeReading {
  ArmJoints joints{};                // rad, noise included
  std::array<double, 2> sonar{};     // px: [left, right] ranges, sonar_max_range when nothing
};

class ThingThree {
 public:
  static constexpr std::size_t kMotors = kArmJoints;

  // The servo gains and the sensor noise are drawn from `seed`. Throws std::invalid_argument for a
  // bad config. The arm starts with every joint at 0 (clamped into its limits), at rest.
  ThingThree(const ThingThreeConfig& config, std::uint64_t seed);

  const ThingThreeConfig& config() const { return config_; }
  Motors& motors() { return motors_; }
  const Motors& motors() const { return motors_; }
  const ArmJoints& joints() const { return joints_; }
  ArmPoints points() const { return forward_kinematics(config_, joints_); }
  ArmBall& ball() { return ball_; }
  const ArmBall& ball() const { return ball_; }
  // Hangs `ball` (or takes it away) and reads the sensors again; the arm does not move.
  void place_ball(const ArmBall& ball);

  // Sets the joints (each clamped into its limits), at rest with the servos stopped, and reads
  // the sensors.
  void set_joints(const ArmJoints& joints);
  // Velocity control for one step (Motors::command's contract, kMotors commands): each tick,
  // joint i turns by max_joint_speed · drive / ticks_per_step, stopping at its limits. Then reads
  // the sensors.
  void step(std::span<const double> commands);
  // Position control, as the servos' own: every joint turns straight toward `target` (clamped)
  // at up to max_joint_speed per step until all are there. Returns the steps taken; reads the
  // sensors at the end. The servos' own loop reaches the target whatever their gains.
  std::size_t move_to(const ArmJoints& target);

  const ThingThreeReading& reading() const { return reading_; }
  ThingThreeReading exact_reading() const { return read(nullptr); }
  void reseed_noise(std::uint64_t seed) { noise_.reseed(seed); }

  // The range sensor `index` (0 left, 1 right) would read for the ball, without noise.
  double sonar_range(std::size_t index) const;

 private:
  ArmJoints clamped(const ArmJoints& joints) const;
  ThingThreeReading read(Rng* noise) const;

  ThingThreeConfig config_;
  Rng noise_;
  Motors motors_;
  ArmJoints joints_{};
  ArmBall ball_;
  ThingThreeReading reading_;
};

}  // namespace fido::sim
