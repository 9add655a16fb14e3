"""fido.sim: the headless robot simulator's benchmark tasks (flash, float, drive, line, noisy-line)
and the paper's hardware tasks (docs/hardware-tasks.md).

    task = fido.sim.make_task("flash")
    task.reset(seed)
    action = learner.choose_action(task.observe())
    reward = task.step(action)
    learner.reward(reward, task.observe())
    task.solved(learner)      # the task's solved predicate on the greedy policy
"""

from ._fido import _sim

Task = _sim.Task
make_task = _sim.make_task
task_names = _sim.task_names

__all__ = ["Task", "make_task", "task_names"]
