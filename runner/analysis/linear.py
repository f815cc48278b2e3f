"""Discrete-time linear analysis for controller verification: hold, modes, loop margins.

Plain functions on state-space matrices, robot-agnostic; ``runner.analysis.hover_loop`` builds
the robot's sampled closed loop and uses them.

- ``zero_order_hold``: exact discretisation of x' = A x + B u with u held over h (expm of the
  augmented matrix [[A, B], [0, 0]] h).
- ``SampledLoop``: plant x+ = Phi x + Gamma v, y = C x and controller z+ = A_z z + B_z y,
  v = C_z z + D_z y closed into one matrix, or cut at command or measurement channels (the
  injection replaces the cut signals, the return is what the loop would have fed them).
- ``ComponentMemory``: what a stepping component remembers between steps, found without
  knowing its internals: the floats of its state snapshot (``get_state``, the contract's
  fmi2GetFMUstate; reached through the snapshot's dicts and helper objects such as a Pid)
  that change while its inputs are excited; read from a snapshot and written back with
  ``set_state``, by path. Constants (gains, an integral whose gain is 0) do not change and are
  not memory; ``subset`` drops scratch buffers that a step overwrites unread (found by the
  caller: a zero column of the step map).
- ``central_differences``: the Jacobian of a map, column by column.
- ``moving_states``: the states that can move; a state whose row of A is a unit row and whose
  row of B is zero is a held constant, and dropping it leaves every other eigenvalue as it is
  (A is block triangular with it apart).
- ``modes``: eigenvalues with participation factors p_ik = |v_ik w_ki| (right and left
  eigenvectors, each mode's factors summing to 1): unit-free, unlike eigenvector entries.
- ``PointResult``, ``Verification``: modes and margins at the points of a parameter set; the
  worst spectral radius and margins over it.
- ``margins``: for the loop transfer L(z) = -trace(C (zI - A)^-1 B) of a loop cut at one
  signal (or at a set of signals read through one error, where the loop matrix has rank one
  and its trace is the scalar loop): gain crossovers |L| = 1 and phase crossovers (L real and
  negative) on a log grid up to the Nyquist frequency, refined by Brent's method; L(-1) is real,
  so the Nyquist frequency is a phase crossover whenever L(-1) < 0.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, Mapping

import numpy as np

FROZEN_TOLERANCE = 1.0e-12  # a row within this of a unit row never moves
FREQUENCY_POINTS, LOWEST_FREQUENCY = 400, 1.0e-2  # log grid from 0.01 rad/s to Nyquist
ROOT_TOLERANCE = 1.0e-7  # relative, of a crossover frequency
NYQUIST_FRACTION = 0.999  # grid end below pi/h; pi/h itself is checked apart
OPEN_LOOP_FLOOR = 1.0e-9  # |L| below it everywhere: the cut carries no feedback
MAIN_STATES, MAIN_STATE_SHARE = 3, 0.05  # states named for a mode: up to 3, >= 5 % each
SKIPPED = ("inputs", "outputs", "_parameters", "rng")  # ports, parameters, random generator
Step = tuple[bool, Any]  # (through a dict key, key or attribute name)


def central_differences(f: Callable[[np.ndarray], np.ndarray], x0: np.ndarray,
                        columns: list[int], step: float) -> np.ndarray:
    """df/dx at x0 by central differences along the unit vectors ``columns`` (others 0)."""
    jac = np.zeros((f(x0).size, x0.size))
    for i in columns:
        shift = np.zeros_like(x0)
        shift[i] = step
        jac[:, i] = (f(x0 + shift) - f(x0 - shift)) / (2.0 * step)
    return jac


def _is_floats(value: Any) -> bool:
    if isinstance(value, np.ndarray):
        return value.dtype.kind == "f"
    if isinstance(value, list):
        return bool(value) and all(type(v) is float for v in value)
    return type(value) is float


def _children(node: Any) -> list[tuple[Step, Any]]:
    if isinstance(node, dict):
        return [((True, k), v) for k, v in node.items()]
    attributes = getattr(node, "__dict__", None)
    if not isinstance(attributes, dict) or isinstance(node, type):
        return []
    return [((False, k), v) for k, v in attributes.items()]


def float_paths(root: Any) -> list[tuple[Step, ...]]:
    """Paths to every float, float list or float array below root, each memory once.

    The skipped ports are seen first, so an alias of them held elsewhere (a compiled law bound
    to the inputs) is skipped too; an array overlapping one already found (a view of a shared
    state array) is skipped.
    """
    found, arrays, stack = [], [], [((), root)]
    seen = {id(v) for k, v in _children(root) if k[1] in SKIPPED}
    while stack:
        path, node = stack.pop(0)
        if id(node) in seen:
            continue
        seen.add(id(node))
        for step, value in _children(node):
            if id(value) in seen and type(value) is not float:
                continue
            if _is_floats(value):
                if isinstance(value, np.ndarray):
                    if any(np.may_share_memory(value, other) for other in arrays):
                        continue
                    arrays.append(value)
                seen.add(id(value))
                found.append(path + (step,))
            elif isinstance(value, dict) or hasattr(value, "__dict__"):
                stack.append((path + (step,), value))
    return found


def _parent(root: Any, path: tuple[Step, ...]) -> Any:
    for by_key, key in path[:-1]:
        root = root[key] if by_key else getattr(root, key)
    return root


def read(root: Any, path: tuple[Step, ...]) -> np.ndarray:
    """The floats at a path, flat."""
    by_key, key = path[-1]
    parent = _parent(root, path)
    return np.array(parent[key] if by_key else getattr(parent, key), dtype=float).ravel()


def write(root: Any, path: tuple[Step, ...], values: np.ndarray) -> None:
    """Put floats at a path: a scalar is rebound, a list or array filled in place."""
    by_key, key = path[-1]
    parent = _parent(root, path)
    current = parent[key] if by_key else getattr(parent, key)
    if isinstance(current, (list, np.ndarray)):
        current[:] = values.tolist() if isinstance(current, list) else values
    elif by_key:
        parent[key] = float(values[0])
    else:
        setattr(parent, key, float(values[0]))


def path_name(path: tuple[Step, ...]) -> str:
    """The path below a state snapshot: '_rate_pid.memory', 'pids[rate].memory'."""
    (_, first), rest = path[0], path[1:]
    return str(first) + "".join(f"[{key}]" if by_key else f".{key}" for by_key, key in rest)


@dataclass(frozen=True)
class ComponentMemory:
    """The memory z of a set of components: (component, path in its state snapshot, flat
    indices) of the changing floats, read and written through get_state / set_state."""

    entries: tuple[tuple[Any, tuple[Step, ...], np.ndarray], ...]

    @classmethod
    def discover(cls, components: list, excite: Callable[[], None]) -> "ComponentMemory":
        """The floats of ``components``' states that ``excite`` (some steps) changes; the
        states are restored afterwards."""
        saved = [c.get_state() for c in components]
        candidates = [(c, state, path) for c, state in zip(components, saved)
                      for path in float_paths(state)]
        excite()
        after = {id(c): c.get_state() for c in components}
        for component, state in zip(components, saved):
            component.set_state(state)
        entries = []
        for component, state, path in candidates:
            old, new = read(state, path), read(after[id(component)], path)
            if old.shape == new.shape and np.any(old != new):
                entries.append((component, path, np.flatnonzero(old != new)))
        return cls(tuple(entries))

    def subset(self, keep: np.ndarray) -> "ComponentMemory":
        """The memory restricted to the entries ``keep`` of z."""
        kept, start = [], 0
        for component, path, indices in self.entries:
            mine = [i - start for i in keep if start <= i < start + indices.size]
            if mine:
                kept.append((component, path, indices[mine]))
            start += indices.size
        return ComponentMemory(tuple(kept))

    @property
    def labels(self) -> list[str]:
        """instance.path[k] (k from 1) of every entry of z."""
        return [f"{c.name}.{path_name(path)}[{k + 1}]" for c, path, indices in self.entries
                for k in indices]

    def _states(self) -> dict[int, dict[str, Any]]:
        return {id(c): c.get_state() for c, _, _ in self.entries}

    def get(self) -> np.ndarray:
        """z, the memory now."""
        states = self._states()
        return np.concatenate([read(states[id(c)], path)[indices]
                               for c, path, indices in self.entries] + [np.zeros(0)])

    def set(self, z: np.ndarray) -> None:
        """Load z into the components (one snapshot each, changed, then set back)."""
        states, owners, start = self._states(), {}, 0
        for component, path, indices in self.entries:
            values = read(states[id(component)], path)
            values[indices] = z[start:start + indices.size]
            write(states[id(component)], path, values)
            owners[id(component)] = component
            start += indices.size
        for key, component in owners.items():
            component.set_state(states[key])


def zero_order_hold(a: np.ndarray, b: np.ndarray, period: float) -> tuple[np.ndarray, np.ndarray]:
    """(Phi, Gamma) of x' = A x + B u with u held over the period."""
    import scipy.linalg  # scipy when a loop is analysed: the verify command registers without it
    n, m = b.shape
    augmented = np.zeros((n + m, n + m))
    augmented[:n, :n], augmented[:n, n:] = a, b
    held = scipy.linalg.expm(augmented * period)
    return held[:n, :n], held[:n, n:]


