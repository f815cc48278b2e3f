"""The 6-DOF rigid-body model of the robot, written once in CasADi (docs/robot.md sections 2-3).

State x (25): position p and velocity v in W, unit quaternion q = (w, x, y, z) from B to W,
body rates w in B (the rigid body's 13), then the friction bristle deflection z_j (2, in the
ground plane) of each contact point. Input u (17, the Airframe's input order): lift[3],
lift_fluctuation[3] and radial_vibration[3] of the back/left/right modules, yaw_torque, wind[3],
traction_velocity[2], traction_yaw_rate, vibration_share s (the share of the modules' vibration
the rigid body takes: 1 in the air; on the ground the crawl contact resolves it).
Parameters: ``PARAMETERS``. Equations, with R = R(q) and the module points r_i in B::

    m p'' = -m g Z_W + R sum_i F_i + D + sum_j F_j                             (Newton)
    I w' + w x (I w) = sum_i r_i x F_i + [0, 0, M_Z - c_yaw r] + contact    (Euler)
    F_i = (lift_i + s lift_fluctuation_i) e_z + s radial_vibration_i e_r,i   (module i, in B)
                       + sum_j r_j x R^T F_j                                      (Euler)
    q' = 1/2 q (x) (0, w)                                                         (kinematics)
    D = -c_D (v - wind)                                                           (linear drag)
    F_j = sat_{mu N_j}(-(sigma_0 z_j + sigma_1 z_j')) + N_j Z_W                  (contact j)
    z_j' = s_j - r_j z_j,  r_j = sigma_0 |s_j| / (mu N_j + sigma_0 |s_j| / r_max)   (LuGre bristle)
    N_j = max(0, -k h_j - c h_j') while the point's height h_j < 0, else 0         (Kelvin-Voigt)

s_j is the horizontal slip of contact point j against the traction target: the point's velocity
less the body velocity traction_velocity along X_B, Y_B plus the yaw rate traction_yaw_rate
about Z_W, projected on the ground. The friction is the LuGre model's (Canudas de Wit et al.,
IEEE TAC 1995) without its viscous term: a contact sticks elastically (z_j' = s_j: a spring
sigma_0 and damper sigma_1 against the slip) until the bristle force reaches mu N_j, then
slides with Coulomb's mu N_j (steady z_j = mu N_j s_j / (sigma_0 |s_j|)). A force below mu N
leaves no slip at all: no creep, which a regularised Coulomb law (mu N s / sqrt(s^2 + v^2))
cannot give. r_max caps the bristle's rate where mu N_j -> 0 (touch-down, lift-off; in the air
z_j follows s_j / r_max, and sat_{mu N} = 0 zeroes its force), so the explicit integrator stays
stable; sat_F scales a vector down to the length F. Later issues linearise this same model
(``linearization``).
"""
from __future__ import annotations

from functools import lru_cache
from typing import Sequence

import casadi as ca
import numpy as np

# pack is part of this model's interface: callers build its vectors as pack(PARAMETERS, ...)
from components.layout import Layout, pack, size, split  # noqa: F401
from components.models.frames import (euler_zxy, from_euler_zxy, matrix_rows, quaternion_rate,
                                      rotation)

FOOT_COUNT = 3  # left front, right front, rear
CONTACT_COUNT = 6  # the feet, then the module tips (back, left, right)
STATE: Layout = (("position", 3), ("velocity", 3), ("quaternion", 4), ("body_rates", 3),
                 ("bristles", 2 * CONTACT_COUNT))
RIGID_STATES = 13  # position, velocity, quaternion, body rates: the rigid body's own
INPUTS: Layout = (("lift", 3), ("lift_fluctuation", 3), ("radial_vibration", 3),
                  ("yaw_torque", 1), ("wind", 3),
                  ("traction_velocity", 2), ("traction_yaw_rate", 1), ("vibration_share", 1))
PARAMETERS: Layout = (("mass", 1), ("gravity", 1), ("inertia", 9), ("module_points", 9),
                      ("drag_coefficient", 1), ("yaw_damping", 1),
                      ("contact_points", 3 * CONTACT_COUNT),
                      ("contact_stiffness", 1), ("contact_damping", 1),
                      ("friction_coefficient", 1), ("bristle_stiffness", 1),
                      ("bristle_damping", 1), ("bristle_max_rate", 1))
