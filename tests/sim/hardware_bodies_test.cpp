// The paper's three robots (thing_one.h, thing_two.h, thing_three.h) and their motors'
// imperfections (motors.h): kinematics and sensors against hand-computed values.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "fido/sim/kinematics.h"
#include "fido/sim/motors.h"
#include "fido/sim/thing_one.h"
#include "fido/sim/thing_three.h"
#include "fido/sim/thing_two.h"

namespace fido::sim {
namespace {

constexpr double kTol = 1e-12;
const double kSqrt3 = std::sqrt(3.0);

// Imperfections with chosen gains; noise off.
ThingOneConfig quiet_one(const MotorImperfections& motors) {
  ThingOneConfig c;
  c.motors = motors;
  c.light_noise = c.gyro_noise = c.acceleration_noise = c.microphone_noise = 0.0;
  return c;
}

ThingTwoConfig quiet_two(const MotorImperfections& motors) {
  ThingTwoConfig c;
  c.motors = motors;
  c.line_noise = c.zx_noise = c.colour_noise = c.gyro_noise = c.acceleration_noise = 0.0;
  return c;
}

ThingThreeConfig quiet_three(const MotorImperfections& motors) {
  ThingThreeConfig c;
  c.motors = motors;
  c.joint_noise = c.sonar_noise = 0.0;
  return c;
}

double sample_sd(const std::vector<double>& values, double* mean_out) {
  double mean = 0.0;
  for (double v : values) mean += v;
  mean /= static_cast<double>(values.size());
  double var = 0.0;
  for (double v : values) var += (v - mean) * (v - mean);
  *mean_out = mean;
  return std::sqrt(var / static_cast<double>(values.size() - 1));
}

// --- Motors -------------------------------------------------------------------------------------

TEST(Motors, DefaultsAreTheIssuesImperfections) {
  const MotorImperfections m;
  EXPECT_EQ(m.gain_spread, 0.10);
  EXPECT_EQ(m.dead_band, 0.08);
  EXPECT_EQ(m.ticks_per_step, 4u);
  EXPECT_EQ(m.lag_ticks, 1u);
}

TEST(Motors, GainsAreDrawnWithinTheSpreadAndDifferPerSeed) {
  double low = 2.0, high = 0.0;
  for (std::uint64_t seed = 0; seed < 500; ++seed) {
    Rng rng(seed);
    const Motors motors(3, {}, rng);
    for (std::size_t i = 0; i < 3; ++i) {
      low = std::min(low, motors.gain(i));
      high = std::max(high, motors.gain(i));
    }
  }
  EXPECT_GE(low, 0.9);
  EXPECT_LT(high, 1.1);
  EXPECT_LT(low, 0.905);  // 1500 draws fill the interval
  EXPECT_GT(high, 1.095);
  Rng a(1), b(2);
  EXPECT_NE(Motors(2, {}, a).gain(0), Motors(2, {}, b).gain(0));
}

TEST(Motors, DeadBandAndGainShapeACommand) {
  EXPECT_EQ(Motors::effective(0.05, 1.0, 0.08), 0.0);
  EXPECT_EQ(Motors::effective(-0.0799, 1.2, 0.08), 0.0);
  EXPECT_DOUBLE_EQ(Motors::effective(0.08, 1.0, 0.08), 0.08);  // the band is |c| < 0.08
  EXPECT_DOUBLE_EQ(Motors::effective(-0.5, 1.1, 0.08), -0.55);
  EXPECT_DOUBLE_EQ(Motors::effective(3.0, 0.9, 0.08), 0.9);  // clamped to 1 first
}

TEST(Motors, ANewCommandActsAfterTheLag) {
  Rng rng(0);
  Motors motors(1, {}, rng);
  motors.set_gains(std::vector<double>{1.05});
  motors.command(std::vector<double>{1.0});
  EXPECT_EQ(motors.drive(0, 0), 0.0);  // tick 0 still runs the previous command (rest)
  for (std::size_t t = 1; t < 4; ++t) EXPECT_DOUBLE_EQ(motors.drive(0, t), 1.05);
  EXPECT_DOUBLE_EQ(motors.mean_effort(), 3.0 * 1.05 / 4.0);
  motors.command(std::vector<double>{-0.5});
  EXPECT_DOUBLE_EQ(motors.drive(0, 0), 1.05);
  EXPECT_DOUBLE_EQ(motors.drive(0, 1), -0.525);
  motors.stop();
  EXPECT_EQ(motors.drive(0, 0), 0.0);
  EXPECT_EQ(motors.drive(0, 3), 0.0);
}

TEST(Motors, AWholeStepOfLagRunsTheLastCommand) {
  MotorImperfections m = MotorImperfections::none();
  m.ticks_per_step = 2;
  m.lag_ticks = 2;
  Rng rng(0);
  Motors motors(1, m, rng);
  motors.command(std::vector<double>{0.7});
  EXPECT_EQ(motors.drive(0, 0), 0.0);
  EXPECT_EQ(motors.drive(0, 1), 0.0);
  motors.command(std::vector<double>{0.0});
  EXPECT_DOUBLE_EQ(motors.drive(0, 1), 0.7);
}

TEST(Motors, AnUnpluggedMotorDrivesNothing) {
  Rng rng(0);
  Motors motors(3, MotorImperfections::none(), rng);
  motors.unplug(1);
  motors.command(std::vector<double>{0.5, 1.0, -1.0});
  EXPECT_DOUBLE_EQ(motors.drive(0, 0), 0.5);
  EXPECT_EQ(motors.drive(1, 0), 0.0);
  EXPECT_DOUBLE_EQ(motors.drive(2, 0), -1.0);
  EXPECT_FALSE(motors.plugged(1));
  EXPECT_TRUE(motors.plugged(0));
  EXPECT_THROW(motors.unplug(3), std::out_of_range);
}

TEST(Motors, BadCallsAndConfigsThrow) {
  Rng rng(0);
  Motors motors(2, {}, rng);
  EXPECT_THROW(motors.command(std::vector<double>{1.0}), std::invalid_argument);
  EXPECT_THROW(motors.command(std::vector<double>{NAN, 0.0}), std::invalid_argument);
  EXPECT_THROW(motors.set_gains(std::vector<double>{1.0, -1.0}), std::invalid_argument);
  EXPECT_THROW(Motors(0, {}, rng), std::invalid_argument);
  EXPECT_THROW(Motors(6, {}, rng), std::invalid_argument);
  MotorImperfections m;
  m.lag_ticks = 5;
  EXPECT_THROW(Motors(2, m, rng), std::invalid_argument);
  m = {};
  m.dead_band = 1.0;
  EXPECT_THROW(Motors(2, m, rng), std::invalid_argument);
  m = {};
  m.gain_spread = -0.1;
  EXPECT_THROW(Motors(2, m, rng), std::invalid_argument);
}

// --- Thing One ----------------------------------------------------------------------------------

TEST(ThingOne, IdealMotorsDriveLikeTheDifferentialModel) {
  ThingOne robot(quiet_one(MotorImperfections::none()), 3);
  robot.step(std::vector<double>{1.0, 1.0});
  EXPECT_NEAR(robot.world().robot.position.x, 30.0, kTol);
  EXPECT_NEAR(robot.world().robot.position.y, 0.0, kTol);
  // Opposite wheels spin in place at (30 - (-30))/100 = 0.6 rad/step.
  robot.place({});
  robot.step(std::vector<double>{-1.0, 1.0});
  EXPECT_NEAR(robot.world().robot.heading, 0.6, kTol);
  EXPECT_NEAR(norm(robot.world().robot.position), 0.0, kTol);
}

TEST(ThingOne, GainMismatchCurvesAndTheLagCostsAQuarterStep) {
  ThingOne robot(quiet_one({}), 3);
  robot.motors().set_gains(std::vector<double>{1.1, 0.9});
  robot.step(std::vector<double>{1.0, 1.0});
  // Tick 0 runs the rest command; ticks 1-3 run vl = 30·1.1/4 = 8.25 and vr = 6.75 px/tick:
  // forward 7.5 px and turn -0.015 rad per tick, one arc of 22.5 px turning -0.045 rad. Its chord
  // is 22.5·sinc(0.0225) long at heading -0.0225.
  const Pose& p = robot.world().robot;
  EXPECT_NEAR(p.heading, -0.045, kTol);
  EXPECT_NEAR(p.position.x, 22.492407018830118, 1e-9);
  EXPECT_NEAR(p.position.y, -0.5061645760787953, 1e-9);
  // The IMU reads the step's turn and, from rest, the whole velocity as forward acceleration.
  const ThingOneReading r = robot.reading();
  EXPECT_NEAR(r.yaw_rate, -0.045, kTol);
  EXPECT_NEAR(r.forward_acceleration, 22.5 * std::sin(0.0225) / 0.0225 * std::cos(0.0225), 1e-9);
}

TEST(ThingOne, CommandsInsideTheDeadBandDoNothing) {
  ThingOne robot(quiet_one({}), 3);
  for (int i = 0; i < 5; ++i) robot.step(std::vector<double>{0.07, -0.079});
  EXPECT_EQ(robot.world().robot, Pose{});
  EXPECT_EQ(robot.reading().microphone, 0.0);
}

TEST(ThingOne, LightAndMicrophoneReadTheWorldAndTheMotors) {
  ThingOne robot(quiet_one({}), 3);
  robot.world().ambient_light = 0.4;
  robot.world().ambient_sound = 0.2;
  robot.motors().set_gains(std::vector<double>{1.1, 0.9});
  robot.place({});
  EXPECT_DOUBLE_EQ(robot.reading().light, 0.4);
  EXPECT_DOUBLE_EQ(robot.reading().microphone, 0.2);
  robot.step(std::vector<double>{1.0, 1.0});
  // Effort (3·1.1 + 3·0.9) / (4 ticks · 2 motors) = 0.75; motor_sound 0.5 adds 0.375.
  EXPECT_DOUBLE_EQ(robot.reading().microphone, 0.575);
}

TEST(ThingOne, SensorNoiseHasTheConfiguredSpread) {
  ThingOneConfig c;  // default noise
  ThingOne robot(c, 11);
  robot.world().ambient_light = 0.4;
  std::vector<double> light, gyro;
  for (int i = 0; i < 4000; ++i) {
    robot.place({});
    light.push_back(robot.reading().light);
    gyro.push_back(robot.reading().yaw_rate);
  }
  double mean = 0.0;
  EXPECT_NEAR(sample_sd(light, &mean), c.light_noise, 0.1 * c.light_noise);
  EXPECT_NEAR(mean, 0.4, 0.002);
  EXPECT_NEAR(sample_sd(gyro, &mean), c.gyro_noise, 0.1 * c.gyro_noise);
  EXPECT_EQ(robot.exact_reading().light, 0.4);
  // The same seed gives the same noise; reseeding replays it.
  ThingOne a(c, 5), b(c, 5);
  EXPECT_EQ(a.reading().light, b.reading().light);
  a.reseed_noise(9);
  b.reseed_noise(9);
  a.place({});
  b.place({});
  EXPECT_EQ(a.reading().microphone, b.reading().microphone);
}

TEST(ThingOne, BadConfigsAndCommandsThrow) {
  ThingOneConfig c;
  c.wheelbase = 0.0;
  EXPECT_THROW(ThingOne(c, 0), std::invalid_argument);
  c = {};
  c.light_noise = -1.0;
  EXPECT_THROW(ThingOne(c, 0), std::invalid_argument);
  ThingOne robot({}, 0);
  EXPECT_THROW(robot.step(std::vector<double>{1.0}), std::invalid_argument);
  EXPECT_THROW(robot.step(std::vector<double>{1.0, INFINITY}), std::invalid_argument);
  EXPECT_EQ(robot.world().robot, Pose{});
}

// --- Thing Two ----------------------------------------------------------------------------------

TEST(ThingTwo, IdealWheelsOneAndTwoOppositeDriveStraightAhead) {
  ThingTwo robot(quiet_two(MotorImperfections::none()), 0);
  robot.step(std::vector<double>{0.0, -1.0, 1.0});
  // u = (0, -30, 30): forward (2/3)·2·(√3/2)·30 = 20√3 px, no slip, no turn.
  EXPECT_NEAR(robot.world().robot.position.x, 20.0 * kSqrt3, 1e-9);
  EXPECT_NEAR(robot.world().robot.position.y, 0.0, kTol);
  EXPECT_NEAR(robot.world().robot.heading, 0.0, kTol);
  // All wheels forward: a pure turn of 30/60 = 0.5 rad.
  robot.place({});
  robot.step(std::vector<double>{1.0, 1.0, 1.0});
  EXPECT_NEAR(robot.world().robot.heading, 0.5, kTol);
  EXPECT_NEAR(norm(robot.world().robot.position), 0.0, 1e-9);
}

TEST(ThingTwo, MismatchedGainsMakeItLopsided) {
  ThingTwo robot(quiet_two({}), 0);
  robot.motors().set_gains(std::vector<double>{1.0, 0.9, 1.1});
  robot.step(std::vector<double>{0.0, -1.0, 1.0});
  // Ticks 1-3 each: u = (0, -6.75, 8.25): forward (2/3)(√3/2)(15) = 5√3, left
  // (2/3)(-1/2)(1.5) = -0.5, turn 1.5/180 = 1/120 rad. Three ticks: one arc of twist
  // (15√3, -1.5, 0.025).
  const Pose& p = robot.world().robot;
  EXPECT_NEAR(p.heading, 0.025, kTol);
  const double k = std::sin(0.0125) / 0.0125;  // chord factor
  const double c = std::cos(0.0125), s = std::sin(0.0125);
  EXPECT_NEAR(p.position.x, k * (15.0 * kSqrt3 * c + 1.5 * s), 1e-9);
  EXPECT_NEAR(p.position.y, k * (15.0 * kSqrt3 * s - 1.5 * c), 1e-9);
  EXPECT_NEAR(robot.reading().yaw_rate, 0.025, kTol);
}

TEST(ThingTwo, AnUnpluggedFrontWheelTurnsAStrafeIntoATurn) {
  ThingTwo robot(quiet_two(MotorImperfections::none()), 0);
  robot.motors().unplug(0);
  robot.step(std::vector<double>{1.0, 0.0, 0.0});
  EXPECT_EQ(robot.world().robot, Pose{});
  // A healthy strafe to the left, (1, -0.5, -0.5), with wheel 0 dead: u = (0, -15, -15) gives
  // forward 0, left (2/3)(-1/2)(-30) = 10 px and turn -30/180 = -1/6 rad.
  robot.step(std::vector<double>{1.0, -0.5, -0.5});
  EXPECT_NEAR(robot.world().robot.heading, -1.0 / 6.0, kTol);
  const Pose expected = integrate_twist({}, {0.0, 10.0, -1.0 / 6.0});
  EXPECT_NEAR(robot.world().robot.position.x, expected.position.x, 1e-9);
  EXPECT_NEAR(robot.world().robot.position.y, expected.position.y, 1e-9);
  // Still forward: wheel 0 does not roll along the heading.
  robot.place({});
  robot.step(std::vector<double>{0.0, -1.0, 1.0});
  EXPECT_NEAR(robot.world().robot.position.x, 20.0 * kSqrt3, 1e-9);
}

TEST(ThingTwo, LineSensorTellsOnlyTheSide) {
  ThingTwo robot(quiet_two({}), 0);
  robot.world().line = {{0.0, 0.0}, 0.0, true};  // the x axis, direction +x: left is +y
  const std::vector<std::pair<double, int>> cases = {
      {15.0, -1}, {-15.0, 1}, {5.0, 0}, {10.0, 0}, {-10.0, 0}, {10.01, -1}, {300.0, -1}};
  for (const auto& [y, side] : cases) {
    robot.place({{7.0, y}, 0.4});
    EXPECT_EQ(robot.reading().line, side) << y;
  }
  // A line along +y through (100, 0): the robot at x = 80 is on its left.
  robot.world().line = {{100.0, 0.0}, kPi / 2, true};
  robot.place({{80.0, 50.0}, 0.0});
  EXPECT_EQ(robot.reading().line, -1);
}

TEST(ThingTwo, ZxSensorSeesTheBallInRangeAndFieldOfView) {
  ThingTwo robot(quiet_two({}), 0);
  robot.world().ball = {{160.0, 30.0}, 20.0, true};
  robot.place({});
  // The sensor is at (60, 0): the ball is 100 ahead and 30 to the left, atan(0.3) < 0.6 rad.
  EXPECT_TRUE(robot.reading().zx.object);
  EXPECT_NEAR(robot.reading().zx.x, 30.0, kTol);
  EXPECT_NEAR(robot.reading().zx.z, 100.0, kTol);
  // Facing +y, the same relative place is (-30, 160).
  robot.world().ball.position = {-30.0, 160.0};
  robot.place({{}, kPi / 2});
  EXPECT_NEAR(robot.reading().zx.x, 30.0, 1e-9);
  EXPECT_NEAR(robot.reading().zx.z, 100.0, 1e-9);
  // Out of the field of view (45°), beyond the range (340 px), behind, or absent: no object.
  for (Vec2 ball : {Vec2{160.0, 100.0}, Vec2{400.0, 0.0}, Vec2{-100.0, 0.0}}) {
    robot.world().ball.position = ball;
    robot.place({});
    EXPECT_FALSE(robot.reading().zx.object) << ball.x << "," << ball.y;
    EXPECT_EQ(robot.reading().zx.x, 0.0);
  }
  robot.world().ball = {{160.0, 0.0}, 20.0, false};
  robot.place({});
  EXPECT_FALSE(robot.reading().zx.object);
}

TEST(ThingTwo, ColourSensorSeesTheTapeOrTheFloor) {
  ThingTwoConfig c = quiet_two({});
  ThingTwo robot(c, 0);
  robot.world().line = {{0.0, 0.0}, 0.0, true};
  robot.place({{0.0, 3.0}, 0.0});
  EXPECT_EQ(robot.reading().colour.r, c.line_colour.r);
  robot.place({{0.0, 30.0}, 0.0});
  EXPECT_EQ(robot.reading().colour.g, c.floor_colour.g);
}

TEST(ThingTwo, ImuReadsSidewaysAcceleration) {
  ThingTwo robot(quiet_two(MotorImperfections::none()), 0);
  // A pure strafe left: u = (l, -l/2, -l/2) for l = 30·(2/3)... command (1, -0.5, -0.5) gives
  // left (2/3)(30 + 7.5 + 7.5) = 30 px from rest.
  robot.step(std::vector<double>{1.0, -0.5, -0.5});
  EXPECT_NEAR(robot.reading().acceleration.y, 30.0, 1e-9);
  EXPECT_NEAR(robot.reading().acceleration.x, 0.0, 1e-9);
  robot.step(std::vector<double>{1.0, -0.5, -0.5});
  EXPECT_NEAR(robot.reading().acceleration.y, 0.0, 1e-9);  // steady speed
}

TEST(ThingTwo, LineNoiseFlipsTheSideOnlyNearTheEdge) {
  ThingTwoConfig c;  // line_noise 2 px
  ThingTwo robot(c, 4);
  robot.world().line = {{0.0, 0.0}, 0.0, true};
  int flips_near = 0, flips_far = 0;
  for (int i = 0; i < 2000; ++i) {
    robot.place({{0.0, 11.0}, 0.0});  // 1 px outside the band: about 31 % read "on"
    flips_near += robot.reading().line != -1;
    robot.place({{0.0, 30.0}, 0.0});  // 10 sigma outside
    flips_far += robot.reading().line != -1;
  }
  EXPECT_GT(flips_near, 450);
  EXPECT_LT(flips_near, 800);
  EXPECT_EQ(flips_far, 0);
}

// --- Thing Three --------------------------------------------------------------------------------

TEST(ThingThree, ForwardKinematicsByHand) {
  const ThingThreeConfig c;
  // All joints at 0: every link horizontal along +x at the shoulder's height.
  ArmPoints p = forward_kinematics(c, {});
  EXPECT_NEAR(p.elbow.x, 120.0, kTol);
  EXPECT_NEAR(p.wrist.x, 240.0, kTol);
  EXPECT_NEAR(p.tool.x, 300.0, kTol);
  EXPECT_NEAR(p.tool.z, 80.0, kTol);
  // Elbow bent straight down: the forearm and hand hang below the elbow.
  p = forward_kinematics(c, {0.0, 0.0, -kPi / 2, 0.0, 0.0});
  EXPECT_NEAR(p.tool.x, 120.0, 1e-9);
  EXPECT_NEAR(p.tool.z, 80.0 - 180.0, 1e-9);
  // Yaw turns the whole plane: shoulder up, arm straight up at yaw pi/2.
  p = forward_kinematics(c, {kPi / 2, kPi / 2, 0.0, 0.0, 1.0});
  EXPECT_NEAR(p.tool.x, 0.0, 1e-9);
  EXPECT_NEAR(p.tool.y, 0.0, 1e-9);
  EXPECT_NEAR(p.tool.z, 380.0, 1e-9);
  // Shoulder 30° up, elbow 30° down, wrist 90° down, yaw 90°: the hand points straight down.
  p = forward_kinematics(c, {kPi / 2, kPi / 6, -kPi / 6, -kPi / 2, 0.0});
  EXPECT_NEAR(p.wrist.y, 120.0 * std::cos(kPi / 6) + 120.0, 1e-9);
  EXPECT_NEAR(p.wrist.z, 80.0 + 60.0, 1e-9);
  EXPECT_NEAR(p.tool.z, 80.0, 1e-9);
  EXPECT_NEAR(p.tool.x, 0.0, 1e-9);
}

TEST(ThingThree, InverseKinematicsRoundTripsAndRefusesTheUnreachable) {
  const ThingThreeConfig c;
  for (Vec3 target : {Vec3{170.0, 40.0, 0.0}, Vec3{130.0, -40.0, 0.0}, Vec3{-120.0, 80.0, 20.0}}) {
    const auto joints = inverse_kinematics(c, target, -kPi / 2);
    ASSERT_TRUE(joints.has_value()) << target.x;
    const ArmPoints p = forward_kinematics(c, *joints);
    EXPECT_NEAR(p.tool.x, target.x, 1e-9);
    EXPECT_NEAR(p.tool.y, target.y, 1e-9);
    EXPECT_NEAR(p.tool.z, target.z, 1e-9);
    EXPECT_NEAR(p.wrist.z - p.tool.z, c.hand, 1e-9);  // pointing straight down
    EXPECT_GT(p.elbow.z, p.wrist.z);
  }
  EXPECT_FALSE(inverse_kinematics(c, {400.0, 0.0, 0.0}, -kPi / 2).has_value());
}

TEST(ThingThree, JointsStayWithinTheirLimitsAndTheirSpeed) {
  ThingThree arm(quiet_three(MotorImperfections::none()), 0);
  arm.step(std::vector<double>{0.0, 1.0, 0.0, 0.0, -1.0});
  EXPECT_NEAR(arm.joints()[1], 0.15, kTol);
  EXPECT_NEAR(arm.joints()[4], -0.15, kTol);
  arm.set_joints({0.0, 1.75, 0.0, 0.0, 0.0});
  arm.step(std::vector<double>{0.0, 1.0, 0.0, 0.0, 0.0});
  EXPECT_EQ(arm.joints()[1], 1.8);  // the shoulder's limit
  arm.set_joints({9.0, -9.0, 9.0, 0.0, 0.0});
  EXPECT_EQ(arm.joints()[0], 2.6);
  EXPECT_EQ(arm.joints()[1], -0.2);
  EXPECT_EQ(arm.joints()[2], 0.3);
}

TEST(ThingThree, ServoImperfections) {
  ThingThree arm(quiet_three({}), 0);
  arm.motors().set_gains(std::vector<double>{1.0, 1.1, 1.0, 1.0, 1.0});
  arm.step(std::vector<double>{0.0, 1.0, 0.05, 0.0, 0.0});
  // Lag: 3 of 4 ticks at 0.15·1.1; the elbow's 0.05 is inside the dead band.
  EXPECT_NEAR(arm.joints()[1], 0.75 * 0.165, kTol);
  EXPECT_EQ(arm.joints()[2], 0.0);
  arm.step(std::vector<double>{0.0, 1.0, 0.05, 0.0, 0.0});
  EXPECT_NEAR(arm.joints()[1], 0.75 * 0.165 + 0.165, kTol);
}

TEST(ThingThree, PositionControlReachesTheTargetAtTheMaximumSpeed) {
  ThingThree arm({}, 0);
  EXPECT_EQ(arm.move_to({0.0, 0.4, -0.3, 0.0, 0.0}), 3u);  // 0.4 / 0.15 = 2.7 steps
  EXPECT_EQ(arm.joints()[1], 0.4);
  EXPECT_EQ(arm.joints()[2], -0.3);
  EXPECT_EQ(arm.move_to(arm.joints()), 0u);
}

TEST(ThingThree, SonarsSeeTheBallInTheirBeams) {
  ThingThree arm(quiet_three({}), 0);
  // On the axis, at the sensors' height, 200 px ahead: 0.3 rad off both beams' axes.
  arm.ball() = {{200.0, 0.0, 40.0}, 20.0, true};
  EXPECT_NEAR(arm.sonar_range(0), 180.0, kTol);
  EXPECT_NEAR(arm.sonar_range(1), 180.0, kTol);
  // 0.5 rad to the left: inside the left beam (0.2 off), outside the right (0.8 off).
  arm.ball().position = {200.0 * std::cos(0.5), 200.0 * std::sin(0.5), 40.0};
  EXPECT_NEAR(arm.sonar_range(0), 180.0, 1e-9);
  EXPECT_EQ(arm.sonar_range(1), 500.0);
  // Turning the base to the ball's bearing centres it.
  arm.set_joints({0.5, 0.0, 0.0, 0.0, 0.0});
  EXPECT_NEAR(arm.sonar_range(1), 180.0, 1e-9);
  // Above the sensors: 150 out and 200 up is 250 away.
  arm.set_joints({});
  arm.ball().position = {150.0, 0.0, 240.0};
  EXPECT_NEAR(arm.sonar_range(0), 230.0, 1e-9);
  // Outside both beams, beyond the range, or no ball: the maximum range.
  arm.ball().position = {0.0, 200.0, 40.0};
  EXPECT_EQ(arm.sonar_range(0), 500.0);
  arm.ball().position = {600.0, 0.0, 40.0};
  EXPECT_EQ(arm.sonar_range(1), 500.0);
  arm.ball().present = false;
  EXPECT_EQ(arm.sonar_range(0), 500.0);
  EXPECT_THROW((void)arm.sonar_range(2), std::out_of_range);
}

TEST(ThingThree, ReadingsCarryNoise) {
  ThingThreeConfig c;
  ThingThree arm(c, 2);
  arm.ball() = {{200.0, 0.0, 40.0}, 20.0, true};
  std::vector<double> joint, sonar;
  for (int i = 0; i < 4000; ++i) {
    arm.set_joints({});
    joint.push_back(arm.reading().joints[1]);
    sonar.push_back(arm.reading().sonar[0]);
  }
  double mean = 0.0;
  EXPECT_NEAR(sample_sd(joint, &mean), c.joint_noise, 0.1 * c.joint_noise);
  EXPECT_NEAR(mean, 0.0, 0.001);
  EXPECT_NEAR(sample_sd(sonar, &mean), c.sonar_noise, 0.1 * c.sonar_noise);
  EXPECT_NEAR(mean, 180.0, 0.5);
  EXPECT_EQ(arm.exact_reading().sonar[0], 180.0);
}

TEST(ThingThree, BadConfigsThrow) {
  ThingThreeConfig c;
  c.joint_min[2] = 1.0;
  EXPECT_THROW(ThingThree(c, 0), std::invalid_argument);
  c = {};
  c.sonar_beam_half_width = 2.0;
  EXPECT_THROW(ThingThree(c, 0), std::invalid_argument);
  ThingThree arm({}, 0);
  EXPECT_THROW(arm.step(std::vector<double>{1.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(arm.set_joints({NAN, 0.0, 0.0, 0.0, 0.0}), std::invalid_argument);
}

}  // namespace
}  // namespace fido::sim
