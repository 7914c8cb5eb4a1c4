"""Type stubs of the module dhgen (python/dhgen_module.cpp), installed beside it.

Every kernel method takes one state (n values) or an (N, n) array of N states and returns a
numpy array: the kernel's shape for one state, (N, ...) for N. tests/python/test_dhgen.py
checks that every public name of the module and of Arm is declared here.
"""
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
Array = npt.NDArray[np.float64]

class ModelError(ValueError):
    """A model file that is missing, unreadable or malformed; the message names file, line
    and field."""

class UnreachableTarget(RuntimeError):
    """An inverse-kinematics target the arm cannot reach."""

def bundled() -> List[str]:
    """Names of the bundled model files."""

def load(robot: str, backend: str = "generated", params: Dict[str, float] = {}) -> Arm:
    """The arm of a model file or bundled robot on the backend 'generated', 'numeric' or
    'kdl'; a plain name (no '/' or '.') is a bundled robot. ModelError for a missing or bad
    model file."""

class Arm:
    """A model's kernels on one backend, at the model's parameter values."""

    @property
    def name(self) -> str: ...
    @property
    def backend(self) -> str: ...
    @property
    def dof(self) -> int: ...
    @property
    def task_rows(self) -> int: ...
    @property
    def params(self) -> Dict[str, float]: ...
    @property
    def base_columns(self) -> List[int]: ...
    def with_params(self, **changes: float) -> Arm:
        """TypeError for a value that is not a number; ValueError for one that is not
        finite, is subnormal, exceeds 1e15 in magnitude or that the model's checks refuse."""
    def fk(self, q: ArrayLike) -> Array:
        """4x4 [[R, p], [0, 0, 0, 1]]: p is `dhgen eval --json`'s fk, R its R."""
    def J(self, q: ArrayLike) -> Array: ...
    def Jgeo(self, q: ArrayLike) -> Array: ...
    def Jdot(self, q: ArrayLike, qd: ArrayLike) -> Array: ...
    def dJ(self, q: ArrayLike) -> Array:
        """m x n^2: columns k n .. k n + n - 1 hold dJ/dq_k of the task-row Jacobian."""
    def dw(self, q: ArrayLike) -> Array:
        """n: dw/dq of w = sqrt(det(J J^T)); NaN where J is singular."""
    def M(self, q: ArrayLike) -> Array: ...
    def C(self, q: ArrayLike, qd: ArrayLike) -> Array: ...
    def g(self, q: ArrayLike) -> Array: ...
    def tau(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike) -> Array: ...
    def tau_f(self, q: ArrayLike, qd: ArrayLike) -> Array: ...
    def qdd(self, q: ArrayLike, qd: ArrayLike, tau: ArrayLike) -> Array:
        """ValueError where M(q) is singular or an input is not finite."""
    def Minv(self, q: ArrayLike) -> Array:
        """ValueError where M(q) is singular or q is not finite."""
    def dtau(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike) -> Array: ...
    def Y(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike) -> Array: ...
    def Yb(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike) -> Array: ...
    def T(self, q: ArrayLike, qd: ArrayLike) -> Array: ...
    def V(self, q: ArrayLike) -> Array: ...
    def ellipse(
        self,
        q: Optional[ArrayLike] = None,
        point: Optional[ArrayLike] = None,
        branch: str = "",
        start: Optional[ArrayLike] = None,
        rows: Sequence[str] = [],
        joints: Sequence[int] = [],
        samples: int = 0,
        sample: bool = True,
    ) -> Dict[str, Any]: ...
    def map(
        self,
        radii: Sequence[float],
        angles: Union[int, Tuple[float, float, int]],
        plane: str = "xy",
        origin: Optional[ArrayLike] = None,
        branch: str = "",
        start: Optional[ArrayLike] = None,
        rows: Sequence[str] = [],
        joints: Sequence[int] = [],
        fit_degree: int = 6,
        threads: int = 0,
    ) -> Dict[str, Any]: ...
    def ik(self, pose: ArrayLike, method: str = "", seeds: int = 64) -> Dict[str, Any]:
        """Every inverse-kinematics solution of a 4x4 end-frame pose, as `dhgen ik --json`:
        method 'closed' (the generated closed form, default where one exists) or 'numeric'
        (damped least squares from `seeds` starts); q is a (k, n) array, branches its labels."""
    def energy(
        self,
        from_: ArrayLike,
        to: Optional[ArrayLike] = None,
        path: str = "line",
        centre: Optional[ArrayLike] = None,
        angle: float = 0.0,
        amplitude: float = 0.0,
        *,
        time: float,
        profile: str = "cycloidal",
        accel_time: float = 0.0,
        samples: int = 2000,
        branch: str = "",
        q: Optional[ArrayLike] = None,
        rows: Sequence[str] = [],
        joints: Sequence[int] = [],
        power: str = "abs",
        quadrature: str = "simpson",
        normal: Optional[ArrayLike] = None,
        nullspace: str = "minimum-norm",
    ) -> Dict[str, Any]: ...
    def sweep(
        self,
        params: Dict[str, Tuple[float, float, int]],
        metric: str = "kappa_r_max",
        *,
        radii: Sequence[float],
        angles: Union[int, Tuple[float, float, int]] = 72,
        plane: str = "xy",
        origin: Optional[ArrayLike] = None,
        branch: str = "",
        start: Optional[ArrayLike] = None,
        rows: Sequence[str] = [],
        joints: Sequence[int] = [],
        threshold: float = 0.5,
        threads: int = 0,
    ) -> Dict[str, Any]: ...
    def optimise(
        self,
        from_: ArrayLike,
        to: Optional[ArrayLike],
        vary: Dict[str, Tuple[float, float]],
        path: str = "line",
        amplitude: float = 0.0,
        time: float = 1.0,
        samples: int = 400,
        objective: str = "E",
        method: str = "bobyqa",
        starts: int = 4,
        tolerance: float = 1e-6,
        branch: str = "",
        rows: Sequence[str] = [],
        joints: Sequence[int] = [],
        q: Optional[ArrayLike] = None,
        power: str = "abs",
        threads: int = 0,
    ) -> Dict[str, Any]: ...
