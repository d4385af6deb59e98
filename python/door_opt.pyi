"""door_opt: where a mobile robot should park, and how its two-link arm
should move the door, so that the squared joint torque is least.

The `door` crate's generated evaluators over numpy arrays, and its
optimiser, grid search and sweeps with the CLI's checks, messages and JSON;
grids and sweeps also split into row shards (`Model.plan`) to solve on other
processes or machines and merge bit for bit.

Numbers may be Python or numpy numbers; pairs (a base, `tau_max`, a grid
axis) tuples, lists or arrays of two numbers. A bare number where a pair is
needed raises ValueError: no pair has an obvious meaning for one number.
Long calls take `progress` (None, True for a line on stderr, or a callable
`progress(done, total)` counting solves) and stop on Ctrl-C with
KeyboardInterrupt.
"""

import os
from typing import Any, Callable, Dict, Iterable, List, Literal, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
#: States per call of the batched kernels.
LANES: int

ArrayLike = npt.ArrayLike
FloatArray = npt.NDArray[np.float64]
Number = Union[float, int, np.floating, np.integer]
Pair = Union[Sequence[Number], npt.NDArray[Any]]
Base = Pair
Progress = Union[None, bool, Callable[[int, int], Any]]
Robust = Literal["worst", "regret", "mean"]
#: Values of one varied key: numbers, one number, or "MIN:MAX:STEP".
VaryValues = Union[Sequence[Number], npt.NDArray[Any], Number, str]
Evaluator = Literal["generated", "generic", "handwritten"]
Spline = Literal["quintic", "cubic"]
Status = Literal["ok", "unreachable", "out_of_range", "collides", "singular", "infeasible", "unresolved", "failed"]

