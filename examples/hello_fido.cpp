// Teach Fido the paper's "Flash" task: set an LED's brightness to the light level it senses.
// The reward is 1 - |brightness - light|, the only thing Fido is told.
#include <cmath>
#include <cstdio>

#include <fido/fido.h>

int main() {
  fido::ControlSystemConfig config;
  config.state_dims = 1;      // one sensor: light intensity in [0, 1]
  config.action_min = {0.0};  // one output: LED brightness in [0, 1]
  config.action_max = {1.0};
  config.seed = 7;
  fido::ControlSystem fido(config);

  fido::Rng world(2024);  // the environment's own randomness
  double light = world.uniform();
  int rewards = 0;
  for (; rewards < 200; ++rewards) {
    const double brightness = fido.choose_action({light})[0];
    const double reward = 1.0 - std::abs(brightness - light);
    light = world.uniform();
    fido.reward(reward, {light});

    double error = 0;  // how far the greedy policy is from perfect, over 11 test levels
    for (int i = 0; i <= 10; ++i) error += std::abs(fido.best_action({i / 10.0})[0] - i / 10.0) / 11;
    if (error <= 0.1) {
      ++rewards;
      break;
    }
  }

  std::printf("Fido learned Flash after %d rewards.\n  light  brightness\n", rewards);
  for (int i = 0; i <= 10; i += 2) {
    std::printf("  %4.1f   %5.2f\n", i / 10.0, fido.best_action({i / 10.0})[0]);
  }
  const fido::LearnerStats s = fido.stats();
  std::printf("uncertainty %.4g, temperature %.3g, %zu hidden neurons, %zu wires\n", s.uncertainty,
              s.temperature, s.hidden_neurons, s.wires);
  return 0;
}
