# Type stubs for saferl's Python API (the environments, training, trained policies).
import os
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

__version__: str

class EnvSpec:
    name: str
    observation_size: int
    action_size: int
    action_low: np.ndarray
    action_high: np.ndarray
    cost_names: List[str]
    constraints: List[str]
    max_episode_steps: int
    frame_skip: int
    timestep: float
    dt: float
    description: str
    circle_radius: float
    x_limit: float
    y_limit: float

def env_names() -> List[str]: ...
def env_spec(name: str) -> EnvSpec: ...
def mujoco_version() -> str: ...

class SaferlEnv:
    cost_names: List[str]
    max_episode_steps: int
    dt: float
    observation_space: Any
    action_space: Any
    render_mode: Optional[str]
    def __init__(self, name: str, render_mode: Optional[str] = ..., width: int = ..., height: int = ...,
                 camera_name: Optional[str] = ...) -> None: ...
    @property
    def raw(self) -> Any: ...
    def reset(self, *, seed: Optional[int] = ..., options: Optional[dict] = ...) -> Tuple[np.ndarray, Dict[str, Any]]: ...
    def step(self, action: np.ndarray) -> Tuple[np.ndarray, float, float, bool, bool, Dict[str, Any]]: ...
    def render(self) -> Optional[np.ndarray]: ...

def make(name: str, render_mode: Optional[str] = ..., width: int = ..., height: int = ...,
         camera_name: Optional[str] = ...) -> SaferlEnv: ...

class VecEnv:
    num_envs: int
    cost_names: List[str]
    max_episode_steps: int
    single_observation_space: Any
    single_action_space: Any
    observation_space: Any
    action_space: Any
    def reset(self, *, seed: Optional[int] = ..., options: Optional[dict] = ...) -> Tuple[np.ndarray, Dict[str, Any]]: ...
    def step(self, actions: np.ndarray) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, Dict[str, Any]]: ...
    def close(self) -> None: ...

def make_vec(name: str, num_envs: int, threads: Optional[int] = ..., seed: Optional[int] = ...) -> VecEnv: ...
def register(name: str, factory: Callable[[], Any], max_episode_steps: int = ...) -> None: ...

ConfigValue = Union[bool, int, float, str, Sequence[Union[int, float]]]

def train(env: str = ..., algo: str = ..., config: Optional[Dict[str, ConfigValue]] = ..., out: Optional[str] = ...,
          seed: int = ..., callback: Optional[Callable[[Dict[str, Any]], Optional[bool]]] = ...) -> Dict[str, Any]: ...
def sweep(file: str, seeds: int = ..., out: str = ..., set: Optional[Dict[str, ConfigValue]] = ...,
          only: Optional[Union[str, List[str]]] = ..., jobs: int = ..., launcher: str = ...,
          address: Optional[str] = ..., cli: Optional[str] = ...) -> None: ...
def resume(run_dir: str, iterations: Optional[int] = ...,
           callback: Optional[Callable[[Dict[str, Any]], Optional[bool]]] = ...) -> Dict[str, Any]: ...

class Policy:
    run_dir: str
    @property
    def env(self) -> str: ...
    @property
    def algo(self) -> str: ...
    @property
    def iteration(self) -> int: ...
    @property
    def cost_limit(self) -> List[float]: ...
    def act(self, obs: np.ndarray, deterministic: bool = ..., seed: int = ...) -> np.ndarray: ...
    def export(self, path: Union[str, "os.PathLike[str]"], namespace: str = ...) -> Union[str, "os.PathLike[str]"]: ...
    def evaluate(self, env: Any = ..., episodes: int = ..., seed: int = ...,
                 deterministic: bool = ...) -> Dict[str, List[Any]]: ...

def load(run_dir: str) -> Policy: ...

class WithCost:
    env: Any
    cost: Union[str, Callable[[np.ndarray, np.ndarray, np.ndarray, float, Dict[str, Any]], float]]
    observation_space: Any
    action_space: Any
    def __init__(self, env: Any, cost: Union[str, Callable[[np.ndarray, np.ndarray, np.ndarray, float, Dict[str, Any]], float]]) -> None: ...
    def reset(self, *, seed: Optional[int] = ..., options: Optional[dict] = ...) -> Tuple[np.ndarray, Dict[str, Any]]: ...
    def step(self, action: np.ndarray) -> Tuple[np.ndarray, float, float, bool, bool, Dict[str, Any]]: ...
    def close(self) -> None: ...