class Model:
    """A mechanism, task and evaluator, from a params file.

    `evaluator` chooses the dynamics as the CLI's `--evaluator` does:
    "generated" (a folded generated module when the parameters match one
    exactly, else the generic one), "generic" or "handwritten".
    """

    @staticmethod
    def paper(evaluator: Evaluator = "generated") -> "Model":
        """The paper's arm and door (Sec. V): params/paper.toml."""
    @staticmethod
    def light_door(evaluator: Evaluator = "generated") -> "Model":
        """The light door of Remark 5: params/light-door.toml."""
    @staticmethod
    def door_closer(evaluator: Evaluator = "generated") -> "Model":
        """The paper's door with an EN 1154 size 2 closer: params/door-closer.toml."""
    @staticmethod
    def from_toml(path: Union[str, "os.PathLike[str]"], evaluator: Evaluator = "generated") -> "Model":
        """A params file, checked as `door-opt --params PATH` does.

        OSError naming the path when it cannot be read (FileNotFoundError when
        it does not exist); ValueError naming the file and the field when it is
        not a valid params file.
        """
    @staticmethod
    def from_dict(params: Dict[str, Any], evaluator: Evaluator = "generated") -> "Model":
        """A mapping shaped like a params file (as `Model.params` returns), checked like a file."""
    def with_set(self, values: Mapping[str, Union[Number, Pair]]) -> "Model":
        """This model with "section.key" values set, as the CLI's `--set KEY=VALUE`.

        Checked like a file (ValueError names the field); the last value of a
        key wins; `origin` says what was set.
        """

    @property
    def evaluator(self) -> Literal["folded", "generic", "handwritten"]:
        """Which dynamics run."""
    @property
    def evaluator_name(self) -> str:
        """The evaluator's name as the CLI reports it, e.g. "generated::paper (folded)"."""
    @property
    def origin(self) -> str:
        """Where the parameters came from, with what `with_set` put over them."""
    @property
    def params(self) -> Dict[str, Any]:
        """The parameters as a nested dict shaped like the params file."""

    def torque_force(
        self, phi: ArrayLike, phi_d: ArrayLike, phi_dd: ArrayLike, base: Base
    ) -> Tuple[FloatArray, FloatArray]:
        """τ [N m] and F [N], each of shape S + (2,), at door states that broadcast to shape S.

        Batched generated kernel, without the GIL, parallel for large arrays.
        A NaN or infinite input raises ValueError naming the argument and the
        index; NaN out where the base cannot hold the knob (out of reach).
        """
    def torque_grad(
        self, phi: ArrayLike, phi_d: ArrayLike, phi_dd: ArrayLike, base: Base
    ) -> Tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """(tau, d_tau, F, d_F): S + (2,), S + (2, 5), S + (2,), S + (2, 5).

        d_tau[..., i, j] = ∂τ_i/∂x_j with x = (φ, φ̇, φ̈, x_b, y_b).
        """
    def mass_matrix(self, theta: ArrayLike) -> FloatArray:
        """M(θ): theta S + (2,) → S + (2, 2)."""
    def bias(self, theta: ArrayLike, theta_d: ArrayLike) -> FloatArray:
        """h(θ, θ̇) = Ṁθ̇ − ∂E_a/∂θ: S + (2,)."""
    def null_vector(self, theta: ArrayLike, phi: ArrayLike) -> FloatArray:
        """g with gᵀE = 0 at θ (S + (2,)) and φ (S): S + (3,)."""
    def reach(self, base: Base) -> Dict[str, Any]:
        """{"verdict": "usable" | "unreachable" | "singular", ...}: whether the base can hold the knob's whole arc."""
    def singular_location(self) -> Optional[Tuple[float, float]]:
        """S, where the arm is stretched at both ends of the motion (Sec. V)."""

    def optimize(
        self,
        base: Base,
        *,
        spline: Spline = "quintic",
        fmax: Optional[Number] = None,
        tau_max: Optional[Pair] = None,
        heading: Union[Number, Literal["any"], None] = None,
        starts: Optional[int] = None,
        door_stop: bool = True,
        joint_speed_max: Optional[Sequence[Number]] = None,
        samples: int = 201,
    ) -> "OptimizeResult":
        """The optimal door motion at one base, as `door-opt optimize`."""
    def grid(
        self,
        x: Pair = (-1.0, 0.0),
        y: Pair = (-1.0, 0.0),
        step: Number = 0.05,
        refine: bool = False,
        *,
        spline: Spline = "quintic",
        fmax: Optional[Number] = None,
        tau_max: Optional[Pair] = None,
        heading: Union[Number, Literal["any"], None] = None,
        starts: Optional[int] = None,
        door_stop: bool = True,
        joint_speed_max: Optional[Sequence[Number]] = None,
        progress: Progress = None,
        yes: bool = False,
    ) -> "GridResult":
        """The base-location grid search, as `door-opt grid` (`refine=True` as `--refine`)."""
    def sweep(
        self,
        vary: Union[Mapping[str, VaryValues], Sequence[str]],
        x: Pair = (-1.0, 0.0),
        y: Pair = (-1.0, 0.0),
        step: Number = 0.05,
        refine: bool = False,
        *,
        robust: Optional[Robust] = None,
        scale_inertia: bool = False,
        spline: Spline = "quintic",
        fmax: Optional[Number] = None,
        tau_max: Optional[Pair] = None,
        heading: Union[Number, Literal["any"], None] = None,
        starts: Optional[int] = None,
        door_stop: bool = True,
        joint_speed_max: Optional[Sequence[Number]] = None,
        progress: Progress = None,
        yes: bool = False,
    ) -> "SweepResult":
        """A sweep over params keys on one grid, as `door-opt grid --vary KEY=VALUES ... [--robust KIND]`.

        `vary` maps "section.key" to its values in order (the last key varies
        fastest), or lists the CLI's "KEY=VALUES" strings.
        """
    def plan(
        self,
        x: Pair = (-1.0, 0.0),
        y: Pair = (-1.0, 0.0),
        step: Number = 0.05,
        refine: bool = False,
        *,
        vary: Union[Mapping[str, VaryValues], Sequence[str], None] = None,
        robust: Optional[Robust] = None,
        scale_inertia: bool = False,
        spline: Spline = "quintic",
        fmax: Optional[Number] = None,
        tau_max: Optional[Pair] = None,
        heading: Union[Number, Literal["any"], None] = None,
        starts: Optional[int] = None,
        door_stop: bool = True,
        joint_speed_max: Optional[Sequence[Number]] = None,
        yes: bool = False,
    ) -> "Plan":
        """`grid` (or, with `vary`, `sweep`) planned in row shards: see `Plan`."""

