"""Every class of bad input: one clear line (file, line, key path, what was expected), exit 2."""
from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

GOOD = """\
name: good
step: 0.1
stop: 1
components:
  a: {type: LinearSystem, params: {x0: 1.0}}
  b: {type: LinearSystem}
  pot: {type: Heater}
  loop: {type: LinearSystem, params: {d: 1.0}}
connections:
  - [a.y, b.u]
phases:
  - {name: one, duration: 0.5}
  - {name: two, until: "b.y > 2", timeout: 1}
record: {signals: ["a.*"]}
"""

# (description, replacement of one line of GOOD or an appended text, line, key, message)
CASES = [
    ("yaml syntax", ("  b: {type: LinearSystem}", "  b: {type: LinearSystem"), 7, "",
     "YAML syntax error"),
    ("unknown top key", ("stop: 1", "stop: 1\nstopp: 2"), 4, "stopp", "unknown key 'stopp'"),
    ("unknown component key", ("  b: {type: LinearSystem}", "  b: {type: LinearSystem, x: 1}"),
     6, "components.b.x", "unknown key 'x'"),
    ("unknown type", ("  b: {type: LinearSystem}", "  b: {type: LinearSystm}"), 6,
     "components.b.type", "unknown component type 'LinearSystm' (did you mean LinearSystem"),
    ("missing fmu", ("  b: {type: LinearSystem}", "  b: {fmu: missing.fmu}"), 6,
     "components.b.fmu", "FMU file not found"),
    ("type and fmu", ("  b: {type: LinearSystem}", "  b: {type: LinearSystem, fmu: x.fmu}"), 6,
     "components.b", "either 'type' or 'fmu'"),
    ("unknown parameter", ("  a: {type: LinearSystem, params: {x0: 1.0}}",
                           "  a: {type: LinearSystem, params: {x00: 1.0}}"), 5,
     "components.a.params.x00", "has no variable 'x00'"),
    ("bad parameter value", ("  a: {type: LinearSystem, params: {x0: 1.0}}",
                             "  a: {type: LinearSystem, params: {x0: fast}}"), 5,
     "components.a.params.x0", "expected a number"),
    ("unknown card value", ("  a: {type: LinearSystem, params: {x0: 1.0}}",
                            "  a: {type: LinearSystem, params: {x0: {card: MAS}}}"), 5,
     "components.a.params.x0", "unknown card value 'MAS' (did you mean MASS"),
    ("unknown card value in a list", ("  pot: {type: Heater}", "  pot: {type: Heater}\n"
                                      "  gust: {type: Gust, params: {intensity: "
                                      "[0.1, {card: indoor_gust_intensity}, 0.1]}}"), 8,
     "components.gust.params.intensity[1]",
     "unknown card value 'indoor_gust_intensity' (did you mean INDOOR_GUST_INTENSITY"),
    ("bad card reference", ("  a: {type: LinearSystem, params: {x0: 1.0}}",
                            "  a: {type: LinearSystem, params: {x0: {card: MASS, of: 2}}}"), 5,
     "components.a.params.x0", "a card reference is {card: NAME}"),
    ("unknown instance in connection", ("  - [a.y, b.u]", "  - [c.y, b.u]"), 10,
     "connections[0][0]", "unknown instance 'c'"),
    ("unknown variable in connection", ("  - [a.y, b.u]", "  - [a.yy, b.u]"), 10,
     "connections[0][0]", "has no variable 'yy'"),
    ("output wired to output", ("  - [a.y, b.u]", "  - [a.y, b.y]"), 10, "connections[0][1]",
     "output wired to output"),
    ("input as source", ("  - [a.y, b.u]", "  - [a.u, b.u]"), 10, "connections[0][0]",
     "from an output to an input"),
    ("input wired twice", ("  - [a.y, b.u]", "  - [a.y, b.u]\n  - [a.x, b.u]"), 11,
     "connections[1]", "input wired twice"),
    ("unit mismatch", ("  - [a.y, b.u]", "  - [pot.temperature, b.u]"), 10, "connections[0]",
     "unit mismatch: 'pot.temperature' is in K, 'b.u' in 1"),
    ("bad signal form", ("  - [a.y, b.u]", "  - [a, b.u]"), 10, "connections[0][0]",
     "instance.variable"),
    ("zero step", ("step: 0.1", "step: 0"), 2, "step", "expected a number > 0"),
    ("negative stop", ("stop: 1", "stop: -1"), 3, "stop", "expected a number > 0"),
    ("every not integer", ("  b: {type: LinearSystem}", "  b: {type: LinearSystem, every: 1.5}"),
     6, "components.b.every", "expected an integer"),
    ("every zero", ("  b: {type: LinearSystem}", "  b: {type: LinearSystem, every: 0}"),
     6, "components.b.every", "expected a value >= 1"),
    ("unsafe condition", ('"b.y > 2"', '"__import__(\'os\').system(\'ls\')"'), 13,
     "phases[1].until", "outside the expression language"),
    ("condition syntax", ('"b.y > 2"', '"b.y >"'), 13, "phases[1].until",
     "not a valid expression"),
    ("unknown phase signal", ('"b.y > 2"', '"b.z > 2"'), 13, "phases[1].until",
     "has no variable 'z'"),
    ("unknown phase instance", ("{name: one, duration: 0.5}",
                                "{name: one, duration: 0.5, set: {q.u: 1}}"), 12,
     "phases[0].set.q.u", "unknown instance 'q'"),
    ("phase sets a connected input", ("{name: one, duration: 0.5}",
                                      "{name: one, duration: 0.5, set: {b.u: 1}}"), 12,
     "phases[0].set.b.u", "is connected"),
    ("phase sets a fixed parameter", ("{name: one, duration: 0.5}",
                                      "{name: one, duration: 0.5, set: {b.a: 1}}"), 12,
     "phases[0].set.b.a", "not tunable"),
    ("phase without end", ("{name: one, duration: 0.5}", "{name: one}"), 12, "phases[0]",
     "exactly one of the two"),
    ("until without timeout", ('{name: two, until: "b.y > 2", timeout: 1}',
                               '{name: two, until: "b.y > 2"}'), 13, "phases[1]",
     "exactly one of the two"),
    ("record matches nothing", ('record: {signals: ["a.*"]}', 'record: {signals: ["zz.*"]}'),
     14, "record.signals[0]", "matches no input or output"),
    ("record every not multiple", ('record: {signals: ["a.*"]}',
                                   'record: {signals: ["a.*"], every: 0.15}'), 14,
     "record.every", "whole multiple of the step"),
    ("missing name", ("name: good", "description: no name"), 1, "", "missing required key: name"),
    ("duplicate key", ("stop: 1", "stop: 1\nstop: 2"), 4, "stop", "duplicate key"),
    ("algebraic loop", ("  - [a.y, b.u]", "  - [a.y, b.u]\n  - [b.y, a.u]\n  - [loop.y, loop.u]"),
     12, "connections[2]", "algebraic loop loop.y -> loop.u -> loop.y"),
    ("metric unit mismatch", ("stop: 1", "stop: 1\nmetrics: {m: {max: a.y, unit: deg}}"), 4,
     "metrics.m.unit", "cannot report 1 in deg"),
    ("metric unknown unit", ("stop: 1", "stop: 1\nmetrics: {m: {max: a.y, unit: furlong}}"), 4,
     "metrics.m.unit", "unknown report unit"),
    ("metric two kinds", ("stop: 1", "stop: 1\nmetrics: {m: {max: a.y, min: a.y}}"), 4,
     "metrics.m", "exactly one kind"),
    ("metric unknown phase", ("stop: 1", "stop: 1\nmetrics: {m: {max: a.y, phase: three}}"), 4,
     "metrics.m.phase", "unknown phase 'three'"),
    ("metric bound not a number", ("stop: 1", "stop: 1\nmetrics: {m: {max: a.y, at_most: high}}"),
     4, "metrics.m.at_most", "expected a number, got 'high'"),
    ("metric bound as a list", ("stop: 1", "stop: 1\nmetrics:\n  m:\n    max: a.y\n"
                                           "    at_least: [0, 1]"), 7, "metrics.m.at_least",
     "expected a number, got [0, 1]"),
    ("metric bound not finite", ("stop: 1", "stop: 1\nmetrics: {m: {max: a.y, at_least: .nan}}"),
     4, "metrics.m.at_least", "expected a finite number in the metric's report unit"),
    ("metric bound no value keeps", ("stop: 1", "stop: 1\nmetrics: {m: {max: a.y, at_least: 2, "
                                                "at_most: 1}}"), 4, "metrics.m.at_most",
     "at_most 1 is below at_least 2"),
    ("metric prototype not a number", ("stop: 1", "stop: 1\nmetrics: {m: {max: a.y, "
                                                  "prototype: [4.78]}}"), 4,
     "metrics.m.prototype", "expected a number"),
    ("metric note not text", ("stop: 1", "stop: 1\nmetrics: {m: {max: a.y, note: 3}}"), 4,
     "metrics.m.note", "expected a string, got 3"),
    ("metric bound without a kind", ("stop: 1", "stop: 1\nmetrics: {m: {at_most: 1}}"), 4,
     "metrics.m", "exactly one kind"),
]

