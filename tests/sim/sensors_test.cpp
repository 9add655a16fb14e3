#include "fido/sim/sensors.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fido/sim/simulator.h"

namespace fido::sim {
namespace {

constexpr double kTol = 1e-12;

TEST(Beacon, InverseSquareOnTwoAxes) {
  World w;
  w.beacon = {{100.0, 0.0}, 1.0, 50.0, true};
  // 100 px straight ahead: (50/100)² = 0.25, all on the forward axis.
  BeaconReading r = read_beacon(w);
  EXPECT_NEAR(r.x, 0.25, kTol);
  EXPECT_NEAR(r.y, 0.0, kTol);
  // Twice as far: a quarter of the reading.
  w.beacon.position = {200.0, 0.0};
  EXPECT_NEAR(read_beacon(w).x, 0.0625, kTol);
  // Facing +y with the beacon at (-100, 0): it is 100 px to the robot's left.
  w.robot.heading = kPi / 2;
  w.beacon.position = {-100.0, 0.0};
  r = read_beacon(w);
  EXPECT_NEAR(r.x, 0.0, kTol);
  EXPECT_NEAR(r.y, 0.25, kTol);
  // 45° to the right at distance 100·√2: strength 0.125, split by cos and sin of -45°.
  w.robot.heading = 0.0;
  w.beacon.position = {100.0, -100.0};
  r = read_beacon(w);
  EXPECT_NEAR(r.x, 0.125 / std::sqrt(2.0), kTol);
  EXPECT_NEAR(r.y, -0.125 / std::sqrt(2.0), kTol);
}

TEST(Beacon, SaturatesInsideReferenceDistanceAndVanishesWhenRemoved) {
  World w;
  w.beacon = {{20.0, 0.0}, 3.0, 50.0, true};
  EXPECT_NEAR(read_beacon(w).x, 3.0, kTol);
  w.beacon.present = false;
  EXPECT_EQ(read_beacon(w).x, 0.0);
  EXPECT_EQ(read_beacon(w).y, 0.0);
}

TEST(LineSensor, SignedDistanceAndSide) {
  World w;
  w.line = {{0.0, 100.0}, 0.0, true};
  w.robot = {{5.0, 130.0}, 0.25};
  LineReading r = read_line(w);
  EXPECT_NEAR(r.signed_distance, 30.0, kTol);
  EXPECT_EQ(r.side, 1);
  EXPECT_NEAR(r.distance, 30.0, kTol);
  EXPECT_NEAR(r.relative_heading, 0.25, kTol);
  w.robot.position = {-7.0, 40.0};
  r = read_line(w);
  EXPECT_NEAR(r.signed_distance, -60.0, kTol);
  EXPECT_EQ(r.side, -1);
  // A line up the y-axis: (10, 0) is to its right, (-10, 3) to its left.
  const Line vertical{{0.0, 0.0}, kPi / 2, true};
  EXPECT_NEAR(line_signed_distance(vertical, {10.0, 0.0}), -10.0, kTol);
  EXPECT_NEAR(line_signed_distance(vertical, {-10.0, 3.0}), 10.0, kTol);
}

TEST(LightSensor, AmbientPlusInverseSquare) {
  World w;
  w.ambient_light = 0.1;
  w.light = {{40.0, 0.0}, 2.0, 10.0, true};
  // 0.1 + 2·(10/40)² = 0.225.
  EXPECT_NEAR(light_intensity(w), 0.225, kTol);
  w.infrared = {{0.0, -20.0}, 1.0, 10.0, true};
  EXPECT_NEAR(infrared_intensity(w), 0.25, kTol);
  w.light.present = false;
  EXPECT_NEAR(light_intensity(w), 0.1, kTol);
}

TEST(Microphone, HearsSourceAndOwnBuzzer) {
  World w;
  w.sound = {{0.0, 100.0}, 1.0, 50.0, true};
  EXPECT_NEAR(microphone_level(w), 0.25, kTol);
  w.outputs.buzzer = {880.0, 0.5};
  EXPECT_NEAR(microphone_level(w), 0.75, kTol);
}

TEST(BallSensor, OffsetsRelativeToHeading) {
  World w;
  w.ball = {{-20.0, 50.0}, 10.0, true};
  w.robot.heading = kPi / 2;  // facing +y: the ball is 50 ahead and 20 to the left
  const BallReading r = read_ball(w);
  EXPECT_TRUE(r.visible);
  EXPECT_NEAR(r.horizontal, 20.0, kTol);
  EXPECT_NEAR(r.vertical, 50.0, kTol);
  w.ball.present = false;
  EXPECT_FALSE(read_ball(w).visible);
}

TEST(TargetBearing, UnitVectorInRobotFrame) {
  const Vec2 b = target_bearing({{10.0, 10.0}, kPi / 2}, {10.0, 110.0});  // dead ahead
  EXPECT_NEAR(b.x, 1.0, kTol);
  EXPECT_NEAR(b.y, 0.0, kTol);
  const Vec2 behind_right = target_bearing({{}, 0.0}, {-30.0, -30.0});
  EXPECT_NEAR(behind_right.x, -1.0 / std::sqrt(2.0), kTol);
  EXPECT_NEAR(behind_right.y, -1.0 / std::sqrt(2.0), kTol);
}

TEST(Imu, GyroCompassAndAcceleration) {
  Simulator sim({}, 1);  // differential drive by default
  const std::vector<double> spin{-1.0, 1.0}, forward{1.0, 1.0};
  sim.step(spin);
  ImuReading imu = read_imu(sim.world());
  EXPECT_NEAR(imu.gyro, 0.75, kTol);
  EXPECT_NEAR(imu.compass, 0.75, kTol);
  EXPECT_NEAR(imu.acceleration.x, 0.0, kTol);
  // From rest to 30 px/step along the heading in one step: 30 px/step² forward in the body frame.
  sim.step(forward);
  imu = read_imu(sim.world());
  EXPECT_NEAR(imu.gyro, 0.0, kTol);
  EXPECT_NEAR(imu.acceleration.x, 30.0, 1e-9);
  EXPECT_NEAR(imu.acceleration.y, 0.0, 1e-9);
  EXPECT_EQ(sim.world().outputs.motors, forward);
}

TEST(Simulator, NoiseIsSeededAndOffByDefault) {
  SimulatorConfig config;
  config.sensor_noise = 0.01;
  Simulator a(config, 7), b(config, 7), c(config, 8);
  for (Simulator* s : {&a, &b, &c}) s->world().ambient_light = 0.5;
  const double la = a.sense().light, lb = b.sense().light, lc = c.sense().light;
  EXPECT_EQ(la, lb);
  EXPECT_NE(la, lc);
  EXPECT_NE(la, 0.5);
  Simulator exact({}, 7);
  exact.world().ambient_light = 0.5;
  EXPECT_EQ(exact.sense().light, 0.5);
}

}  // namespace
}  // namespace fido::sim
