"""The ``triflap`` command line: run, check, list and describe, plus the commands of every
``runner/*_command.py`` module (each has ``register(commands)``, adding its subparser with a
``handler``; they are imported unless the command line names one of the four, so that these
start without the other commands' libraries).

Exit codes: 0 success; 1 a run failed, a phase did not meet its end, a metric broke its
bound or was not measured (runner.checks), or its outputs could not be written (runner.outputs);
2 bad input (one line on stderr naming file, line, key and what was expected; never a
traceback); 128 + the signal's number when SIGINT or SIGTERM ended it (130, 143; a run keeps
what it recorded, runner.interrupts).
"""
from __future__ import annotations

import argparse
import contextlib
import importlib
import os
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable, NoReturn, Sequence

import runner
from components.registry import component_type, type_summaries
from components.documents.errors import Location, ScenarioError
from runner.interrupts import Interrupted, exit_code, signals_as_interrupts
from runner.outputs import OutputError, RowStream, prepare_folder
from runner.progress import report_work

if TYPE_CHECKING:  # the documents and the run machinery are imported when a command needs them
    from components.base import Variable
    from runner.checks import MetricCheck
    from runner.run import RunResult
    from runner.specs import MetricSpec, Scenario

BAD_INPUT, FAILED = 2, 1


def _run(args: argparse.Namespace) -> int:
    from runner.results import ScenarioSource, write_results
    from runner.run import simulate
    from runner.scenario import Overrides, load_scenario
    scenario = _swapped(load_scenario(args.scenario, Overrides(tuple(args.set), args.stop,
                                                               args.seed, args.algorithm,
                                                               args.fuse)),
                        args.swap)
    rows = RowStream(_output_folder(args.out, scenario))  # checked before anything runs
    with contextlib.closing(rows):
        result = simulate(scenario, progress=True, rows=rows)
        _warn(scenario)  # after the build: bad input stays one line
        source = ScenarioSource(str(Path(scenario.file).resolve()), scenario.description,
                                tuple(f"{name}={value}" for name, value in args.set))
        csv_path, summary_path = write_results(result, rows, source)
    _report(scenario, result)
    print(f"  wrote {csv_path} and {summary_path}")
    if args.plot:
        from runner.plot_command import write_figures_and_report
        write_figures_and_report(rows.folder, rows.folder, scenario)
    if result.interrupted:
        print(f"triflap: {result.error}; kept the rows so far in {csv_path} and the summary in "
              f"{summary_path}", file=sys.stderr)
        return exit_code(result.interrupted)
    return 0 if result.ok and result.checks_ok else FAILED


def _swapped(scenario: Scenario, swaps: list[str]) -> Scenario:
    """The scenario with the --swap FMUs in place of their instances (runner.swap)."""
    if not swaps:
        return scenario
    from runner.swap import swap_in
    return swap_in(scenario, swaps)


def _output_folder(out: str | None, scenario: Scenario) -> Path:
    """The run's folder, created and checked writable: --out, or out/NAME."""
    if out is not None:
        return prepare_folder(Path(out), Location("command line", 0, "--out"))
    return prepare_folder(Path("out") / scenario.name, Location(scenario.file, 0, "name"))


def _report(scenario: Scenario, result: RunResult) -> None:
    """The run's line, then one line a metric with its reference."""
    stepping = (f"; stepping at {result.realtime_factor:.3g}x real time"
                if result.stepping_time_s > 0 else "")
    print(f"{scenario.name}: {result.stop_time:g} s simulated in {result.wall_time_s:.3g} s "
          f"({result.setup_time_s:.2g} s of setup{stepping}): {_status(result)}")
    checks = {check.name: check for check in result.checks}
    for metric in scenario.metrics:
        print(f"  {_metric_line(metric, result.metrics[metric.name], checks.get(metric.name))}")


def _status(result: RunResult) -> str:
    """ok; FAILED with the run's error; or the metrics whose checks failed."""
    if not result.ok:
        return f"FAILED: {result.error}"
    failed = [check.name for check in result.checks if check.failed]
    return f"phases ok, CHECKS FAILED: {', '.join(failed)}" if failed else "ok"


def _metric_line(metric: MetricSpec, value: float | None, check: MetricCheck | None) -> str:
    """'name = value unit', then the metric's reference when it has one."""
    shown = "null" if value is None else f"{value:.6g} {metric.unit}".rstrip()
    return f"{metric.name} = {shown}" + (f"  {check.annotation()}" if check else "")


def _check(args: argparse.Namespace) -> int:
    from runner.build import build
    from runner.scenario import Overrides, load_scenario
    scenario = _swapped(load_scenario(args.scenario, Overrides(tuple(args.set))), args.swap)
    system = build(scenario)
    _warn(scenario)  # after the build: bad input stays one line
    order = [system.names[i] for g in system.groups for i in g.members]
    print(f"{args.scenario}: ok: '{scenario.name}', {len(system.components)} components, "
          f"{len(scenario.connections)} connections, step {scenario.step:g} s, "
          f"stop {scenario.stop:g} s; step order: {', '.join(order)}")
    return 0


def _warn(scenario: Any) -> None:
    """Print the scenario's warnings, one line each, on stderr."""
    for warning in scenario.warnings:
        print(f"triflap: warning: {scenario.file}: {warning}", file=sys.stderr)


def _list(args: argparse.Namespace) -> int:
    for name, summary in type_summaries().items():
        print(f"{name:24s} {summary}")
    return 0