_A = "  a: {type: LinearSystem, params: {x0: 1.0}}"
_UNTIL = '"b.y > 2"'
_RECORD = 'record: {signals: ["a.*"]}'
_ALIAS_BOMB = "[&l0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1], " + ", ".join(
    f"&l{i} [{', '.join([f'*l{i - 1}'] * 10)}]" for i in range(1, 6)) + "]"

# where a name is expected, a key the YAML reads as something else
NON_STRING_KEYS = [
    ("integer key in components", ("  pot: {type: Heater}", "  pot: {type: Heater}\n  1: {}"), 8,
     "components", "the key '1' is read as an integer, not as a name; quote it"),
    ("null key in components", ("  pot: {type: Heater}", "  pot: {type: Heater}\n  null: {}"), 8,
     "components", "the key 'null' is read as null"),
    ("number key in a component entry", ("  b: {type: LinearSystem}",
                                         "  b: {type: LinearSystem, 1.5: 1}"), 6,
     "components.b", "the key '1.5' is read as a number"),
    ("boolean key in params", (_A, "  a: {type: LinearSystem, params: {true: 1.0}}"), 5,
     "components.a.params", "the key 'true' is read as true or false"),
    ("integer key in inputs", (_A, "  a: {type: LinearSystem, inputs: {1: 1.0}}"), 5,
     "components.a.inputs", "the key '1' is read as an integer"),
    ("null key in feedthrough", (_A, "  a: {type: LinearSystem, feedthrough: {~: [u]}}"), 5,
     "components.a.feedthrough", "the key '~' is read as null"),
    ("integer key in a phase's set", ("{name: one, duration: 0.5}",
                                      "{name: one, duration: 0.5, set: {1: 2}}"), 12,
     "phases[0].set", "the key '1' is read as an integer"),
    ("list as key", ("stop: 1", "stop: 1\n? [a, b]\n: 1"), 4, "", "expected a name as key"),
]

