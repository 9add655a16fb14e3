# Type stubs of the fido package (the C++ extension fido._fido, re-exported). The keyword defaults
# are the C++ config structs' defaults; tests/python/test_stubs.py checks that they still agree.
import os
from typing import Any, Callable, Literal, Optional, Sequence, TypedDict, Union

import numpy as np
import numpy.typing as npt

from . import sim as sim

__version__: str

Vector = Union[Sequence[float], npt.ArrayLike]
Activation = Literal["sigmoid", "tanh", "relu", "linear"]
PathLike = Union[str, os.PathLike[str]]

class TrainerConfig(TypedDict, total=False):
    kind: Literal["sgd", "adadelta", "adam"]
    learning_rate: float
    momentum: float
    rho: float
    epsilon: float
    beta1: float
    beta2: float

class ModelError(Exception):
    """A model file or buffer could not be read, or save() failed."""

class LearnerStats:
    @property
    def uncertainty(self) -> float: ...
    @property
    def temperature(self) -> float: ...
    @property
    def hidden_neurons(self) -> int: ...
    @property
    def wires(self) -> int: ...
    @property
    def actions(self) -> int: ...
    @property
    def replay_size(self) -> int: ...
    @property
    def rewards(self) -> int: ...
    @property
    def architecture_changes(self) -> int: ...


class Learner:
    """The interface every Fido learner shares (not constructible itself)."""
    def choose_action(self, state: Vector) -> npt.NDArray[np.float64]: ...
    def best_action(self, state: Vector) -> npt.NDArray[np.float64]: ...
    def reward(self, reward: float, new_state: Vector) -> None: ...
    def reset(self) -> None: ...
    def stats(self) -> LearnerStats: ...

class ControlSystem(Learner):
    """Fido's control system: wire-fitted Q-learning with a neural network."""
    def __init__(
        self,
        *,
        state_dims: int,
        action_min: Vector,
        action_max: Vector,
        seed: int = 0,
        hidden_layers: Sequence[int] = [12],
        hidden_activation: Activation = "tanh",
        wires: int = 0,
        trainer: TrainerConfig = {"kind": "adam", "learning_rate": 0.01},
        smoothing: float = 0.01,
        interpolation_k: float = 0.0001,
        learning_rate: float = 1.0,
        discount: float = 0.2,
        wire_steps: int = 8,
        wire_step_size: float = 0.5,
        wire_action_step_size: float = 0.5,
        network_steps: int = 2,
        adaptive_temperature: bool = True,
        temperature_scale: float = 10.0,
        temperature_floor: float = 0.08,
        temperature_ceiling: float = 1.0,
        fixed_temperature: float = 0.15,
        random_candidates: int = 8,
        local_candidates: int = 4,
        local_spread: float = 0.15,
        experience_replay: bool = True,
        replay_capacity: int = 256,
        replay_half_life: float = 64.0,
        replay_scale: float = 0.01,
        replay_min: int = 48,
        replay_max: int = 96,
        architecture_search: bool = True,
        architecture_interval: int = 100,
        min_hidden: int = 4,
        max_hidden: int = 32,
        min_wires: int = 2,
        max_wires: int = 16,
        spsa_gain: float = 4.0,
        spsa_perturbation: float = 2.0,
        spsa_sample: int = 32,
        spsa_epochs: int = 2,
        spread_initial_wires: bool = True,
    ) -> None: ...
    def learn(self, state: Vector, action: Vector, reward: float, new_state: Vector) -> None: ...
    def adapt_architecture(self) -> bool: ...
    @property
    def uncertainty(self) -> float: ...
    @property
    def temperature(self) -> float: ...
    @property
    def config(self) -> dict[str, Any]: ...
    def save(self, path: PathLike) -> None: ...
    @staticmethod
    def load(path: PathLike) -> ControlSystem: ...
    def to_bytes(self) -> bytes: ...
    @staticmethod
    def from_bytes(data: Union[bytes, bytearray, memoryview]) -> ControlSystem: ...
    def __copy__(self) -> ControlSystem: ...
    def __deepcopy__(self, memo: dict[int, Any]) -> ControlSystem: ...