NORM_FLOOR = 1.0e-12  # m/s or N: |v| as sqrt(|v|^2 + floor^2), smooth (differentiable) at 0
OUTPUTS: Layout = (("position", 3), ("velocity", 3), ("quaternion", 4), ("roll", 1),
                   ("pitch", 1), ("yaw", 1), ("body_rates", 3), ("acceleration", 3),
                   ("specific_force", 3), ("on_ground", 1), ("foot_normal_force", 3),
                   ("contact_force", 3))
QUATERNION = slice(6, 10)  # where the quaternion sits in the state


def rigid_state(position: Sequence[float], velocity: Sequence[float],
                quaternion: Sequence[float], body_rates: Sequence[float]) -> np.ndarray:
    """A full state with these rigid-body parts and every friction bristle relaxed."""
    return np.concatenate([position, velocity, quaternion, body_rates,
                           np.zeros(size(STATE) - RIGID_STATES)]).astype(float)




# ----- forces ----------------------------------------------------------------------------------
def _module_wrench(u: dict, prm: dict) -> tuple[ca.SX, ca.SX]:
    """Module force in B, F_i = (lift_i + s lift_fluctuation_i) e_z + s radial_vibration_i e_r,i,
    and its torque sum r_i x F_i plus M_Z (e_r,i: the arm's outward unit vector in the plane;
    s the vibration share; at s = 1 the products are exact, so the forces are the unshared ones
    to the bit)."""
    share = u["vibration_share"]
    thrust = u["lift"] + u["lift_fluctuation"] * share
    points = ca.reshape(prm["module_points"], 3, 3)  # columns: back, left, right
    forces = [ca.vertcat(u["radial_vibration"][i] * share * points[:2, i]
                         / ca.norm_2(points[:2, i]),
                         thrust[i]) for i in range(3)]
    torque = sum(ca.cross(points[:, i], forces[i]) for i in range(3))
    return sum(forces), torque + ca.vertcat(0, 0, u["yaw_torque"])


def _traction_target(R: ca.SX, lever: ca.SX, u: dict) -> ca.SX:
    """Horizontal target velocity of a contact point at world lever arm ``lever``."""
    along_body = R[:2, 0] * u["traction_velocity"][0] + R[:2, 1] * u["traction_velocity"][1]
    return along_body + u["traction_yaw_rate"] * ca.vertcat(-lever[1], lever[0])


def _length(v: ca.SX) -> ca.SX:
    return ca.sqrt(ca.sumsqr(v) + NORM_FLOOR ** 2)


def _friction(slip: ca.SX, bristle: ca.SX, normal: ca.SX, prm: dict) -> tuple[ca.SX, ca.SX]:
    """LuGre friction force of one contact (module docstring) and its bristle's rate."""
    coulomb = prm["friction_coefficient"] * normal
    bristle_rate = prm["bristle_stiffness"] * _length(slip) / (
        coulomb + prm["bristle_stiffness"] * _length(slip) / prm["bristle_max_rate"])
    deflection_rate = slip - bristle_rate * bristle  # z'
    elastic = -(prm["bristle_stiffness"] * bristle + prm["bristle_damping"] * deflection_rate)
    return elastic * coulomb / ca.fmax(_length(elastic), coulomb), deflection_rate


def _contact(x: dict, u: dict, prm: dict, R: ca.SX) -> dict[str, object]:
    """Normal forces, total contact force (W), its torque (B), 1 when any point is below z = 0,
    and the bristles' rates."""
    points = ca.reshape(prm["contact_points"], 3, CONTACT_COUNT)
    bristles = ca.reshape(x["bristles"], 2, CONTACT_COUNT)
    normals, rates, force, torque, touching = [], [], ca.SX.zeros(3), ca.SX.zeros(3), 0
    for j in range(CONTACT_COUNT):
        lever = R @ points[:, j]
        height = x["position"][2] + lever[2]
        speed = x["velocity"] + R @ ca.cross(x["body_rates"], points[:, j])
        normal = ca.if_else(height < 0, ca.fmax(0, -prm["contact_stiffness"] * height
                                                - prm["contact_damping"] * speed[2]), 0)
        friction, rate = _friction(speed[:2] - _traction_target(R, lever, u), bristles[:, j],
                                   normal, prm)
        f_j = ca.vertcat(friction, normal)
        normals.append(normal)
        rates.append(rate)
        force += f_j
        torque += ca.cross(points[:, j], R.T @ f_j)
        touching = ca.fmax(touching, ca.if_else(height < 0, 1, 0))
    return {"normals": normals, "force": force, "torque": torque, "touching": touching,
            "bristle_rates": ca.vertcat(*rates)}


