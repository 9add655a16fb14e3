#include "status_json.h"

#include <cmath>

#include "fido/sim/benchmark_tasks.h"
#include "fido/sim/world.h"

namespace fido::serve {
namespace {

using nlohmann::json;

template <class T>
json optional_to_json(const std::optional<T>& value) {
  return value ? json(*value) : json(nullptr);
}

// Each channel with its value now, or null before there is one.
json channels_to_json(const std::vector<RobotChannel>& channels, const std::vector<double>& values,
                      bool actuators) {
  json out = json::array();
  for (std::size_t i = 0; i < channels.size(); ++i) {
    const RobotChannel& c = channels[i];
    json item{{"name", c.name}, {"min", c.min}, {"max", c.max}};
    if (actuators) item["stop"] = c.stop;
    item["value"] = i < values.size() ? json(values[i]) : json(nullptr);
    out.push_back(std::move(item));
  }
  return out;
}

json point(sim::Vec2 p) { return json{{"x", p.x}, {"y", p.y}}; }
json point(sim::Vec3 p) { return json{{"x", p.x}, {"y", p.y}, {"z", p.z}}; }

json view_to_json(const sim::SceneView& view) {
  return {{"x", view.centre.x}, {"y", view.centre.y}, {"radius", view.radius}};
}

constexpr double kRobotRadius = sim::kWheelbase / 2;  // px, as render_svg draws the body
}  // namespace

json status_to_json(const SessionStatus& s) {
  return json{
      {"mode", std::string(to_string(s.mode))},
      {"rewards", s.rewards},
      {"given_rewards", s.given_rewards},
      {"learner", std::string(to_string(s.learner))},
      {"uncertainty", s.uncertainty},
      {"temperature", s.temperature},
      {"actions", s.actions},
      {"actions_per_reward", s.actions_per_reward},
      {"waiting_for_reward", s.waiting_for_reward},
      {"autoreward", s.autoreward},
      {"last_reward", optional_to_json(s.last_reward)},
      {"robot", s.robot},
      {"transport", s.transport},
      {"sensors", channels_to_json(s.sensors, s.readings, false)},
      {"actuators", channels_to_json(s.actuators, s.outputs, true)},
      {"watchdog_ms", optional_to_json(s.watchdog_ms)},
      {"clamped_readings", s.clamped_readings},
      {"task", optional_to_json(s.task)},
      {"state", s.state},
      {"action", s.action},
      {"fault", optional_to_json(s.fault)},
      {"save_error", optional_to_json(s.save_error)},
      {"model", optional_to_json(s.model)},
      {"saved_rewards", optional_to_json(s.saved_rewards)},
      {"rate_hz", s.rate_hz},
      {"pace", std::string(to_string(s.pace))},
      {"credit_window", json::array({s.credit_window_min, s.credit_window_max})},
      {"credit_rule", s.credit_rule},
      {"last_credited", optional_to_json(s.last_credited)},
      {"credited_actions", s.credited_actions},
      {"credited_delays", s.credited_delays},
  };
}

json world_to_json(const sim::World& world, const sim::SceneView& view) {
  json trail = json::array();
  for (const sim::Vec2& p : world.trail) trail.push_back(json::array({p.x, p.y}));
  json w{
      {"body", view.wheel_angles.empty() ? "differential" : "kiwi"},
      {"robot",
       {{"x", world.robot.position.x},
        {"y", world.robot.position.y},
        {"heading", world.robot.heading},
        {"radius", kRobotRadius}}},
      {"trail", std::move(trail)},
      {"target", nullptr},
      {"beacon", nullptr},
      {"line", nullptr},
      {"ball", nullptr},
      {"light", nullptr},
      {"led", {{"r", world.outputs.led.r}, {"g", world.outputs.led.g}, {"b", world.outputs.led.b}}},
      {"buzzer", {{"tone_hz", world.outputs.buzzer.tone_hz}, {"volume", world.outputs.buzzer.volume}}},
      {"motors", world.outputs.motors},
      {"view", view_to_json(view)},
  };
  if (world.target.present) {
    json t = point(world.target.position);
    t["radius"] = world.target.radius;
    w["target"] = std::move(t);
  }
  if (world.beacon.present) w["beacon"] = point(world.beacon.position);
  if (world.line.present) {
    json l = point(world.line.point);
    l["direction"] = world.line.direction;
    w["line"] = std::move(l);
  }
  if (view.shows_light) w["light"] = world.ambient_light;
  if (world.ball.present) {
    json b = point(world.ball.position);
    b["radius"] = world.ball.radius;
    w["ball"] = std::move(b);
  }
  json wheels = json::array();
  for (std::size_t i = 0; i < view.wheel_angles.size(); ++i) {
    wheels.push_back({{"angle", view.wheel_angles[i]},
                      {"plugged", i < view.wheels_plugged.size() && view.wheels_plugged[i]}});
  }
  w["wheels"] = std::move(wheels);
  json plugged = json::array();
  for (bool p : view.wheels_plugged) plugged.push_back(p);
  w["plugged"] = std::move(plugged);
  w["draggable"] = view.draggable;
  return w;
}

json arm_to_json(const sim::ArmScene& arm, const sim::SceneView& view) {
  const sim::ThingThreeConfig& c = arm.config;
  json sonars = json::array();
  for (std::size_t i = 0; i < arm.sonar.size(); ++i) {
    sonars.push_back({{"yaw", sim::sonar_yaw(c, arm.joints[0], i)},
                      {"height", c.sonar_height},
                      {"half_width", c.sonar_beam_half_width},
                      {"max_range", c.sonar_max_range},
                      {"range", arm.sonar[i]}});
  }
  json waypoints = json::array();
  for (const sim::Vec3& p : arm.waypoints) waypoints.push_back(point(p));
  json pen = json::array();
  for (const sim::Vec3& p : arm.pen) pen.push_back(json::array({p.x, p.y, p.z}));
  json ball = nullptr;
  if (arm.ball.present) {
    ball = point(arm.ball.position);
    ball["radius"] = arm.ball.radius;
  }
  json a{
      {"joints", arm.joints},
      {"base_height", c.base_height},
      {"reach", c.upper_arm + c.forearm + c.hand},
      {"shoulder", point(arm.points.shoulder)},
      {"elbow", point(arm.points.elbow)},
      {"wrist", point(arm.points.wrist)},
      {"tool", point(arm.points.tool)},
      {"sonars", std::move(sonars)},
      {"ball", ball},
      {"waypoints", std::move(waypoints)},
      {"waypoint", optional_to_json(arm.waypoint)},
      {"pen", std::move(pen)},
  };
  // The ball also at the top level, as in a world: what the page drags, seen from above.
  return json{
      {"body", "arm"},
      {"arm", std::move(a)},
      {"ball", std::move(ball)},
      {"view", view_to_json(view)},
      {"draggable", view.draggable},
  };
}

}  // namespace fido::serve
