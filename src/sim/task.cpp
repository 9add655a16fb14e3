#include "fido/sim/task.h"

#include <stdexcept>

#include "fido/sim/benchmark_tasks.h"

namespace fido::sim {

std::vector<std::string> task_names() { return {"flash", "float", "drive", "line", "noisy-line"}; }

std::unique_ptr<Task> make_task(std::string_view name) {
  if (name == "flash") return std::make_unique<FlashTask>();
  if (name == "float") return std::make_unique<FloatTask>();
  if (name == "drive") return std::make_unique<DriveTask>();
  if (name == "line") return std::make_unique<LineTask>(false);
  if (name == "noisy-line") return std::make_unique<LineTask>(true);
  std::string valid;
  for (const std::string& n : task_names()) valid += (valid.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown task '" + std::string(name) + "'; valid tasks: " + valid);
}

}  // namespace fido::sim