def _motion(x: dict, u: dict, prm: dict) -> dict[str, ca.SX]:
    """State derivative and the contact quantities at one state."""
    R = rotation(x["quaternion"])
    inertia = ca.reshape(prm["inertia"], 3, 3).T
    module_force, module_torque = _module_wrench(u, prm)
    contact = _contact(x, u, prm, R)
    contact_force, contact_torque = contact["force"], contact["torque"]
    drag = -prm["drag_coefficient"] * (x["velocity"] - u["wind"])
    weight = ca.vertcat(0, 0, -prm["mass"] * prm["gravity"])
    acceleration = (weight + R @ module_force + drag + contact_force) / prm["mass"]  # Newton
    rates = x["body_rates"]
    yaw_drag = ca.vertcat(0, 0, -prm["yaw_damping"] * rates[2])  # modules' drag, c_D L^2
    torque = module_torque + contact_torque + yaw_drag - ca.cross(rates, inertia @ rates)  # Euler
    derivative = ca.vertcat(x["velocity"], acceleration,
                            quaternion_rate(x["quaternion"], rates), ca.solve(inertia, torque),
                            contact["bristle_rates"])
    return {"derivative": derivative, "acceleration": acceleration, "R": R,
            "normals": contact["normals"], "contact_force": contact_force,
            "touching": contact["touching"]}


def _symbols() -> tuple[ca.SX, ca.SX, ca.SX]:
    return (ca.SX.sym("x", size(STATE)), ca.SX.sym("u", size(INPUTS)),
            ca.SX.sym("p", size(PARAMETERS)))


def _parts(x: ca.SX, u: ca.SX, p: ca.SX) -> tuple[dict, dict, dict]:
    return split(x, STATE), split(u, INPUTS), split(p, PARAMETERS)


# ----- functions -------------------------------------------------------------------------------
@lru_cache(maxsize=None)
def dynamics() -> ca.Function:
    """The continuous dynamics x' = f(x, u, p)."""
    x, u, p = _symbols()
    return ca.Function("f", [x, u, p], [_motion(*_parts(x, u, p))["derivative"]],
                       ["x", "u", "p"], ["xdot"])


@lru_cache(maxsize=None)
def output_map() -> ca.Function:
    """The Airframe's outputs y(x, u, p) at one state, in the order of ``OUTPUTS``."""
    x, u, p = _symbols()
    xs, us, ps = _parts(x, u, p)
    motion = _motion(xs, us, ps)
    R, gravity = motion["R"], ca.vertcat(0, 0, ps["gravity"])
    specific_force = R.T @ (motion["acceleration"] + gravity)  # what an accelerometer measures
    euler = euler_zxy(matrix_rows(ca.vertsplit(xs["quaternion"])))
    y = ca.vertcat(xs["position"], xs["velocity"], xs["quaternion"], *euler,
                   xs["body_rates"], motion["acceleration"], specific_force, motion["touching"],
                   *motion["normals"][:FOOT_COUNT], motion["contact_force"])
    return ca.Function("y", [x, u, p], [y], ["x", "u", "p"], ["y"])


@lru_cache(maxsize=None)
def rk4_substep() -> ca.Function:
    """One classical RK4 step of length h, the quaternion renormalised after it."""
    x, u, p = _symbols()
    h = ca.SX.sym("h")
    f = dynamics()
    k1 = f(x, u, p)
    k2 = f(x + h / 2 * k1, u, p)
    k3 = f(x + h / 2 * k2, u, p)
    k4 = f(x + h * k3, u, p)
    stepped = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    q = stepped[QUATERNION]
    stepped = ca.vertcat(stepped[:QUATERNION.start], q / ca.norm_2(q), stepped[QUATERNION.stop:])
    return ca.Function("rk4", [x, u, p, h], [ca.cse(stepped)], ["x", "u", "p", "h"], ["x_next"])


@lru_cache(maxsize=None)
def rk4_step(substeps: int) -> ca.Function:
    """``substeps`` RK4 substeps over h with u held, then the outputs at the end state."""
    x, u, p = (ca.MX.sym(name, size(layout)) for name, layout
               in (("x", STATE), ("u", INPUTS), ("p", PARAMETERS)))
    h = ca.MX.sym("h")
    substep, state = rk4_substep(), x
    for _ in range(substeps):
        state = substep(state, u, p, h / substeps)
    return ca.Function(f"airframe_step{substeps}", [x, u, p, h], [state, output_map()(state, u, p)],
                       ["x", "u", "p", "h"], ["x_next", "y"])


