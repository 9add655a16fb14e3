#include "fido/sim/task.h"

#include <stdexcept>

#include "fido/sim/benchmark_tasks.h"
#include "fido/sim/hardware_tasks.h"

namespace fido::sim {

std::vector<std::string> hardware_task_names() {
  return {"stay-still",   "drive-to-point",         "drive-straight",
          "line-following", "fetch",                "limping-line-following",
          "limping-line-following-fresh", "draw-square", "ping-pong"};
}

std::vector<TaskSuite> task_suites() {
  return {{"simulated", {"flash", "float", "drive", "line", "noisy-line"}},
          {"hardware", hardware_task_names()}};
}

std::vector<std::string> task_names() {
  std::vector<std::string> names;
  for (const TaskSuite& suite : task_suites()) {
    names.insert(names.end(), suite.tasks.begin(), suite.tasks.end());
  }
  return names;
}

std::unique_ptr<Task> make_task(std::string_view name) {
  using Variant = LineFollowingTask::Variant;
  if (name == "flash") return std::make_unique<FlashTask>();
  if (name == "float") return std::make_unique<FloatTask>();
  if (name == "drive") return std::make_unique<DriveTask>();
  if (name == "line") return std::make_unique<LineTask>(false);
  if (name == "noisy-line") return std::make_unique<LineTask>(true);
  if (name == "stay-still") return std::make_unique<StayStillTask>();
  if (name == "drive-to-point") return std::make_unique<DriveToPointTask>();
  if (name == "drive-straight") return std::make_unique<DriveStraightTask>();
  if (name == "line-following") return std::make_unique<LineFollowingTask>(Variant::healthy);
  if (name == "fetch") return std::make_unique<FetchTask>();
  if (name == "limping-line-following") {
    return std::make_unique<LineFollowingTask>(Variant::limping);
  }
  if (name == "limping-line-following-fresh") {
    return std::make_unique<LineFollowingTask>(Variant::limping_fresh);
  }
  if (name == "draw-square") return std::make_unique<DrawSquareTask>();
  if (name == "ping-pong") return std::make_unique<PingPongTask>();
  std::string valid;
  for (const std::string& n : task_names()) valid += (valid.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown task '" + std::string(name) + "'; valid tasks: " + valid);
}

}  // namespace fido::sim
