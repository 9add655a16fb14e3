// Built against an installed Fido by run_install_test.sh: one choose_action()/reward() step.
#include <cstdio>
#include <vector>

#include <fido/fido.h>

int main() {
  fido::ControlSystemConfig config;
  config.state_dims = 1;
  config.action_min = {0.0};
  config.action_max = {1.0};
  fido::ControlSystem learner(config);

  const std::vector<double> action = learner.choose_action({0.5});
  if (action.size() != 1 || !(action[0] >= 0.0 && action[0] <= 1.0)) {
    std::printf("fido consumer: bad action\n");
    return 1;
  }
  learner.reward(1.0, {0.25});
  if (learner.stats().rewards != 1) {
    std::printf("fido consumer: reward not applied\n");
    return 1;
  }
  std::printf("fido %d.%d.%d consumer: action %.3f, reward applied\n", fido::kVersionMajor,
              fido::kVersionMinor, fido::kVersionPatch, action[0]);
  return 0;
}
