"""Native plant FMUs: the CasADi models generated to C behind the FMI 2.0 co-simulation C API.

``export_native(out_dir)`` writes ``AirframeNative.fmu`` (the rigid body of
``components.models.rigid_body``, stepped as ``components.plant.airframe.Airframe`` steps it)
and ``FlappingActuatorNative.fmu`` (the three modules' exact crank solution of
``components.plant.actuator``), each with its component's variables
(``runner.native_description``); the ``Native`` suffix keeps them apart from the pythonfmu
exports of the same components. They run with nothing but libc and libm: no Python, no CasADi.
Their sources are the generated model functions, each model's hooks and the FMI wrapper under
``fmus/native/`` (see its README), compiled with the system C compiler through
``components.codegen.build_sources``, which caches the library.

Every parameter enters the generated functions (Real ones as the vector q, the airframe's
``start_on_ground`` as a number; ``held`` is read by its hooks). The airframe's
``expected_step`` has no effect natively, as the C loop takes any step. What the declarations
cannot say stays with the Python components (``Airframe.check_parameters``: an inertia tensor
that is no body's; ``make_drive``: a crank without inertia); the FMU fails a step whose outputs
are not finite instead.
"""
from __future__ import annotations

import hashlib
import uuid
import zipfile
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Callable

import casadi as ca
import fmpy

from components.base import INPUT, Component
from components.codegen import build_sources, find_compiler, generate_source
from components.layout import Layout, size, split
from components.models import rigid_body
from components.plant import actuator
from components.plant.actuator import FlappingActuator
from components.plant.airframe import Airframe, handed_state, handover_outputs, model_parameters
from runner.native_description import model_description, real_parameters, variables_header

SOURCES = Path(__file__).resolve().parents[1] / "fmus" / "native"
WRAPPER = ("native_model.h", "fmi2_slave.c")
FMI_HEADERS = ("fmi2Functions.h", "fmi2FunctionTypes.h", "fmi2TypesPlatform.h")
FLAGS = ("-fvisibility=hidden",)  # only the fmi2 functions are exported
PLATFORM = "linux64"
COMMUNICATION_STEP = Airframe.expected_step.start  # s, the plant's expected step (sensor rate)


@dataclass(frozen=True)
class NativeModel:
    """A component built as a native FMU: its C hooks and the CasADi functions they call."""

    component: type[Component]
    identifier: str  # modelIdentifier, the FMU's and the library's name
    hooks: str  # the model's C file in fmus/native
    functions: Callable[[], tuple[ca.Function, ...]]
    memory: Layout  # the model's own arrays: constants derived from the parameters, the state
    step: float  # the default experiment's communication step, s


def _named(name: str, function: ca.Function) -> ca.Function:
    """``function`` under another name (the C symbol its hooks call)."""
    args = [ca.MX.sym(function.name_in(i), function.sparsity_in(i))
            for i in range(function.n_in())]
    return ca.Function(name, args, function.call(args), function.name_in(),
                       function.name_out())


def _flat(value: object) -> ca.SX:
    return ca.vertcat(*value) if isinstance(value, (tuple, list)) else value


def _packed(layout: Layout, values: dict) -> ca.SX:
    """A symbolic flat vector from named values (``components.layout.pack`` of symbols)."""
    return ca.vertcat(*(_flat(values[name]) for name, _ in layout))


def _parameter_symbols(component: type[Component]) -> tuple[ca.SX, dict]:
    """The vector q of a component's Real parameters and its parts by name (vectors as lists
    of scalars), as a component's parameter values."""
    layout = real_parameters(component)
    q = ca.SX.sym("q", size(layout))
    vectors = {v.name for v in component.variables if v.size}
    return q, {name: ca.vertsplit(part) if name in vectors else part
               for name, part in split(q, layout).items()}


@lru_cache(maxsize=None)
def airframe_functions() -> tuple[ca.Function, ...]:
    """airframe_setup(q, on_ground) -> (p, x0), airframe_substep, airframe_outputs and
    airframe_handover (fmus/native/airframe.c)."""
    q, values = _parameter_symbols(Airframe)
    on_ground = ca.SX.sym("on_ground")
    p = _packed(rigid_body.PARAMETERS, model_parameters(values))
    x0 = rigid_body.start("fast_newton")(p, _flat(values["initial_position"]),
                                         values["initial_roll"], values["initial_pitch"],
                                         values["initial_yaw"], on_ground)
    setup = ca.Function("airframe_setup", [q, on_ground], [p, x0], ["q", "on_ground"],
                        ["p", "x0"])
    return (setup, _named("airframe_substep", rigid_body.rk4_substep()),
            _named("airframe_outputs", rigid_body.output_map()), _airframe_handover())


