#include "fido/sim/kinematics.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "fido/sim/body.h"

namespace fido::sim {
namespace {

constexpr double kTol = 1e-9;

BodyConfig config_of(BodyKind kind) {
  BodyConfig config;
  config.kind = kind;
  return config;
}

TEST(DifferentialDrive, ArcMatchesHandComputedPose) {
  // ml = 0.5, mr = 1: vl = 15, vr = 30 px/step; forward v = 22.5, turn w = 15/80 = 0.1875 rad/step;
  // turning radius R = v/w = 120 px. From (100, 50) facing +y (heading pi/2) the centre of the
  // turn is R to the left, at (-20, 50). After the step the heading is pi/2 + 0.1875 and the robot
  // is at centre + R·(cos 0.1875, sin 0.1875) = (-20 + 117.8968..., 50 + 22.3684...)
  //   = (97.896797572, 72.368395611).
  const Pose p = differential_step({{100.0, 50.0}, kPi / 2}, 15.0, 30.0, 80.0);
  EXPECT_NEAR(p.position.x, 97.89679757215063, kTol);
  EXPECT_NEAR(p.position.y, 72.36839561147238, kTol);
  EXPECT_NEAR(p.heading, kPi / 2 + 0.1875, kTol);
}

TEST(DifferentialDrive, ArcFromOriginIsChordOfCircle) {
  // Same wheels from the origin facing +x: (R sin w, R (1 - cos w)) = (22.3684, 2.1032).
  const Pose p = differential_step({}, 15.0, 30.0, 80.0);
  EXPECT_NEAR(p.position.x, 22.368395611472387, kTol);
  EXPECT_NEAR(p.position.y, 2.1032024278493644, kTol);
  EXPECT_NEAR(p.heading, 0.1875, kTol);
}

TEST(DifferentialDrive, RepeatedArcsStayOnTheCircle) {
  // Exact integration: every pose lies R = 120 px from the centre (0, 120).
  Pose p{};
  for (int i = 0; i < 100; ++i) {
    p = differential_step(p, 15.0, 30.0, 80.0);
    EXPECT_NEAR(norm(p.position - Vec2{0.0, 120.0}), 120.0, 1e-9);
  }
}

TEST(DifferentialDrive, EqualWheelsDriveStraight) {
  // ml = mr = 1 at heading pi/4: 30 px along the diagonal, (30/√2, 30/√2).
  const Pose p = differential_step({{10.0, -5.0}, kPi / 4}, 30.0, 30.0, 80.0);
  EXPECT_NEAR(p.position.x, 10.0 + 30.0 / std::sqrt(2.0), kTol);
  EXPECT_NEAR(p.position.y, -5.0 + 30.0 / std::sqrt(2.0), kTol);
  EXPECT_NEAR(p.heading, kPi / 4, kTol);
}

TEST(DifferentialDrive, NearlyEqualWheelsApproachTheStraightLine) {
  const Pose straight = differential_step({}, 30.0, 30.0, 80.0);
  const Pose almost = differential_step({}, 30.0, 30.0 + 1e-9, 80.0);
  EXPECT_NEAR(almost.position.x, straight.position.x, 1e-9);
  EXPECT_NEAR(almost.position.y, straight.position.y, 1e-9);
}

TEST(DifferentialDrive, OppositeWheelsSpinInPlace) {
  // ml = -1, mr = 1: forward 0, turn (30 - (-30))/80 = 0.75 rad/step.
  const Pose p = differential_step({{3.0, 4.0}, 0.5}, -30.0, 30.0, 80.0);
  EXPECT_NEAR(p.position.x, 3.0, kTol);
  EXPECT_NEAR(p.position.y, 4.0, kTol);
  EXPECT_NEAR(p.heading, 1.25, kTol);
}

TEST(Kinematics, HeadingIsWrapped) {
  const Pose p = differential_step({{}, kPi - 0.1}, -30.0, 30.0, 80.0);
  EXPECT_NEAR(p.heading, kPi - 0.1 + 0.75 - 2 * kPi, kTol);
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), kPi);
  EXPECT_NEAR(wrap_angle(3 * kPi / 2), -kPi / 2, kTol);
}

TEST(Holonomic, PositionPlusVelocity) {
  const Pose p = holonomic_step({{1.0, 2.0}, 0.3}, {30.0, -12.5});
  EXPECT_DOUBLE_EQ(p.position.x, 31.0);
  EXPECT_DOUBLE_EQ(p.position.y, -10.5);
  EXPECT_DOUBLE_EQ(p.heading, 0.3);
}

