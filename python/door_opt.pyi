"""door_opt: where a mobile robot should park, and how its two-link arm
should move the door, so that the squared joint torque is least.

The `door` crate's generated evaluators over numpy arrays, and its
optimiser and grid search with the CLI's checks, messages and JSON.
"""

import os
from typing import Any, Dict, List, Literal, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
#: States per call of the batched kernels.
LANES: int

ArrayLike = npt.ArrayLike
FloatArray = npt.NDArray[np.float64]
Base = Sequence[float]
Evaluator = Literal["generated", "generic", "handwritten"]
Spline = Literal["quintic", "cubic"]
Status = Literal["ok", "unreachable", "out_of_range", "singular", "infeasible", "unresolved", "failed"]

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
        """A params file, checked as `door-opt --params PATH` does (ValueError names the field)."""
    @staticmethod
    def from_dict(params: Dict[str, Any], evaluator: Evaluator = "generated") -> "Model":
        """A mapping shaped like a params file (as `Model.params` returns), checked like a file."""

    @property
    def evaluator(self) -> Literal["folded", "generic", "handwritten"]:
        """Which dynamics run."""
    @property
    def evaluator_name(self) -> str:
        """The evaluator's name as the CLI reports it, e.g. "generated::paper (folded)"."""
    @property
    def origin(self) -> str:
        """Where the parameters came from."""
    @property
    def params(self) -> Dict[str, Any]:
        """The parameters as a nested dict shaped like the params file."""

    def torque_force(
        self, phi: ArrayLike, phi_d: ArrayLike, phi_dd: ArrayLike, base: Base
    ) -> Tuple[FloatArray, FloatArray]:
        """τ [N m] and F [N], each of shape S + (2,), at door states that broadcast to shape S.

        Batched generated kernel, without the GIL, parallel for large arrays;
        NaN where the base cannot hold the knob.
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
        fmax: Optional[float] = None,
        tau_max: Optional[Sequence[float]] = None,
        heading: Union[float, Literal["any"], None] = None,
        starts: Optional[int] = None,
        door_stop: bool = True,
        samples: int = 201,
    ) -> "OptimizeResult":
        """The optimal door motion at one base, as `door-opt optimize`."""
    def grid(
        self,
        x: Sequence[float] = (-1.0, 0.0),
        y: Sequence[float] = (-1.0, 0.0),
        step: float = 0.05,
        refine: bool = False,
        *,
        spline: Spline = "quintic",
        fmax: Optional[float] = None,
        tau_max: Optional[Sequence[float]] = None,
        heading: Union[float, Literal["any"], None] = None,
        starts: Optional[int] = None,
        door_stop: bool = True,
        yes: bool = False,
    ) -> "GridResult":
        """The base-location grid search, as `door-opt grid` (`refine=True` as `--refine`)."""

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
    """A solved grid; cost and status are (ny, nx), row j at y[j]; `to_dict()` is `door-opt grid --json`'s object."""

    @property
    def x(self) -> FloatArray: ...
    @property
    def y(self) -> FloatArray: ...
    @property
    def cost(self) -> FloatArray: ...
    @property
    def status(self) -> npt.NDArray[np.str_]: ...
    @property
    def best(self) -> Optional[Dict[str, float]]: ...
    @property
    def refined(self) -> Optional[Dict[str, Any]]: ...
    @property
    def counts(self) -> Dict[str, int]: ...
    elapsed_s: float
    def to_dict(self) -> Dict[str, Any]: ...