# documents and expressions beyond their bounds (components.documents.bounds, runner.expressions)
BOUNDS = [
    ("nested too deep", (_A, "  a: {type: LinearSystem, params: {x0: " + "[" * 40 + "]" * 40
                         + "}}"), 5, "components.a.params.x0[0]", "nested more than 32 deep"),
    ("alias bomb", (_A, f"  a: {{type: LinearSystem, params: {{x0: {_ALIAS_BOMB}}}}}"), 5,
     "components.a.params.x0[4]", "more than 100000 values (aliases counted"),
    ("recursive alias", (_RECORD, "record: {signals: &s [*s]}"), 14, "record.signals[0]",
     "the alias *s stands inside its own anchor"),
    ("document too large", ("stop: 1", "stop: 1\n" + ("#" * 99 + "\n") * 10_001), 0, "",
     "larger than a document may be (at most 1000000 bytes)"),
    ("expression too long", (_UNTIL, '"b.y' + " + 1" * 300 + ' > 2"'), 13, "phases[1].until",
     "an expression of 1207 characters: expected at most 1000"),
    ("expression too deep", (_UNTIL, '"' + "-" * 70 + 'b.y > 2"'), 13, "phases[1].until",
     "nests more than 64 operations deep"),
    ("expression number out of range", (_UNTIL, '"b.y > 1e999"'), 13, "phases[1].until",
     "expected finite numbers, got inf"),
]