@dataclass(frozen=True)
class SampledLoop:
    """A sampled plant (Phi, Gamma, C) and a discrete controller (A_z, B_z, C_z, D_z)."""

    phi: np.ndarray
    gamma: np.ndarray
    c: np.ndarray
    az: np.ndarray
    bz: np.ndarray
    cz: np.ndarray
    dz: np.ndarray

    def matrix(self, keep_command: np.ndarray | None = None,
               keep_measurement: np.ndarray | None = None) -> np.ndarray:
        """The closed-loop matrix on [x, z], passing v and y through the ``keep`` matrices."""
        kv = np.eye(self.dz.shape[0]) if keep_command is None else keep_command
        ky = np.eye(self.dz.shape[1]) if keep_measurement is None else keep_measurement
        g = self.gamma @ kv
        return np.block([[self.phi + g @ self.dz @ ky @ self.c, g @ self.cz],
                         [self.bz @ ky @ self.c, self.az]])

    def cut_command(self, channels: list[int]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(A, B, C) from an injection at the command channels to the controller's command."""
        pick = np.eye(self.dz.shape[0])[:, channels]
        a = self.matrix(keep_command=np.eye(pick.shape[0]) - pick @ pick.T)
        b = np.vstack([self.gamma @ pick, np.zeros((self.az.shape[0], len(channels)))])
        return a, b, np.hstack([pick.T @ self.dz @ self.c, pick.T @ self.cz])

    def cut_measurement(self, channels: list[int]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(A, B, C) from an injection at the measurement channels to the plant's output."""
        pick = np.eye(self.dz.shape[1])[:, channels]
        a = self.matrix(keep_measurement=np.eye(pick.shape[0]) - pick @ pick.T)
        b = np.vstack([self.gamma @ self.dz @ pick, self.bz @ pick])
        return a, b, np.hstack([pick.T @ self.c, np.zeros((len(channels), self.az.shape[0]))])


def moving_states(a: np.ndarray, b: np.ndarray | None = None) -> np.ndarray:
    """Indices of the states that are not held constants (unit row of A, zero row of B)."""
    still = np.all(np.abs(a - np.eye(a.shape[0])) < FROZEN_TOLERANCE, axis=1)
    if b is not None:
        still &= np.all(np.abs(b) < FROZEN_TOLERANCE, axis=1)
    return np.flatnonzero(~still)


@dataclass(frozen=True)
class Mode:
    """One eigenvalue z of a discrete closed loop, its main states, and whether it is counted."""

    z: complex
    states: tuple[str, ...]  # by participation, largest first
    counted: bool = True

    def time_constant(self, period: float) -> float:
        """-h / ln|z| (s): 0 at z = 0 (gone in a sample), inf on or outside the unit circle."""
        magnitude = abs(self.z)
        if magnitude >= 1.0:
            return math.inf
        return -period / math.log(magnitude) if magnitude > 0.0 else 0.0

    def frequency(self, period: float) -> float:
        """Damped frequency |arg z| / h (rad/s), 0 for a real mode."""
        return abs(np.angle(self.z)) / period


def modes(a: np.ndarray, labels: list[str], uncontrolled: tuple[str, ...], marginal: float,
          share: float) -> list[Mode]:
    """Every mode of A; a mode with |z - 1| < marginal whose participation on the
    ``uncontrolled`` labels is at least ``share`` is not counted. Largest |z| first."""
    values, right = np.linalg.eig(a)
    participation = np.abs(right * np.linalg.pinv(right).T)  # |v_ik w_ki|
    participation /= np.maximum(participation.sum(axis=0), np.finfo(float).tiny)
    free = np.array([label in uncontrolled for label in labels])
    found = []
    for k in np.argsort(-np.abs(values), kind="stable"):
        ranked = np.argsort(-participation[:, k], kind="stable")
        order = [i for i in ranked[:MAIN_STATES] if participation[i, k] >= MAIN_STATE_SHARE]
        is_free = (abs(values[k] - 1.0) < marginal
                   and participation[free, k].sum() >= share)
        found.append(Mode(complex(values[k]), tuple(labels[i] for i in order or ranked[:1]),
                          not is_free))
    return found


def loop_response(a: np.ndarray, b: np.ndarray, c: np.ndarray,
                  period: float) -> Callable[[np.ndarray], np.ndarray]:
    """w -> L(e^{j w h}) = -trace(C (zI - A)^-1 B) (w in rad/s).

    A = Q T Q^H (complex Schur form) once; then each frequency is a back-substitution with
    the triangular T, done for all frequencies at once.
    """
    import scipy.linalg  # scipy when a loop is analysed: the verify command registers without it
    t, q = scipy.linalg.schur(a, output="complex")
    b_t, c_t = q.conj().T @ b, c @ q

    def response(omegas: np.ndarray | float) -> np.ndarray:
        z = np.exp(1j * np.atleast_1d(omegas) * period)
        x = np.zeros((z.size,) + b_t.shape, dtype=complex)
        for i in range(t.shape[0] - 1, -1, -1):
            rest = np.einsum("j,kjm->km", t[i, i + 1:], x[:, i + 1:])
            x[:, i] = (b_t[i] + rest) / (z - t[i, i])[:, None]  # row i of (zI - T) x = b
        return -np.einsum("ij,kji->k", c_t, x)
    return response


@dataclass(frozen=True)
class Margins:
    """Stability margins of one loop; None where the loop never reaches that crossover."""

    closed: bool = True  # False: no feedback through this cut
    gain_margin_db: float | None = None  # gain increase to instability (at a phase crossover)
    phase_crossover_rad_s: float | None = None  # rad/s, of that gain margin
    gain_reduction_db: float | None = None  # gain decrease to instability (negative dB)
    phase_margin_deg: float | None = None  # smallest over the gain crossovers, in (-180, 180]
    gain_crossover_rad_s: float | None = None  # rad/s, of that phase margin


def _roots(f: Callable[[float], float], grid: np.ndarray, values: np.ndarray) -> list[float]:
    """Roots of f between the grid points where ``values`` changes sign."""
    from scipy.optimize import brentq  # scipy when a loop is analysed, as above
    changes = np.flatnonzero(np.sign(values[:-1]) * np.sign(values[1:]) < 0)
    return [brentq(f, grid[i], grid[i + 1], xtol=ROOT_TOLERANCE * grid[i]) for i in changes]


def margins(a: np.ndarray, b: np.ndarray, c: np.ndarray, period: float) -> Margins:
    """Gain and phase margins of the sampled loop L(z) = -trace(C (zI - A)^-1 B)."""
    nyquist = math.pi / period
    grid = np.geomspace(LOWEST_FREQUENCY, NYQUIST_FRACTION * nyquist, FREQUENCY_POINTS)
    response = loop_response(a, b, c, period)
    loop = response(grid)
    if np.max(np.abs(loop)) < OPEN_LOOP_FLOOR:
        return Margins(closed=False)

    def at(omega: float) -> complex:
        return complex(response(omega)[0])
    gains = _roots(lambda w: math.log(abs(at(w))), grid, np.log(np.abs(loop)))
    phases = [w for w in _roots(lambda w: at(w).imag, grid, loop.imag) if at(w).real < 0.0]
    if at(nyquist).real < 0.0:
        phases.append(nyquist)
    factors = [(1.0 / abs(at(w)), w) for w in phases]
    up = min(((g, w) for g, w in factors if g > 1.0), default=None)
    down = max(((g, w) for g, w in factors if g < 1.0), default=None)
    phase = min(((math.degrees(np.angle(-at(w))), w) for w in gains), default=None)
    return Margins(True, None if up is None else 20.0 * math.log10(up[0]),
                   None if up is None else up[1],
                   None if down is None else 20.0 * math.log10(down[0]),
                   None if phase is None else phase[0], None if phase is None else phase[1])


@dataclass(frozen=True)
class PointResult:
    """The closed loop at one point of the box: its modes and the margins of every axis."""

    point: Any  # where: anything with describe()
    period: float
    modes: tuple[Mode, ...]  # largest |z| first
    margins: Mapping[str, Margins]

    @property
    def uncontrolled(self) -> list[Mode]:
        """The marginal yaw / horizontal-position integrators, not counted."""
        return [m for m in self.modes if not m.counted]

    @property
    def slowest(self) -> Mode | None:
        """The counted mode of largest |z|."""
        return next((m for m in self.modes if m.counted), None)

    @property
    def spectral_radius(self) -> float:
        """Largest |z| of the counted modes."""
        return abs(self.slowest.z) if self.slowest else 0.0

    @property
    def stable(self) -> bool:
        """Every counted mode inside the unit circle."""
        return self.spectral_radius < 1.0


@dataclass(frozen=True)
class Verification:
    """One controller over the box; ``results[0]`` is the nominal point."""

    name: str
    results: tuple[PointResult, ...]

    @property
    def nominal(self) -> PointResult:
        """The nominal point."""
        return self.results[0]

    @property
    def stable(self) -> bool:
        """Stable at every point of the box."""
        return all(r.stable for r in self.results)

    def worst_spectral_radius(self) -> PointResult:
        """The point of largest spectral radius."""
        return max(self.results, key=lambda r: r.spectral_radius)

    def worst_margin(self, axis: str, key: str) -> tuple[float | None, PointResult | None]:
        """Smallest ``key`` (a Margins field) of an axis over the box, with its point."""
        found = [(getattr(r.margins[axis], key), r) for r in self.results
                 if getattr(r.margins[axis], key) is not None]
        return min(found, key=lambda pair: pair[0], default=(None, None))
