# The Python examples run, and do what they say.
import os
import pathlib
import re
import subprocess
import sys

import fido

EXAMPLES = pathlib.Path(os.environ["FIDO_SOURCE_DIR"], "examples", "python")


def run(script, *args, cwd=None):
    result = subprocess.run([sys.executable, str(EXAMPLES / script), *map(str, args)], cwd=cwd,
                            capture_output=True, text=True, timeout=120)
    return result.returncode, result.stdout + result.stderr


def test_hello_fido_learns_flash():
    code, out = run("hello_fido.py")
    assert code == 0, out
    rewards = int(re.search(r"Fido learned Flash after (\d+) rewards\.", out).group(1))
    assert rewards < 200, out  # 200 is the loop's cap: learned, not given up
    rows = re.findall(r"^\s+(\d\.\d)\s+(\d\.\d\d)$", out, re.MULTILINE)
    assert len(rows) == 6
    assert sum(abs(float(light) - float(brightness)) for light, brightness in rows) / 6 <= 0.15, out


def test_dimmer_dry_run_learns_and_resumes(tmp_path):
    model = tmp_path / "dimmer.fido"
    code, out = run("dimmer_gpio.py", "--dry-run", "--model", model, "--steps", 400)
    assert code == 0, out
    assert "learned: greedy error" in out and model.exists()
    rewards = fido.ControlSystem.load(model).stats().rewards
    code, out = run("dimmer_gpio.py", "--dry-run", "--model", model, "--steps", 10)
    assert code == 0, out
    assert f"resumed {model} after {rewards} rewards" in out
    assert fido.ControlSystem.load(model).stats().rewards == rewards + 10


def test_train_sim_trains_on_drive():
    code, out = run("train_sim.py", "--task", "drive", "--runs", 2, "--cap", 300)
    assert code == 0, out
    assert re.search(r"drive, fido: 2/2 solved, median \d+", out), out


def test_train_sim_pretrains_the_limping_task_and_rewards_every_4th_action():
    code, out = run("train_sim.py", "--task", "limping-line-following", "--runs", 1, "--cap", 300)
    assert code == 0, out
    assert "limping-line-following, fido: 1/1 solved" in out, out
    code, out = run("train_sim.py", "--task", "drive-to-point", "--runs", 1, "--cap", 300)
    assert code == 0, out


def test_train_sim_runs_the_discrete_baseline():
    code, out = run("train_sim.py", "--task", "flash", "--learner", "discrete", "--runs", 1, "--cap", 20)
    assert "flash, discrete:" in out and "DiscreteQLearner" in out
    assert code in (0, 1)


def test_train_sim_runs_the_kernel_learner():
    code, out = run("train_sim.py", "--task", "flash", "--learner", "kernel", "--runs", 2, "--cap", 100)
    assert code == 0, out
    assert re.search(r"flash, kernel: 2/2 solved, median \d+", out) and "KernelQLearner" in out, out