def _describe(args: argparse.Namespace) -> int:
    variables = _declarations(args.type)
    print(f"{'name':22s} {'causality':10s} {'unit':8s} {'start':>14s}  {'valid':12s}  "
          "description")
    for var in variables:
        print(f"{var.name:22s} {var.causality + _marks(var):10s} {var.unit or '-':8s} "
              f"{_show(var.start):>14s}  {var.valid_text:12s}  {var.description}")
    if any(v.tunable for v in variables):
        print("(* tunable: a phase may change it during a run)")
    if any(v.physical for v in variables):
        print("(+ physical: the robot's own value, shared by every component that models it; a "
              "scenario sets it once, under 'robot:', or with --set robot.NAME=value)")
    return 0


def _marks(var: Variable) -> str:
    from components.base import PARAMETER
    if var.causality != PARAMETER:
        return ""
    return ("*" if var.tunable else "") + ("+" if var.physical else "")


def _declarations(type_name: str) -> tuple[Variable, ...]:
    if type_name.endswith(".fmu"):
        from runner.fmu import FmuError, fmu_variables
        if not Path(type_name).is_file():
            raise ScenarioError(f"{type_name}: FMU file not found")
        try:
            return fmu_variables(type_name)
        except FmuError as error:
            raise ScenarioError(f"{type_name}: {error}") from None
    component = component_type(type_name)
    if component is None:
        raise ScenarioError(f"unknown component type '{type_name}'; 'triflap list' shows them")
    return component.variables


def _show(value: object) -> str:
    if isinstance(value, tuple):
        return "[" + ", ".join(_show(v) for v in value) + "]"
    return f"{value:g}" if isinstance(value, float) else str(value)


def _assignment(text: str) -> tuple[str, str]:
    if "=" not in text:
        raise argparse.ArgumentTypeError(f"expected instance.variable=value, got '{text}'")
    name, value = text.split("=", 1)
    return name.strip(), value


class OneLineParser(argparse.ArgumentParser):
    """argparse with the project's error form: one line on stderr, exit 2, the usage left to
    ``--help`` (the subcommands' parsers are of this class too)."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def parser(command: str | None = None) -> argparse.ArgumentParser:
    """The argument parser with every subcommand, or with this module's own alone when
    ``command`` is one of them (the other commands' modules are not imported then)."""
    top = OneLineParser(prog="triflap", description="Co-simulation of the "
                                  "triple-flapping-wing robot: scenarios and the tools around them.")
    commands = top.add_subparsers(dest="command", required=True)
    run = commands.add_parser("run", help="run a scenario, write results.csv and summary.json")
    run.add_argument("scenario")
    run.add_argument("--out", help="output directory (default out/SCENARIO_NAME)")
    _add_set(run)
    _add_swap(run)
    run.add_argument("--stop", type=_positive, help="stop time, s")
    run.add_argument("--seed", type=_seed, help="random seed")
    run.add_argument("--algorithm", choices=["gauss-seidel", "jacobi"])
    run.add_argument("--no-fuse", dest="fuse", action="store_const", const=False,
                     help="step every component one by one (no fused C macro step)")
    run.add_argument("--plot", action="store_true",
                     help="also write the figures and report.html beside the results")
    run.set_defaults(handler=_run)
    check = commands.add_parser("check", help="validate a scenario without running it")
    check.add_argument("scenario")
    _add_set(check)
    _add_swap(check)
    check.set_defaults(handler=_check)
    commands.add_parser("list", help="list the component types").set_defaults(handler=_list)
    describe = commands.add_parser("describe", help="the variables of a type (or an FMU)")
    describe.add_argument("type")
    describe.set_defaults(handler=_describe)
    if command in commands.choices:
        return top
    import pkgutil
    for module in pkgutil.iter_modules(runner.__path__):
        if module.name.endswith("_command"):
            importlib.import_module(f"runner.{module.name}").register(commands)
    return top


def _add_set(command: argparse.ArgumentParser) -> None:
    command.add_argument("--set", action="append", default=[], type=_assignment,
                         metavar="INST.VAR=VALUE", help="override a parameter or input start")


def _add_swap(command: argparse.ArgumentParser) -> None:
    command.add_argument("--swap", action="append", default=[], metavar="INSTANCE=PATH.fmu",
                         help="replace an instance by an FMU with the same variables, which "
                              "takes over its parameters, rate, inputs and feedthrough")


def _positive(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got '{text}'") from None
    if not value > 0:
        raise argparse.ArgumentTypeError(f"expected a number > 0, got {text}")
    return value


def _seed(text: str) -> int:
    if not text.isdigit():
        raise argparse.ArgumentTypeError(f"expected a non-negative integer, got '{text}'")
    return int(text)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``triflap`` console script; returns the exit code."""
    argv = sys.argv[1:] if argv is None else list(argv)
    args = parser(argv[0] if argv else None).parse_args(argv)
    report_work()  # a crawl table's first build says what it is doing, on stderr
    handler: Callable[[argparse.Namespace], int] = args.handler
    try:
        with signals_as_interrupts():  # Ctrl-C and SIGTERM: one line and 130, 143
            return handler(args)
    except ScenarioError as error:
        print(f"triflap: error: {error}", file=sys.stderr)
        return BAD_INPUT
    except OutputError as error:
        print(f"triflap: error: {error}", file=sys.stderr)
        return FAILED
    except Interrupted as signal_:  # a run that was under way reported it and returned
        print(f"triflap: {signal_}", file=sys.stderr)
        return signal_.exit_code
    except BrokenPipeError:  # the reader (head, less) closed the pipe: nothing more to say
        sys.stdout = open(os.devnull, "w")
        return 0


if __name__ == "__main__":
    sys.exit(main())