TEST(Kiwi, InverseMatchesHandComputedWheelSpeeds) {
  // Pure forward 10 px/step: u_i = -sin(a_i)·10 with a = 0°, 120°, 240°: (0, -8.660, +8.660).
  const auto u = kiwi_inverse({10.0, 0.0, 0.0}, 40.0);
  EXPECT_NEAR(u[0], 0.0, kTol);
  EXPECT_NEAR(u[1], -5.0 * std::sqrt(3.0), kTol);
  EXPECT_NEAR(u[2], 5.0 * std::sqrt(3.0), kTol);
  // Pure turn 0.1 rad/step: every wheel 40·0.1 = 4 px/step.
  for (double w : kiwi_inverse({0.0, 0.0, 0.1}, 40.0)) EXPECT_NEAR(w, 4.0, kTol);
}

TEST(Kiwi, ForwardInverseRoundTrip) {
  const Twist t{12.0, -7.5, 0.2};
  const Twist back = kiwi_forward(kiwi_inverse(t, 40.0), 40.0);
  EXPECT_NEAR(back.forward, t.forward, kTol);
  EXPECT_NEAR(back.left, t.left, kTol);
  EXPECT_NEAR(back.turn, t.turn, kTol);
  const std::array<double, 3> u{3.0, -11.0, 20.0};
  const auto u_back = kiwi_inverse(kiwi_forward(u, 25.0), 25.0);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(u_back[i], u[i], kTol);
}

TEST(Kiwi, SidewaysTwistMovesLeftOfHeading) {
  // Facing +y, moving 10 px/step to the left means moving toward -x.
  const Pose p = integrate_twist({{}, kPi / 2}, {0.0, 10.0, 0.0});
  EXPECT_NEAR(p.position.x, -10.0, kTol);
  EXPECT_NEAR(p.position.y, 0.0, kTol);
}

TEST(Body, IdealBodyFollowsIdealKinematics) {
  Body body(config_of(BodyKind::differential));
  const std::vector<double> motors{0.5, 1.0};
  const Pose p = body.step({{100.0, 50.0}, kPi / 2}, motors);
  const Pose q = differential_step({{100.0, 50.0}, kPi / 2}, 15.0, 30.0, 80.0);
  EXPECT_EQ(p, q);
}

TEST(Body, MotorCommandsAreClamped) {
  Body body(config_of(BodyKind::holonomic));
  const std::vector<double> motors{2.0, -3.0};
  const Pose p = body.step({}, motors);
  EXPECT_DOUBLE_EQ(p.position.x, 30.0);
  EXPECT_DOUBLE_EQ(p.position.y, -30.0);
}

TEST(Body, AccelerationLimitAndFriction) {
  BodyConfig config = config_of(BodyKind::holonomic);
  config.limits = {5.0, 0.1};
  Body body(config);
  const std::vector<double> full{1.0, 0.0}, idle{0.0, 0.0};
  Pose p{};
  // From rest the speed ramps by 5 px/step², friction acting on the speed first:
  // 5, 0.9·5 + 5 = 9.5, 0.9·9.5 + 5 = 13.55.
  p = body.step(p, full);
  EXPECT_NEAR(body.actuator_speeds()[0], 5.0, kTol);
  p = body.step(p, full);
  EXPECT_NEAR(body.actuator_speeds()[0], 9.5, kTol);
  p = body.step(p, full);
  EXPECT_NEAR(body.actuator_speeds()[0], 13.55, kTol);
  EXPECT_NEAR(p.position.x, 5.0 + 9.5 + 13.55, kTol);
  // Coasting with the motor off: 0.9·13.55 = 12.195, then the motor brakes by 5: 7.195.
  body.step(p, idle);
  EXPECT_NEAR(body.actuator_speeds()[0], 7.195, kTol);
  body.stop();
  EXPECT_DOUBLE_EQ(body.actuator_speeds()[0], 0.0);
}

TEST(Body, RejectsBadCommandsAndConfigs) {
  Body body(config_of(BodyKind::kiwi));
  EXPECT_EQ(body.motor_count(), 3u);
  const std::vector<double> two{0.0, 0.0}, nan{0.0, std::nan(""), 0.0};
  EXPECT_THROW(body.step({}, two), std::invalid_argument);
  EXPECT_THROW(body.step({}, nan), std::invalid_argument);
  BodyConfig bad;
  bad.wheelbase = 0.0;
  EXPECT_THROW(Body{bad}, std::invalid_argument);
  bad = {};
  bad.limits.friction = 1.0;
  EXPECT_THROW(Body{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace fido::sim
