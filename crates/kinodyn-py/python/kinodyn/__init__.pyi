"""Type stubs of the kinodyn package (the native module kinodyn._kinodyn)."""

from os import PathLike
from typing import Any, Callable, Dict, Iterator, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = npt.ArrayLike
ParamValue = Union[float, str]
InputArg = Union[None, ArrayLike, Sequence[Union[float, str]], Callable[[float, np.ndarray], ArrayLike]]
# the condition g(t, x) of a terminal event: an expression string or a callable
EventArg = Union[None, str, Callable[[float, np.ndarray], float]]

class ModelError(ValueError):
    """A model file (or text) that cannot be read, with its place."""

    file: str
    line: Optional[int]
    column: Optional[int]
    kind: str
    message: str

def builtin_models() -> Dict[str, str]:
    """The built-in models: name -> one-line description."""

def steer(
    model: Model,
    start: Sequence[float],
    goal: Sequence[float],
    method: Optional[str] = None,
    v_max: float = 1.0,
    omega_max: float = 1.0,
    phi_max: Optional[float] = None,
    tolerance: float = 1e-6,
) -> dict:
    """The plan from start to goal (x, y, theta) run through the model's own
    simulation: the dict of `kinodyn steer --json` (without `plot`)."""

class Expressions:
    """One derived object: a vector or matrix of expression strings."""

    @property
    def key(self) -> str: ...
    @property
    def title(self) -> str: ...
    @property
    def shape(self) -> Union[Tuple[int], Tuple[int, int]]: ...
    def tolist(self) -> Union[List[str], List[List[str]]]: ...
    def latex(self) -> str: ...
    def to_sympy(self) -> Any:
        """The entry as a sympy.Matrix (a vector as an n x 1 column); needs SymPy
        (ImportError without it)."""
    def __len__(self) -> int: ...
    def __getitem__(self, index: Union[int, Tuple[int, int]]) -> Union[str, List[str]]: ...

class Derivation:
    """The model's objects as expressions, keyed as `kinodyn derive --json`."""

    @property
    def model(self) -> str: ...
    @property
    def kind(self) -> str: ...
    @property
    def state(self) -> List[str]: ...
    @property
    def inputs(self) -> List[str]: ...
    @property
    def parameters(self) -> List[str]: ...
    def keys(self) -> List[str]: ...
    def items(self) -> List[Tuple[str, Expressions]]: ...
    def to_dict(self) -> Dict[str, Union[List[str], List[List[str]]]]: ...
    def to_sympy(self) -> Dict[str, Any]:
        """key -> sympy.Matrix, equal to the expressions of `kinodyn derive --json`;
        needs SymPy (ImportError without it)."""
    def latex(self) -> str: ...
    def __getitem__(self, key: str) -> Expressions: ...
    def __contains__(self, key: str) -> bool: ...
    def __len__(self) -> int: ...
    def __iter__(self) -> Iterator[str]: ...

class System:
    """A model compiled as x_dot = f(x, u), evaluated at one state or N."""

    @property
    def state(self) -> List[str]: ...
    @property
    def inputs(self) -> List[str]: ...
    @property
    def form(self) -> str: ...
    def __call__(
        self, x: ArrayLike, u: Optional[ArrayLike] = None, out: Optional[np.ndarray] = None
    ) -> np.ndarray: ...
    def jacobians(self, x: ArrayLike, u: Optional[ArrayLike] = None) -> Tuple[np.ndarray, np.ndarray]:
        """(df/dx, df/du) at one state (shapes (n, n), (n, m)) or N (a leading N)."""
    def energy(self, x: ArrayLike) -> Union[None, float, np.ndarray]: ...