class DiscreteQLearner(Learner):
    """The baseline: discrete Q-learning with one network output per discrete action."""
    def __init__(
        self,
        *,
        state_dims: int,
        actions: Union[Sequence[Sequence[float]], npt.ArrayLike],
        seed: int = 0,
        hidden_layers: Sequence[int] = [12],
        hidden_activation: Activation = "tanh",
        trainer: TrainerConfig = {"kind": "adam", "learning_rate": 0.01},
        learning_rate: float = 0.95,
        discount: float = 0.2,
        network_steps: int = 2,
        exploration: Literal["boltzmann", "epsilon_greedy"] = "boltzmann",
        temperature: float = 0.15,
        epsilon: float = 0.1,
        experience_replay: bool = True,
        replay_capacity: int = 256,
        replays_per_reward: int = 16,
    ) -> None: ...
    @property
    def config(self) -> dict[str, Any]: ...
    def save(self, path: PathLike) -> None: ...
    @staticmethod
    def load(path: PathLike) -> DiscreteQLearner: ...
    def to_bytes(self) -> bytes: ...
    @staticmethod
    def from_bytes(data: Union[bytes, bytearray, memoryview]) -> DiscreteQLearner: ...
    def __copy__(self) -> DiscreteQLearner: ...
    def __deepcopy__(self, memo: dict[int, Any]) -> DiscreteQLearner: ...

class KernelQLearner(Learner):
    """The learner for few rewards: kernel (Gaussian-process) Q-learning over (state, action)."""
    def __init__(
        self,
        *,
        state_dims: int,
        action_min: Vector,
        action_max: Vector,
        seed: int = 0,
        memory_capacity: int = 128,
        discount: float = 0.7,
        targets_per_reward: int = 8,
        state_length_scales: Sequence[float] = [0.1, 0.2, 0.35, 0.7, 1.4],
        action_length_scales: Sequence[float] = [0.7, 1.4],
        linear_weights: Sequence[float] = [0.01, 0.1],
        noise_variances: Sequence[float] = [0.01, 0.03, 0.1],
        state_degrees: Sequence[int] = [2],
        shared_action_weights: Sequence[float] = [0.0, 0.1, 0.3, 1.0, 3.0],
        state_length_prior: float = 0.7,
        state_length_prior_width: float = 0.3,
        local_variance: float = 1.0,
        local_variance_scales: Sequence[float] = [0.1, 0.3, 1.0, 3.0],
        local_variance_prior_width: float = 1.0,
        pure_action_weight: float = 0.1,
        action_length_hold_points: int = 32,
        search_points: int = 32,
        exploration: float = 1.5,
        change_window: int = 4,
        change_threshold: float = 3.0,
    ) -> None: ...
    def learn(self, state: Vector, action: Vector, reward: float, new_state: Vector) -> None: ...
    def learn_credited(
        self, group: Sequence[tuple[Vector, Vector, Vector, float]], reward: float, reward_noise: float = 0.2
    ) -> None: ...
    @property
    def uncertainty(self) -> float: ...
    @property
    def config(self) -> dict[str, Any]: ...
    def save(self, path: PathLike) -> None: ...
    @staticmethod
    def load(path: PathLike) -> KernelQLearner: ...
    def to_bytes(self) -> bytes: ...
    @staticmethod
    def from_bytes(data: Union[bytes, bytearray, memoryview]) -> KernelQLearner: ...
    def __copy__(self) -> KernelQLearner: ...
    def __deepcopy__(self, memo: dict[int, Any]) -> KernelQLearner: ...

AnyLearner = Union[ControlSystem, DiscreteQLearner, KernelQLearner]

CreditRule = Literal["full", "relative", "scaled", "most_likely", "responsible", "responsibility", "mixture"]

class DelayedCredit:
    """Credit for late rewards: a reward at time t reaches the transitions in force during
    [t - window_max, t - window_min] seconds (include/fido/delayed_credit.h)."""
    def __init__(
        self,
        *,
        window_min: float = 0.2,
        window_max: float = 1.0,
        capacity: int = 512,
        rule: CreditRule = "relative",
    ) -> None: ...
    def record(self, time: float, state: Vector, action: Vector, next_state: Vector) -> None: ...
    def reward(
        self,
        time: float,
        reward: float,
        learner: Union[ControlSystem, KernelQLearner, Callable[[npt.NDArray[np.float64], npt.NDArray[np.float64], float, npt.NDArray[np.float64]], Any]],
    ) -> int: ...
    def last_credited_times(self) -> list[float]: ...
    def last_credited_weights(self) -> list[float]: ...
    def size(self) -> int: ...
    def clear(self) -> None: ...
    @property
    def config(self) -> dict[str, Any]: ...

def action_grid(action_min: Vector, action_max: Vector, levels: int) -> npt.NDArray[np.float64]: ...
def default_credit_rule(learner: Learner) -> str: ...
def live_training_config(rule: Optional[CreditRule] = None) -> dict[str, Any]: ...
def load_learner(path: PathLike) -> AnyLearner: ...
def learner_from_bytes(data: Union[bytes, bytearray, memoryview]) -> AnyLearner: ...