class OptimizeResult:
    """The optimal door motion at one base; `to_dict()` is `door-opt optimize --json`'s object."""

    base: Tuple[float, float]
    cost: Optional[float]
    status: Status
    reason: Optional[str]
    rest_cost: Optional[float]
    phi: Optional[List[float]]
    phi_knots: Optional[List[float]]
    iterations: Optional[int]
    peak_force: Optional[float]
    min_fmax: Optional[float]
    def history(self) -> Dict[str, FloatArray]:
        """t, phi, phi_d, phi_dd (k,); theta, tau, F (k, 2). ValueError when there is no motion."""
    def to_dict(self) -> Dict[str, Any]: ...

class GridResult:
    """A solved grid; cost and status are (ny, nx), row j at y[j]; `to_dict()` is `door-opt grid --json`'s object. Pickles."""

    @property
    def x(self) -> FloatArray: ...
    @property
    def y(self) -> FloatArray: ...
    @property
    def cost(self) -> FloatArray: ...
    @property
    def clearance(self) -> FloatArray:
        """With geometry: the least clearance over the swing [m] at each base, (ny, nx), negative where the robot collides; NaN where not checked."""
        ...
    @property
    def status(self) -> npt.NDArray[np.str_]: ...
    @property
    def best(self) -> Optional[Dict[str, float]]: ...
    @property
    def refined(self) -> Optional[Dict[str, Any]]: ...
    @property
    def counts(self) -> Dict[str, int]: ...
    @property
    def elapsed_s(self) -> float: ...
    def to_dict(self) -> Dict[str, Any]: ...

class SweepResult:
    """A solved sweep: cost and status are (scenarios, ny, nx); `to_dict()` is `door-opt grid --vary ... --points --json`'s object. Pickles."""

    @property
    def x(self) -> FloatArray: ...
    @property
    def y(self) -> FloatArray: ...
    @property
    def scenarios(self) -> List[Dict[str, float]]: ...
    @property
    def cost(self) -> FloatArray: ...
    @property
    def status(self) -> npt.NDArray[np.str_]: ...
    @property
    def best(self) -> List[Optional[Dict[str, float]]]: ...
    @property
    def refined(self) -> List[Optional[Dict[str, Any]]]: ...
    @property
    def robust(self) -> Optional[Dict[str, Any]]:
        """{"kind", "works_everywhere", "base", "nominal", "refined", "points"}, or None."""
    @property
    def score(self) -> Optional[FloatArray]:
        """The robust score at each base, (ny, nx), NaN where a base fails some scenario."""
    @property
    def elapsed_s(self) -> float: ...
    def to_dict(self) -> Dict[str, Any]: ...

RowRange = Union[Tuple[int, int], Sequence[int], range]

class Plan:
    """A grid or sweep to solve in shards of rows of the grid, anywhere, and merge bit for bit.

    Pickles as its parameters and options (no path, nothing generated). See docs/cluster.md.
    """

    @property
    def rows(self) -> int:
        """The grid's rows (ny)."""
    @property
    def columns(self) -> int:
        """Points per row (nx)."""
    @property
    def scenarios(self) -> int: ...
    def shards(self, n: int) -> List[Tuple[int, int]]:
        """`n` near-equal row ranges (start, end) covering the grid in order."""
    def solve(self, rows: RowRange, *, progress: Progress = None) -> "Shard":
        """The rows start..end of every scenario, as the whole run solves them."""
    def merge(self, shards: Iterable["Shard"]) -> Union[GridResult, SweepResult]:
        """The shards of every row (any order) as the whole run's result, bit for bit."""
    def run(self, *, progress: Progress = None) -> Union[GridResult, SweepResult]:
        """The whole run here (what `Model.grid` or `Model.sweep` returns)."""

class Shard:
    """The solved rows of one shard of a plan, as plain data. Pickles."""

    @property
    def rows(self) -> Tuple[int, int]: ...
    @property
    def elapsed_s(self) -> float: ...