class Trajectory:
    """A simulated run: samples t (N,), x (N, n), u (N, m) and its status."""

    t: np.ndarray
    x: np.ndarray
    u: np.ndarray
    energy: Optional[np.ndarray]
    constraint_residual: Optional[np.ndarray]
    state: List[str]
    inputs: List[str]
    method: str
    @property
    def status(self) -> str: ...
    @property
    def success(self) -> bool: ...
    @property
    def stats(self) -> Dict[str, int]: ...
    def __len__(self) -> int: ...

class Model:
    """A model of a mechanical system."""

    @staticmethod
    def builtin(name: str, variant: Optional[str] = None, params: Optional[Mapping[str, ParamValue]] = None) -> Model: ...
    @staticmethod
    def load(path: Union[str, PathLike[str]], variant: Optional[str] = None, params: Optional[Mapping[str, ParamValue]] = None) -> Model: ...
    @staticmethod
    def from_toml(text: str, variant: Optional[str] = None, params: Optional[Mapping[str, ParamValue]] = None, origin: str = "<string>") -> Model: ...
    def with_params(self, params: Mapping[str, ParamValue]) -> Model: ...
    def with_variant(self, name: str) -> Model: ...
    @property
    def name(self) -> str: ...
    @property
    def title(self) -> str: ...
    @property
    def origin(self) -> str: ...
    @property
    def kind(self) -> str: ...
    @property
    def coordinates(self) -> List[str]: ...
    @property
    def parameters(self) -> Dict[str, float]: ...
    @property
    def inputs(self) -> List[str]: ...
    @property
    def state(self) -> List[str]: ...
    @property
    def variant(self) -> Optional[str]: ...
    @property
    def variants(self) -> Dict[str, Optional[str]]: ...
    @property
    def text(self) -> str: ...
    def derive(self, jacobians: bool = False, explicit_inverse: bool = False) -> Derivation: ...
    def eval(
        self,
        q: ArrayLike,
        qdot: Optional[ArrayLike] = None,
        v: Optional[ArrayLike] = None,
        u: Optional[ArrayLike] = None,
        qddot: Optional[ArrayLike] = None,
        jacobians: bool = False,
    ) -> Dict[str, np.ndarray]: ...
    def compile(self, form: Optional[str] = None) -> System: ...
    def simulate(
        self,
        x0: ArrayLike,
        tf: float,
        u: InputArg = None,
        method: str = "dopri5",
        rtol: Optional[float] = None,
        atol: Optional[float] = None,
        dt: Optional[float] = None,
        form: Optional[str] = None,
        max_steps: int = 10_000_000,
        max_samples: int = 10_000_000,
        holonomic_tolerance: float = 1e-9,
        segments: Optional[Sequence[Tuple[float, Sequence[Union[float, str]]]]] = None,
        table: Optional[Tuple[ArrayLike, ArrayLike]] = None,
        hold: bool = False,
        t0: float = 0.0,
        events: EventArg = None,
        event_direction: str = "either",
    ) -> Trajectory: ...
    def simulate_batch(
        self,
        x0: ArrayLike,
        tf: float,
        u: Union[None, ArrayLike, Sequence[Union[float, str]]] = None,
        method: str = "dopri5",
        rtol: Optional[float] = None,
        atol: Optional[float] = None,
        dt: Optional[float] = None,
        form: Optional[str] = None,
        max_steps: int = 10_000_000,
        max_samples: int = 10_000_000,
        holonomic_tolerance: float = 1e-9,
        segments: Optional[Sequence[Tuple[float, Sequence[Union[float, str]]]]] = None,
        table: Optional[Tuple[ArrayLike, ArrayLike]] = None,
        hold: bool = False,
        threads: Optional[int] = None,
        params: Optional[Mapping[str, Union[float, ArrayLike]]] = None,
        final_only: bool = False,
        t0: float = 0.0,
        events: Optional[str] = None,
        event_direction: str = "either",
    ) -> Union[List[Trajectory], np.ndarray]: ...
    def analyze(self, at: Optional[Mapping[str, ParamValue]] = None) -> dict: ...
