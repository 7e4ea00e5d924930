"""Start-up speed of whole ``floored`` processes (issue 11, item 4), best of several runs.

Goals: ``floored export`` of the bundled lab to GeoJSON under 0.4 s; ``floored
optimize`` of the lab no more than 2.5 times a plain load-and-export of the same
document (7.5 times when the issue was filed). Then where the optimize process's time
goes, each part the difference of two whole processes timed the same way: the
interpreter, the modules the export imports too, the modules only optimize imports
(a process that imports exactly what ``floored optimize`` imports and does nothing
else), the cues' child processes (``--no-isolate``) and the rest of the work (load,
cues, solves, checks, save). Then, for one run each, the optimize phases in process,
the report's cue and solve times, and the imports by top-level package (``python -X
importtime``).

    python bench/startup_speed.py [--runs 7]
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
LAB = ROOT / "resources" / "lab.floored.json"
EXPORT_GOAL_S = 0.4
RATIO_GOAL = 2.5


def commands(out: Path) -> dict[str, list[str]]:
    """The processes timed, by row name."""
    py = [sys.executable]
    geo = str(out / "lab.geojson")
    return {
        "python -c pass (the interpreter)": [*py, "-c", "pass"],
        "floored --version": [*py, "-m", "floored", "--version"],
        "floored plugins": [*py, "-m", "floored", "plugins"],
        "floored export (load + GeoJSON)": [
            *py, "-m", "floored", "export", str(LAB), "--to", "geojson", "-o", geo, "--force",
        ],
        "floored optimize": [
            *py, "-m", "floored", "optimize", str(LAB), "-o", str(out / "lab-opt.floored.json"),
        ],
        "floored optimize --no-isolate": [
            *py, "-m", "floored", "optimize", str(LAB), "-o", str(out / "lab-opt2.floored.json"),
            "--no-isolate",
        ],
    }  # fmt: skip


IMPORTED = r"""
import sys, io, contextlib, floored.cli
with contextlib.redirect_stdout(io.StringIO()):
    floored.cli.main(sys.argv[1:])
for name, module in list(sys.modules.items()):
    if type(module).__name__ != "_LazyModule" and name not in ("__main__", "floored.__main__"):
        print(name)
"""

IMPORT_ONLY = r"""
import gc, importlib, sys
import floored.cli
floored.cli.defer_unused_imports()
if sys.argv[2] == "hold":  # as optimize imports (floored/cli.py: _startup_without_collector)
    gc.disable()
for name in sys.argv[1].split(","):
    try:
        importlib.import_module(name)
    except Exception:
        pass
"""


def imports_only(cmd: list[str], hold_collector: bool) -> list[str]:
    """A process that imports exactly the modules ``cmd`` (``python -m floored ...``)
    imports, in the same order, and does nothing else; ``hold_collector``: without the
    garbage collector, as ``floored optimize`` imports floored's modules."""
    done = subprocess.run(
        [cmd[0], "-c", IMPORTED, *cmd[3:]], capture_output=True, text=True, cwd=ROOT, check=True
    )
    hold = "hold" if hold_collector else "run"
    return [cmd[0], "-c", IMPORT_ONLY, ",".join(done.stdout.split()), hold]


def timed(cmd: list[str]) -> tuple[float, float]:
    """One run of ``cmd``: wall-clock and CPU (user + system) seconds."""
    start = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=ROOT)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - start
    proc.returncode = os.waitstatus_to_exitcode(status)
    if proc.returncode != 0:
        raise SystemExit(f"failed ({proc.returncode}): {' '.join(cmd)}")
    return wall, usage.ru_utime + usage.ru_stime


def best_of(cmds: dict[str, list[str]], runs: int) -> dict[str, tuple[float, float]]:
    """The fastest wall-clock and CPU time of ``runs`` runs of each command, the
    commands taken in turn in each round, so that a busy machine slows them alike."""
    best = {name: (float("inf"), float("inf")) for name in cmds}
    for _ in range(runs):
        for name, cmd in cmds.items():
            wall, cpu = timed(cmd)
            best[name] = (min(best[name][0], wall), min(best[name][1], cpu))
    return best


def import_breakdown(cmd: list[str]) -> list[tuple[str, float]]:
    """Import time (s) per top-level package a process imports (floored by subpackage):
    the sum of its modules' own times, so numpy counts as numpy whoever imports it."""
    done = subprocess.run(
        [cmd[0], "-X", "importtime", *cmd[1:]], capture_output=True, text=True, cwd=ROOT
    )
    totals: dict[str, float] = defaultdict(float)
    for line in done.stderr.splitlines():
        m = re.match(r"import time:\s+(\d+) \|\s+\d+ \| *(\S+)", line)
        if not m:
            continue
        parts = m.group(2).split(".")
        key = ".".join(parts[:2]) if parts[0] == "floored" else parts[0].lstrip("_")
        totals[key] += int(m.group(1)) / 1e6
    return sorted(totals.items(), key=lambda kv: -kv[1])


