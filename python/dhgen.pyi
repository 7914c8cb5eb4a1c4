"""Type stubs of the module dhgen (python/dhgen_module.cpp), installed beside it.

Every kernel method takes one state (n values) or an (N, n) array of N states and returns a
numpy array: the kernel's shape for one state, (N, ...) for N. tests/python/test_dhgen.py
checks that every public name of the module and of Arm is declared here; the submodule
dhgen.plot (python/dhgen/plot.py, pure Python) carries its own annotations.

Units everywhere: m, rad (prismatic joints m), s, kg, kg m^2, N m (N), W, J.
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

def loads(text: str, backend: str = "generated", params: Dict[str, float] = {}) -> Arm:
    """The arm of a model file's text (YAML), checked as the file would be (ModelError naming
    '<text>', line and field); kernels generated, compiled and cached on first use as for a
    file. The loader's warnings are Python UserWarnings."""

class View:
    """The 3D page of an arm (arm.view); a notebook shows it inline."""
    html: str  # the self-contained page
    def save(self, path: str) -> None: ...
    def _repr_html_(self) -> str: ...

class Arm:
    """A model's kernels on one backend, at the model's parameter values."""

    @staticmethod
    def from_dict(data: Dict[str, Any], backend: str = "generated",
                  params: Dict[str, float] = {}) -> Arm:
        """The arm of a model given as Python data, the model file's structure: {'name': ...,
        'gravity': [0, 0, -9.81], 'links': [{'joint': 'revolute', 'a': 0.25, 'alpha': 'pi/2',
        'd': 0, 'theta': 0, 'mass': 1, 'com': [...], 'inertia': [...]}, ...]}; m, rad, kg,
        kg m^2 unless 'units' says otherwise. ModelError naming each problem by its key path
        (links[2].a, lists counting from 1); TypeError for data no model file could hold."""
    def to_yaml(self) -> str:
        """The model file of this arm (m, rad), parameters at the values in use."""
    def frames(self, q: ArrayLike) -> Array:
        """(L, 4, 4): the homogeneous transform (base frame, m) after each of the L DH rows at
        one state q (n values)."""
    def _repr_html_(self) -> str:
        """The DH table as an HTML table (a notebook shows it)."""
    def view(self, q: Optional[ArrayLike] = None, rows: Sequence[str] = [],
             joints: Sequence[int] = []) -> View:
        """The 3D page of `dhgen view` at q (n values, rad or m; default zeros), the velocity
        ellipsoid of the position rows `rows` (default x, y, z) and `joints` (1-based)."""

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
    def ik(self, pose: Optional[ArrayLike] = None, point: Optional[ArrayLike] = None,
           method: str = "", seeds: int = 64) -> Dict[str, Any]:
        """Every inverse-kinematics solution, as `dhgen ik --json` finds them: of a 4x4
        end-frame pose (m; method 'closed', the generated closed form, by default where one
        exists, else 'numeric': damped least squares from `seeds` starts) or of a point on the
        task rows (m; numeric). q is a (k, n) array (rad or m), branches its labels; with no
        solution of the closed form, outside_workspace_m or beyond_joint_limits."""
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
        series: bool = False,
    ) -> Dict[str, Any]:
        """`dhgen energy --json` (E in J, torques in N m, power in W); series=True adds
        'series': trajectory.csv's columns as arrays of N + 1 samples (t in s, q, qd, qdd,
        tau, p per joint, P, E_cumulative, kappa_r, kappa_a_r)."""
    def sweep(
        self,
        params: Dict[str, Tuple[float, float, int]],
        metric: str = "kappa_r_max",
        *,
        radii: Sequence[float] = (),  # map metrics: (r0, rf, n), m
        angles: Union[int, Tuple[float, float, int]] = 72,
        plane: str = "xy",
        origin: Optional[ArrayLike] = None,
        branch: str = "",
        start: Optional[ArrayLike] = None,
        rows: Sequence[str] = [],
        joints: Sequence[int] = [],
        threshold: float = 0.5,
        threads: int = 0,
        motion: Dict[str, Any] = {},  # metric="energy": arm.energy's keywords (from_, to, time, ...)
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
    def compare(self, samples: int = 200, seed: int = 1,
                tolerance: float = 1e-9) -> Dict[str, Any]:
        """`dhgen compare --json`: robot, samples, backends, kernels ({name: {error (relative),
        ns (per call)}}), identities and check ({tolerance, passed, failures})."""
    def place(
        self,
        path: str = "line",
        length: float = 0.2,
        time: float = 1.0,
        samples: int = 200,
        amplitude: float = 0.0,
        arc_angle: float = 0.0,
        profile: str = "cycloidal",
        accel_time: float = 0.0,
        branch: str = "",
        start: Optional[ArrayLike] = None,
        q: Optional[ArrayLike] = None,
        rows: Sequence[str] = [],
        joints: Sequence[int] = [],
        plane: str = "",
        origin: Optional[ArrayLike] = None,
        power: str = "abs",
        quadrature: str = "simpson",
        nullspace: str = "minimum-norm",
        radii: Optional[Sequence[float]] = None,
        angles: Optional[Sequence[float]] = None,
        orientations: Optional[Sequence[float]] = None,
        chords: bool = False,
        grid: Optional[Tuple[Sequence[float], Sequence[float]]] = None,
        headings: Optional[Sequence[float]] = None,
    ) -> Dict[str, Any]:
        """`dhgen place`'s placement.json: the task (path line/arc/halfsine, chord length m,
        amplitude m, arc_angle rad, time s, profile) at polar placements (radii m, angles rad,
        orientations rad relative to radial; chords=True: the thesis's chords) or on a grid
        ((xs, ys) m, headings rad). The task rows and joints as arm.energy's (rows, 1-based
        joints, q for the others, branch or start, nullspace when redundant); with three
        task rows plane 'xy', 'xz' or 'yz' through origin (m, on the rows). Plus 'E', an
        array of each placement's energy (J; NaN where it failed), in placement order."""
    def identify(self, data: Union[ArrayLike, str]) -> Dict[str, Any]:
        """`dhgen identify --json`: base inertial parameters by least squares from an (N, 4n)
        array (q rad, qd rad/s, qdd rad/s^2, tau N m) or a CSV file's path (header
        q1..qn,qd1..qdn,qdd1..qddn,tau1..taun): base [{name, leading, estimate, sigma,
        model}], condition, residual_rms (N m)."""
    def urdf(self) -> str:
        """The model as URDF text, as `dhgen urdf` writes it."""
    def generate(self, folder: str, latex: bool = False) -> Dict[str, Any]:
        """`dhgen generate -o folder --json`: writes folder/<robot>/<robot>.hpp and .cpp (and
        .tex); robot, folder, seconds, inverse_kinematics, kernels ({name: {mul, add,
        calls}}), base_parameters."""