def _airframe_handover() -> ca.Function:
    """airframe_handover(u, p) -> (x, y): the state a righting contact hands over and the
    outputs there (``components.plant.airframe.handover_outputs``), u the component's inputs."""
    inputs = tuple((v.name, v.width) for v in Airframe.variables if v.causality == INPUT)
    u, p = ca.SX.sym("u", size(inputs)), ca.SX.sym("p", size(rigid_body.PARAMETERS))
    handed = {name: ca.vertsplit(part) if width > 1 else part
              for (name, width), part in zip(inputs, split(u, inputs).values())}
    model = split(p, rigid_body.PARAMETERS)
    x = ca.vertcat(*(_flat(part) for part in handed_state(handed)),
                   ca.SX.zeros(size(rigid_body.STATE) - rigid_body.RIGID_STATES))
    y = _packed(rigid_body.OUTPUTS, handover_outputs(handed, model["mass"], model["gravity"],
                                                      handed["lift"]))
    return ca.Function("airframe_handover", [u, p], [x, y], ["u", "p"], ["x", "y"])


@lru_cache(maxsize=None)
def actuator_functions() -> tuple[ca.Function, ...]:
    """actuator_setup(q) -> (c, x0), actuator_initial_outputs and actuator_advance
    (fmus/native/actuator.c)."""
    q, values = _parameter_symbols(FlappingActuator)
    c = _packed(actuator.CONSTANTS, actuator.constant_values(values, actuator.crank_drive(values)))
    x0 = _packed(actuator.STATE, actuator.initial_state(values))
    setup = ca.Function("actuator_setup", [q], [c, x0], ["q"], ["c", "x0"])
    return (setup, _named("actuator_initial_outputs", actuator.actuator_outputs()),
            _named("actuator_advance", actuator.actuator_step()))


AIRFRAME = NativeModel(Airframe, "AirframeNative", "airframe.c", airframe_functions,
                       (("p", size(rigid_body.PARAMETERS)), ("x", size(rigid_body.STATE))),
                       COMMUNICATION_STEP)
ACTUATOR = NativeModel(FlappingActuator, "FlappingActuatorNative", "actuator.c",
                       actuator_functions, (("constants", size(actuator.CONSTANTS)),
                                            ("state", size(actuator.STATE))),
                       COMMUNICATION_STEP)
MODELS = (AIRFRAME, ACTUATOR)


def work_sizes(functions: tuple[ca.Function, ...]) -> dict[str, int]:
    """The work arrays that serve every one of the functions (at least one element each)."""
    return {"WORK_ARGUMENTS": max(f.sz_arg() for f in functions),
            "WORK_RESULTS": max(f.sz_res() for f in functions),
            "WORK_INTEGERS": max(max(f.sz_iw() for f in functions), 1),
            "WORK_REALS": max(max(f.sz_w() for f in functions), 1)}


def sources(model: NativeModel) -> tuple[str, dict[str, str]]:
    """The model description and the C files (name -> text) of a native FMU."""
    functions = model.functions()
    files = {"functions.c": generate_source(*functions),
             **{name: (SOURCES / name).read_text() for name in (*WRAPPER, model.hooks)},
             **{name: (Path(fmpy.__file__).parent / "c-code" / name).read_text()
                for name in FMI_HEADERS}}
    digest = hashlib.sha256("\n".join([*files.values(), model_description(
        model.component, model.identifier, "", model.step)]).encode()).digest()
    guid = "{" + str(uuid.UUID(bytes=digest[:16])) + "}"
    files["variables.h"] = variables_header(model.component, model.identifier, guid,
                                            int.from_bytes(digest[16:24], "little"),
                                            model.memory, work_sizes(functions))
    return model_description(model.component, model.identifier, guid, model.step), files


def build_binary(model: NativeModel) -> tuple[str, Path]:
    """The model description and the compiled shared library (cached) of a native FMU."""
    compiler = find_compiler()
    if compiler is None:
        raise RuntimeError("a native FMU needs a C compiler (gcc, or $TRIFLAP_CC)")
    description, files = sources(model)
    return description, build_sources(model.identifier, files, compiler, FLAGS)


def write_fmu(model: NativeModel, out_dir: Path) -> Path:
    """Build a native FMU and write it as ``out_dir/<identifier>.fmu``."""
    description, library = build_binary(model)
    path = Path(out_dir) / f"{model.identifier}.fmu"
    path.parent.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as archive:
        archive.writestr("modelDescription.xml", description)
        archive.write(library, f"binaries/{PLATFORM}/{model.identifier}.so")
    return path


def export_native(out_dir: Path) -> list[Path]:
    """Write every native FMU (``AirframeNative.fmu``) into ``out_dir``; their paths."""
    return [write_fmu(model, out_dir) for model in MODELS]