# numbers at the edge: beyond a float, not finite, not an integer
EDGE_NUMBERS = [
    ("integer of 5000 digits", ("stop: 1", "stop: " + "9" * 5000), 3, "stop",
     "an integer of 5000 digits is out of range"),
    ("400-digit integer in a vector", ("  pot: {type: Heater}", "  pot: {type: Heater}\n"
                                       "  gust: {type: Gust, params: {intensity: "
                                       f"[0.1, {'9' * 400}, 0.1]}}}}"), 8,
     "components.gust.params.intensity[1]", "an integer of 400 digits is out of range"),
    ("record every infinite", (_RECORD, 'record: {signals: ["a.*"], every: .inf}'), 14,
     "record.every", "expected a finite number, got inf"),
    ("record every nan", (_RECORD, 'record: {signals: ["a.*"], every: .nan}'), 14,
     "record.every", "expected a finite number, got nan"),
    ("step nan", ("step: 0.1", "step: .nan"), 2, "step", "expected a finite number, got nan"),
    ("stop infinite", ("stop: 1", "stop: .inf"), 3, "stop", "expected a finite number, got inf"),
    ("duration nan", ("duration: 0.5", "duration: .nan"), 12, "phases[0].duration",
     "expected a finite number, got nan"),
    ("timeout infinite", ("timeout: 1", "timeout: .inf"), 13, "phases[1].timeout",
     "expected a finite number, got inf"),
    ("average nan", ("stop: 1", "stop: 1\nmetrics: {m: {max: a.y, average: .nan}}"), 4,
     "metrics.m.average", "expected a finite number, got nan"),
    ("loop tolerance infinite", ("stop: 1", "stop: 1\nloop_tolerance: .inf"), 4,
     "loop_tolerance", "expected a finite number, got inf"),
    ("every a float", ("  b: {type: LinearSystem}", "  b: {type: LinearSystem, every: 2.0}"),
     6, "components.b.every", "expected an integer, got 2.0"),
    ("seed a float", ("stop: 1", "stop: 1\nseed: 2.0"), 4, "seed",
     "expected an integer, got 2.0"),
    ("loop iterations beyond the bound", ("stop: 1", "stop: 1\nloop_iterations: 10001"), 4,
     "loop_iterations", "expected a value <= 10000"),
]

# paths the file system cannot take
PATHS = [
    ("extends too long", ("stop: 1", "stop: 1\nextends: " + "a" * 5000 + ".yaml"), 4, "extends",
     "cannot use the path aaaa"),
    ("extends with a NUL", ("stop: 1", 'stop: 1\nextends: "a\\0b.yaml"'), 4, "extends",
     "a path cannot hold a NUL character: a\\x00b.yaml"),
    ("path parameter with a NUL", ("  pot: {type: Heater}", '  pot: {type: Heater}\n'
                                   '  ref: {type: Reference, params: {plan: "p\\0.yaml"}}'), 8,
     "components.ref.params.plan", "a path cannot hold a NUL character"),
]

# runs that could not finish (runner.limits)
BOUNDED_WORK = [
    ("too many steps", ("step: 0.1", "step: 1e-12"), 2, "step",
     "stop 1 s at step 1e-12 s is 1e+12 communication steps, more than the 10000000"),
    ("every beyond the rate period", ("  b: {type: LinearSystem}",
                                      "  b: {type: LinearSystem, every: 100000000000000000000}"),
     6, "components.b.every", "expected at most 100000 communication steps"),
    ("rates without a common period", ("  b: {type: LinearSystem}\n  pot: {type: Heater}",
                                       "  b: {type: LinearSystem, every: 99991}\n"
                                       "  pot: {type: Heater, every: 99989}"), 7,
     "components.pot.every", "the rates repeat only every 9998000099 communication steps"),
    ("recording too large", ("stop: 1", "stop: 1000000\nmetrics: {m: {max: a.y}, n: {max: b.y}}"),
     15, "record", "the run would keep 7e+07 values"),
]
CASES += NON_STRING_KEYS + BOUNDS + EDGE_NUMBERS + PATHS + BOUNDED_WORK


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_bad_input_gives_one_clear_line_and_exit_2(case, scenario_file, cli):
    _, (old, new), line, key, message = case
    assert old in GOOD
    path = scenario_file(GOOD.replace(old, new, 1))
    for command in ("check", "run"):
        code, out, err = cli(command, path)
        assert code == 2, (out, err)
        assert "Traceback" not in err and len(err.strip().splitlines()) == 1
        where = f"{path}:{line}: " if line else f"{path}: "
        assert err.startswith(f"triflap: error: {where}{key}"), err
        assert message in err, err