@lru_cache(maxsize=None)
def linearization() -> ca.Function:
    """(A, B) = (df/dx, df/du) at (x, u, p), dense, for linearising this model."""
    x, u, p = _symbols()
    xdot = dynamics()(x, u, p)
    return ca.Function("linearization", [x, u, p],
                       [ca.densify(ca.jacobian(xdot, x)), ca.densify(ca.jacobian(xdot, u))],
                       ["x", "u", "p"], ["A", "B"])


def linearize(x: np.ndarray, u: np.ndarray, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Numeric jacobians A = df/dx, B = df/du at one point."""
    a, b = linearization()(x, u, p)
    return np.array(a), np.array(b)


def resting_state(p: np.ndarray, position_xy: Sequence[float], yaw: float) -> np.ndarray:
    """The state at rest on the three feet (static equilibrium of f) at position_xy, heading yaw."""
    return np.array(start()(p, [*position_xy, 0.0], 0.0, 0.0, yaw, 1.0)).ravel()


@lru_cache(maxsize=None)
def start(solver: str = "newton") -> ca.Function:
    """The state at t0, x0(p, position, roll, pitch, yaw, on_ground): at rest on the three feet
    below position's x, y, with heading yaw, when on_ground (1) (roll and pitch are then the
    rest's), else at position with the Z-X-Y attitude (roll, pitch, yaw), not moving.

    At rest: Newton on (height, roll, pitch) so that the vertical force and the roll and pitch
    torques vanish; the first guess lays the plane of the feet flat with each foot sunk by its
    share of the weight. ``solver`` is the CasADi rootfinder: ``newton`` (the components') or
    ``fast_newton``, which generates to C as the rest of the model does and finds the same root
    but for the last bits (2e-17).
    """
    p, position, yaw, on_ground = (ca.SX.sym("p", size(PARAMETERS)), ca.SX.sym("position", 3),
                                   ca.SX.sym("yaw"), ca.SX.sym("on_ground"))
    roll, pitch = ca.SX.sym("roll"), ca.SX.sym("pitch")
    pose = ca.SX.sym("pose", 3)
    resting = _pose_state(pose, position, yaw)
    residual = dynamics()(resting, ca.DM.zeros(size(INPUTS)), p)[[5, 10, 11]]
    solve = ca.rootfinder("rest", solver,
                          ca.Function("g", [pose, p, position, yaw], [residual]),
                          {"abstol": 1e-13, "max_iter": 50})
    rest = ca.Function("x", [pose, position, yaw], [resting])(
        solve(_rest_guess(p), p, position, yaw), position, yaw)
    held = ca.vertcat(position, ca.SX.zeros(3), *from_euler_zxy(roll, pitch, yaw),
                      ca.SX.zeros(size(STATE) - 10))
    return ca.Function("start", [p, position, roll, pitch, yaw, on_ground],
                       [ca.if_else(on_ground != 0, rest, held)],
                       ["p", "position", "roll", "pitch", "yaw", "on_ground"], ["x0"])


def _rest_guess(p: ca.SX) -> ca.SX:
    """Height, roll, pitch of the feet's plane laid flat, each foot sunk by a third of the
    weight."""
    prm = split(p, PARAMETERS)
    feet = ca.reshape(prm["contact_points"], 3, CONTACT_COUNT)[:, :FOOT_COUNT]
    normal = ca.cross(feet[:, 1] - feet[:, 0], feet[:, 2] - feet[:, 0])
    normal = normal * ca.sign(normal[2]) / ca.norm_2(normal)
    roll, pitch = ca.asin(normal[1]), ca.atan2(-normal[0], normal[2])
    sink = prm["mass"] * prm["gravity"] / (FOOT_COUNT * prm["contact_stiffness"])
    return ca.vertcat(-sink - ca.sum1(feet.T @ normal) / FOOT_COUNT, roll, pitch)


def _pose_state(pose: ca.SX, position: ca.SX, yaw: ca.SX) -> ca.SX:
    """A state at rest with height pose[0], roll pose[1], pitch pose[2], over position's x, y."""
    return ca.vertcat(position[0], position[1], pose[0], ca.SX.zeros(3),
                      *from_euler_zxy(pose[1], pose[2], yaw), ca.SX.zeros(3),
                      ca.SX.zeros(2 * CONTACT_COUNT))
