#!/usr/bin/env python3
"""A night light on a Raspberry Pi that you train with two buttons.

The LED should shine brighter the darker the room is. Fido sees the light level and sets the LED;
you press Good when the brightness is right and Bad when it is not. That is all it is told.

Wiring (gpiozero pin numbers, BCM):
  - light sensor: a photoresistor divider on channel 0 of an MCP3008 ADC (SPI)
  - LED: GPIO 18, through a resistor (PWM)
  - buttons: Good on GPIO 23, Bad on GPIO 24, each to ground
Keep the photoresistor out of the LED's own light.

    python3 dimmer_gpio.py                     # on the Pi (needs python3-gpiozero)
    python3 dimmer_gpio.py --dry-run           # anywhere: a simulated room, LED and person

The model is saved to --model every 10 rewards and at Ctrl-C, and resumed at the next start.
"""
import argparse
import os
import random
import signal
import sys
import time

import fido


class Hardware:
    """The Pi: an MCP3008 light sensor, a PWM LED and two buttons."""

    def __init__(self, reward_timeout):
        from gpiozero import MCP3008, Button, PWMLED  # only on the Pi

        self.sensor = MCP3008(channel=0)
        self.led = PWMLED(18)
        self.good, self.bad = Button(23), Button(24)
        self.timeout = reward_timeout

    def light(self):
        return self.sensor.value

    def set_led(self, brightness):
        self.led.value = brightness

    def feedback(self, light, brightness):
        """+1 for Good, -1 for Bad, None when nobody pressed within the timeout."""
        deadline = time.monotonic() + self.timeout
        while time.monotonic() < deadline:
            for button, verdict in ((self.good, 1.0), (self.bad, -1.0)):
                if button.is_pressed:
                    button.wait_for_release()
                    return verdict
            time.sleep(0.01)
        return None


class DryRun:
    """A room whose light changes, an LED, and a person who wants brightness = 1 - light."""

    def __init__(self, seed):
        self.rng = random.Random(seed)
        self.level = self.rng.random()

    def light(self):
        self.level = self.rng.random()
        return self.level

    def set_led(self, brightness):
        self.brightness = brightness

    def feedback(self, light, brightness):
        # A graded verdict, as with the training app's slider: +1 when exactly right.
        return 1.0 - 2.0 * abs(brightness - (1.0 - light))


def greedy_error(learner):
    """Mean |brightness - (1 - light)| of the trained policy over 11 light levels."""
    return sum(abs(learner.best_action([v / 10])[0] - (1 - v / 10)) for v in range(11)) / 11


def load_or_create(path, seed):
    if path and os.path.exists(path):
        learner = fido.ControlSystem.load(path)
        print(f"resumed {path} after {learner.stats().rewards} rewards")
        return learner
    return fido.ControlSystem(state_dims=1, action_min=[0.0], action_max=[1.0], seed=seed)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dry-run", action="store_true", help="simulate the room, LED and person")
    parser.add_argument("--model", default="dimmer.fido", help="model file to resume and save")
    parser.add_argument("--steps", type=int, default=300, help="rewards before stopping")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--timeout", type=float, default=10.0, help="seconds to wait for a press")
    args = parser.parse_args(argv)

    robot = DryRun(args.seed) if args.dry_run else Hardware(args.timeout)
    learner = load_or_create(args.model, args.seed)
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(0))
    try:
        light = robot.light()
        for step in range(1, args.steps + 1):
            brightness = learner.choose_action([light])[0]
            robot.set_led(brightness)
            reward = robot.feedback(light, brightness)
            light = robot.light()  # after the action: the next step's state
            if reward is None:
                continue  # no verdict: nothing to learn from
            learner.reward(reward, [light])
            if step % 10 == 0:
                learner.save(args.model)
                error = greedy_error(learner)
                print(f"{learner.stats().rewards:4d} rewards: greedy error {error:.3f}")
                if args.dry_run and error <= 0.1:
                    break
    except KeyboardInterrupt:
        pass
    finally:
        learner.save(args.model)
    error = greedy_error(learner)
    print(f"{'learned' if error <= 0.1 else 'not learned yet'}: greedy error {error:.3f} "
          f"after {learner.stats().rewards} rewards; model in {args.model}")
    return 0 if error <= 0.1 or not args.dry_run else 1


if __name__ == "__main__":
    sys.exit(main())