PHASES = r"""
import sys, time
t0 = time.perf_counter()
import floored.cli, floored.checks, floored.io.native, floored.pipeline, floored.registry
spent = {"start-up imports (cli, pipeline, checks, io)": time.perf_counter() - t0}

def timer(owner, name, label):
    inner = getattr(owner, name)
    def wrapped(*a, **k):
        t = time.perf_counter()
        try:
            return inner(*a, **k)
        finally:
            spent[label] = spent.get(label, 0.0) + time.perf_counter() - t
    setattr(owner, name, wrapped)

timer(floored.io.native, "load_document", "load the document")
timer(floored.registry.Registry, "discover", "discover the cues (manifests)")
timer(floored.registry.CueRecord, "load", "import the cues (first run)")
if hasattr(floored.pipeline, "_isolated_step"):  # each cue in a child process
    timer(floored.pipeline, "_isolated_step", "run + accept each cue (own process)")
timer(floored.pipeline, "_propose", "run the cues (incl. their first imports)")
timer(floored.pipeline, "_accept", "accept: solve and check (incl. scipy's import)")
timer(floored.checks, "check_plan", "  of which the plan's checks")
timer(floored.io.native, "save_document", "save (with its read-back)")
t = time.perf_counter()
floored.cli.main(sys.argv[1:])
spent["whole command (scipy and the solver imported in it)"] = time.perf_counter() - t
for k, v in spent.items():
    print(f"{k}\t{v}")
"""


def phases(cmd: list[str]) -> list[tuple[str, float]]:
    """Where one in-process ``floored optimize`` spends its time, by phase."""
    done = subprocess.run(
        [sys.executable, "-c", PHASES, *cmd[3:]], capture_output=True, text=True, cwd=ROOT
    )
    rows = [line.split("\t") for line in done.stdout.splitlines() if "\t" in line]
    return [(k, float(v)) for k, v in rows]


def report_times(cmd: list[str]) -> tuple[float, float]:
    """The optimize report's total cue time and solve time, in seconds."""
    done = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, check=True)
    for line in done.stdout.splitlines():
        if line.startswith("total"):
            ms = re.findall(r"(\d+)ms", line)
            return int(ms[0]) / 1e3, int(ms[1]) / 1e3
    return float("nan"), float("nan")


EXPORT = "floored export (load + GeoJSON)"
OPTIMIZE = "floored optimize"
EXPORT_IMPORTS = "imports of export only"
OPTIMIZE_IMPORTS = "imports of optimize only"


def breakdown(times: dict[str, tuple[float, float]]) -> list[tuple[str, float, float]]:
    """optimize's wall and CPU seconds by part, each the difference of two processes."""

    def minus(a: str, b: str) -> tuple[float, float]:
        return times[a][0] - times[b][0], times[a][1] - times[b][1]

    interpreter = "python -c pass (the interpreter)"
    rows = [
        ("the interpreter", *times[interpreter]),
        ("imports the export needs too", *minus(EXPORT_IMPORTS, interpreter)),
        ("imports only optimize needs", *minus(OPTIMIZE_IMPORTS, EXPORT_IMPORTS)),
        ("the cues' child processes (--isolate)", *minus(OPTIMIZE, f"{OPTIMIZE} --no-isolate")),
        ("the work (load, cues, solves, checks, save)", *minus(f"{OPTIMIZE} --no-isolate", OPTIMIZE_IMPORTS)),
    ]  # fmt: skip
    return rows


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=7, help="runs per process (best taken)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        cmds = commands(Path(tmp))
        cmds[EXPORT_IMPORTS] = imports_only(cmds[EXPORT], hold_collector=False)
        cmds[OPTIMIZE_IMPORTS] = imports_only(cmds[OPTIMIZE], hold_collector=True)
        times = best_of(cmds, args.runs)
        export, export_cpu = times[EXPORT]
        optimize, optimize_cpu = times[OPTIMIZE]
        load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
        print(
            f"whole processes, best of {args.runs} ({os.cpu_count()} cores, load "
            f"average {load}), {LAB.name}"
        )
        print(f"{'process':<36} {'wall s':>7} {'x export':>9} {'CPU s':>7} {'x export':>9}")
        for name, (wall, cpu) in times.items():
            print(
                f"{name:<36} {wall:>7.3f} {wall / export:>8.2f}x {cpu:>7.3f} "
                f"{cpu / export_cpu:>8.2f}x"
            )
        print()
        met_export = "met" if export < EXPORT_GOAL_S else "not met"
        met_ratio = "met" if optimize / export <= RATIO_GOAL else "not met"
        print(f"goal: export < {EXPORT_GOAL_S} s: {export:.3f} s wall, {met_export}")
        print(
            f"goal: optimize <= {RATIO_GOAL}x export: {optimize / export:.2f}x wall "
            f"({optimize_cpu / export_cpu:.2f}x CPU), {met_ratio}"
        )
        floor, floor_cpu = times[OPTIMIZE_IMPORTS]
        print(
            f"  its imports alone: {floor / export:.2f}x the export wall "
            f"({floor_cpu / export_cpu:.2f}x CPU); {RATIO_GOAL}x the export leaves "
            f"{RATIO_GOAL * export - floor:.3f} s wall for everything else"
        )
        print(f"\n{OPTIMIZE} by part (differences of the processes above):")
        print(f"  {'part':<46} {'wall s':>7} {'CPU s':>7} {'x export':>9}")
        for label, wall, cpu in breakdown(times):
            print(f"  {label:<46} {wall:>7.3f} {cpu:>7.3f} {wall / export:>8.2f}x")
        cue_s, solve_s = report_times(cmds[OPTIMIZE])
        print(
            f"\nfloored optimize, in process: cues {cue_s:.3f} s, accepting/solving {solve_s:.3f} s"
        )
        print("\nfloored optimize by phase (one run, in process after the interpreter):")
        for label, t in phases(cmds[OPTIMIZE]):
            print(f"  {label:<50} {t:>7.3f} s")
        for name in (EXPORT, OPTIMIZE):
            rows = import_breakdown(cmds[name])
            total = sum(t for _, t in rows)
            print(f"\nimports of {name} (one run, -X importtime): {total:.3f} s")
            for pkg, t in rows[:12]:
                print(f"  {pkg:<32} {t:>7.3f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
