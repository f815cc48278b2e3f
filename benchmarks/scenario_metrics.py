"""Every shipped scenario's metrics in one JSON file, and a comparison of two such files.

    python benchmarks/scenario_metrics.py save FILE [NAME ...]    run the scenarios, write FILE
    python benchmarks/scenario_metrics.py compare A B [--tol X]   largest relative change

A refactoring that must not change behaviour saves before and after and compares: exit 1
when a metric moved beyond the tolerance (default 1e-9, relative to max(1, |value|)).
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SKIP = {"base", "flight", "ground", "robot"}  # base system files, not experiments


def shipped_scenarios() -> list[Path]:
    """The runnable scenario files (the base system files excluded)."""
    return [p for p in sorted((ROOT / "scenarios").glob("*.yaml")) if p.stem not in SKIP]


def save(target: Path, names: list[str]) -> None:
    """Run each scenario (seed 0) and write {scenario: {metric: value}} to target."""
    sys.path.insert(0, str(ROOT))
    from runner.run import simulate
    from runner.scenario import load_scenario
    paths = [p for p in shipped_scenarios() if not names or p.stem in names]
    figures = {}
    for path in paths:
        result = simulate(load_scenario(path))
        figures[path.stem] = {"ok": result.ok, **result.metrics}
        print(f"{path.stem}: {'ok' if result.ok else result.error} {result.wall_time_s:.1f} s",
              flush=True)
    target.write_text(json.dumps(figures, indent=1, sort_keys=True))


def compare(before: Path, after: Path, tolerance: float) -> int:
    """Print every metric's change; 1 when one moved beyond tolerance or went missing."""
    old, new = json.loads(before.read_text()), json.loads(after.read_text())
    worst = 0.0
    for scenario in sorted(set(old) | set(new)):
        for metric in sorted(set(old.get(scenario, {})) | set(new.get(scenario, {}))):
            a, b = old.get(scenario, {}).get(metric), new.get(scenario, {}).get(metric)
            change = _change(a, b)
            worst = max(worst, change)
            flag = "  MOVED" if change > tolerance else ""
            print(f"{scenario:18s} {metric:28s} {a!s:>22s} {b!s:>22s} {change:9.2e}{flag}")
    print(f"largest relative change: {worst:.3g} (tolerance {tolerance:g})")
    return 1 if worst > tolerance else 0


def _change(a, b) -> float:
    if isinstance(a, bool) or isinstance(b, bool) or a is None or b is None:
        return 0.0 if a == b else math.inf
    return abs(a - b) / max(1.0, abs(a))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("save")
    run.add_argument("file", type=Path)
    run.add_argument("names", nargs="*")
    diff = sub.add_parser("compare")
    diff.add_argument("before", type=Path)
    diff.add_argument("after", type=Path)
    diff.add_argument("--tol", type=float, default=1e-9)
    args = parser.parse_args()
    if args.command == "save":
        save(args.file, args.names)
        return 0
    return compare(args.before, args.after, args.tol)


if __name__ == "__main__":
    sys.exit(main())