def test_good_scenario_passes(scenario_file, cli):
    code, out, err = cli("check", scenario_file(GOOD))
    assert code == 0, err


def test_missing_scenario_file(cli, tmp_path):
    code, _, err = cli("check", tmp_path / "nothing.yaml")
    assert code == 2 and "file not found" in err


def test_bad_command_line_set(scenario_file, cli):
    path = scenario_file(GOOD)
    code, _, err = cli("run", path, "--set", "a.nothing=1")
    assert code == 2 and "command line: --set a.nothing: a (LinearSystem) has no variable" in err
    code, _, err = cli("run", path, "--set", "a.y=1")  # an output: said once, no contradiction
    assert code == 2 and "'y' is an output of LinearSystem: a scenario does not set outputs" in err
    assert "belongs under" not in err
    code, _, err = cli("run", path, "--set", "noequals")
    assert code == 2 and "expected instance.variable=value" in err


def test_stop_beyond_the_steps_a_run_may_take(scenario_file, cli):
    code, _, err = cli("run", scenario_file(GOOD), "--stop", "1e308")
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert err.startswith("triflap: error: command line: --stop: stop 1e+308 s at step 0.1 s")


def test_set_value_beyond_the_bounds(scenario_file, cli):
    code, _, err = cli("check", scenario_file(GOOD), "--set", "a.x0=" + "[" * 40 + "]" * 40)
    assert code == 2 and "command line: --set a.x0[0]" in err and "nested more than 32" in err


def test_extends_missing_base(scenario_file, cli):
    path = scenario_file("name: child\nextends: base.yaml\n")
    code, _, err = cli("check", path)
    assert code == 2 and f"{path}:2: extends: base file not found" in err


def test_extends_cycle(scenario_file, cli):
    scenario_file("name: one\nextends: two.yaml\n", "one.yaml")
    two = scenario_file("name: two\nextends: one.yaml\n", "two.yaml")
    code, _, err = cli("check", two)
    assert code == 2 and "extends itself" in err


def test_not_a_mapping(scenario_file, cli):
    code, _, err = cli("check", scenario_file("- just\n- a list\n"))
    assert code == 2 and "expected a mapping" in err


def test_corrupt_fmu(scenario_file, cli, tmp_path):
    (tmp_path / "bad.fmu").write_text("not a zip")
    text = GOOD.replace("  b: {type: LinearSystem}", "  b: {fmu: bad.fmu}")
    code, _, err = cli("check", scenario_file(textwrap.dedent(text)))
    assert code == 2 and "components.b.fmu" in err and "cannot read the FMU" in err


def test_component_refusing_its_parameters(scenario_file, cli):
    path = scenario_file(GOOD.replace("  pot: {type: Heater}", "  pot: {type: Picky, params: {gain: -1}}"))
    code, _, err = cli("check", path)
    assert code == 2 and f"{path}:7: components.pot: Picky refused its parameters: gain" in err


# values each right alone that contradict one another: refused by the component's
# check_parameters at the place they were written, before any setup (a pymunk body of no mass
# would abort the process)
PAIRS = [
    ("scenarios/ground.yaml", "robot.front_foot_mass=0.02", "--set robot.front_foot_mass",
     "expected feet lighter than their side"),
    ("scenarios/hover.yaml", "mixer.min_frequency=30", "components.mixer.params.max_frequency",
     "expected a frequency above min_frequency (30 Hz)"),
]


@pytest.mark.parametrize("scenario, assignment, key, message", PAIRS, ids=["feet", "band"])
def test_contradicting_parameters_are_refused_where_written(cli, scenario, assignment, key,
                                                            message):
    for command in ("check", "run"):
        code, _, err = cli(command, ROOT / scenario, "--set", assignment)
        assert code == 2 and len(err.strip().splitlines()) == 1, err
        assert key in err and message in err, err



@pytest.mark.parametrize("arguments", [("run",), ("bogus",), ("run", "x.yaml", "--stop", "abc")],
                         ids=["missing", "unknown command", "not a number"])
def test_command_line_mistakes_give_one_line(cli, arguments):
    code, out, err = cli(*arguments)
    assert code == 2 and out == "" and len(err.strip().splitlines()) == 1, err
    assert err.startswith("triflap") and ": error: " in err and "--help)" in err
