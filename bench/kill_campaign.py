"""Kill floored at random moments while it writes over an existing output, and check
that the output is never corrupt and no temporary file outlives the next start.

Run: ``python bench/kill_campaign.py [--trials 1000] [--commands optimize,save,...]
[--sigterm 0.25] [--seed 1] [--budget-minutes M] [--json FILE]``. The trials are shared
out among the commands (optimize 0.7 shares, each other 1: a whole optimize costs about
three exports), interleaved, so a run stopped by ``--budget-minutes`` is still even; the
table so far is printed to standard error every 100 trials. About 1.5 s a trial on an
idle 2-core machine (a process start, imports included, for each):

- ``optimize``: ``floored optimize lab -o OUT`` over an existing OUT, killed at a moment
  drawn uniformly over the whole run (imports, cues, solves, the save);
- ``save``: the same command, the editor-free save path, killed while it writes: once
  its temporary file appears, after a delay drawn uniformly over the write's measured
  duration;
- ``export FORMAT`` for every format ``floored export --to`` lists (PNG twice: the
  plan and the occupancy map with its world file and YAML), over existing outputs,
  half the trials killed uniformly over the run and half while writing.

Each trial sends kill -9 (SIGKILL) or, with probability ``--sigterm``, SIGTERM. The old
outputs, made once from another document so that old and new differ, are put back
before each trial. After it, every output must be the old file byte for byte or a
complete new one that an independent reader parses (native: floored's own loader; DXF:
ezdxf; PNG: Pillow; SVG: ``xml.etree``; GeoJSON: ``json`` and shapely; the world file
and the YAML by their own rules); anything else is *corrupt*. A multi-file output (the
occupancy map's PNG, world file and YAML) is *mixed* when its files are each whole but
some old and some new: a kill -9 in the instant between their renames, which no
writer of several files can rule out (a rename is atomic per file); the next start
must then leave them all new, or the trial is corrupt. Temporaries (``.NAME.*.tmp``) left by the kill are counted;
then "the next start", the same command run to the end, must remove them (floored
removes the stale temporaries of the target it writes: see
``floored.io.atomic.remove_stale_temporaries``); those still there are *left after the
next start*. Prints a markdown table per command and signal.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ElementTree
import zipfile
from dataclasses import asdict, dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
LAB = ROOT / "resources" / "lab.floored.json"
GEOREF = "--georef=52.52,13.405,0"
"""For formats that need a place on Earth (indoor maps)."""


# ---------------------------------------------------------------- readers


def check_native(path: Path) -> None:
    from floored.io.native import load_document

    load_document(path)


def check_dxf(path: Path) -> None:
    import ezdxf

    ezdxf.readfile(path)


def check_png(path: Path) -> None:
    from PIL import Image

    with Image.open(path) as image:
        image.load()


def check_svg(path: Path) -> None:
    root = ElementTree.parse(path).getroot()
    if not root.tag.endswith("svg"):
        raise ValueError(f"root element {root.tag}")


def check_geojson(path: Path) -> None:
    from shapely.geometry import shape

    data = json.loads(path.read_text(encoding="utf-8"))
    for feature in data["features"]:
        if feature.get("geometry") is not None:
            shape(feature["geometry"])


def check_world_file(path: Path) -> None:
    values = [float(v) for v in path.read_text(encoding="ascii").split()]
    if len(values) != 6:
        raise ValueError(f"{len(values)} numbers, not 6")


def check_yaml(path: Path) -> None:
    import yaml

    data = yaml.safe_load(path.read_text(encoding="ascii"))
    for key in ("image", "resolution", "origin", "mode"):
        if key not in data:
            raise ValueError(f"no {key}")


def check_gpkg(path: Path) -> None:
    import sqlite3

    with contextlib.closing(sqlite3.connect(f"file:{path}?mode=ro", uri=True)) as db:
        if db.execute("PRAGMA integrity_check").fetchone()[0] != "ok":
            raise ValueError("integrity check failed")
        for (table,) in db.execute("SELECT table_name FROM gpkg_contents").fetchall():
            db.execute(f'SELECT COUNT(*) FROM "{table}"').fetchone()


def check_any(path: Path) -> None:
    """A format this campaign has no reader of its own for: by its first bytes."""
    head = path.read_bytes()[:4]
    if head.startswith(b"PK"):
        with zipfile.ZipFile(path) as archive:
            if archive.testzip() is not None:
                raise ValueError("a bad member")
    elif head.lstrip().startswith(b"<"):
        ElementTree.parse(path)
    else:
        json.loads(path.read_text(encoding="utf-8"))


READERS = {
    ".floored.json": check_native,
    ".dxf": check_dxf,
    ".png": check_png,
    ".svg": check_svg,
    ".geojson": check_geojson,
    ".gpkg": check_gpkg,
    ".pgw": check_world_file,
    ".yaml": check_yaml,
}


def reader_for(path: Path):  # noqa: ANN201 - a checker function
    for suffix, check in READERS.items():
        if path.name.endswith(suffix):
            return check
    return check_any


def classify(path: Path, old: bytes | None) -> str:
    """``old`` (byte for byte), ``new`` (parses), ``missing`` or ``corrupt``."""
    if not path.exists():
        return "missing"
    data = path.read_bytes()
    if old is not None and data == old:
        return "old"
    try:
        reader_for(path)(path)
    except Exception:  # noqa: BLE001 - any reader's failure means corrupt
        return "corrupt"
    return "new"


# ---------------------------------------------------------------- commands


@dataclass
class Command:
    """One command of the campaign: its arguments and the files it writes."""

    name: str
    args: list[str]
    outputs: list[Path]
    modes: tuple[str, ...]
    """``uniform`` (any moment of the run) and/or ``write`` (while it writes)."""
    old_args: list[str] = field(default_factory=list)
    """The command that makes the old outputs (another document, so old != new)."""
    old: dict[Path, bytes] = field(default_factory=dict)
    seconds: float = 0.0
    """One whole run, measured."""
    write_seconds: float = 0.0
    """How long its temporaries exist (from the first one's appearance to the rename)."""
    weight: float = 1.0
    """Its share of the trials, relative to the others'."""


def floored_cmd(*args: str) -> list[str]:
    return [sys.executable, "-m", "floored", *args]


def export_formats() -> list[str]:
    """What ``floored export --to`` takes, from floored's own parser."""
    from floored.cli import build_parser

    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")  # noqa: SLF001
    export = sub.choices["export"]  # type: ignore[index]
    to = next(a for a in export._actions if a.dest == "to")  # noqa: SLF001
    return list(to.choices)  # type: ignore[arg-type]


def build_commands(work: Path, quick: bool = False) -> dict[str, Command]:
    """Every command of the campaign, writing into ``work``. The exports read the
    optimised lab (made here) and their old outputs are the raw lab's exports; ``quick``
    (for the test suite) exports the raw lab instead, over old outputs made with another
    margin (PNG, SVG) or in WGS 84 (GeoJSON)."""
    opt = work / "lab-opt.floored.json"
    if quick:
        opt = LAB
    else:
        subprocess.run(
            floored_cmd("optimize", str(LAB), "-o", str(opt)), check=False, capture_output=True
        )
    out = work / "out.floored.json"
    commands = {
        "optimize": Command(
            "optimize", ["optimize", str(LAB), "-o", str(out)], [out], ("uniform",), weight=0.7
        ),
        "save": Command("save", ["optimize", str(LAB), "-o", str(out)], [out], ("write",)),
    }
    for c in commands.values():
        c.old_args = ["__copy__", str(LAB), str(out)]  # the raw lab: a different document
    suffix = {"dxf": ".dxf", "png": ".png", "svg": ".svg", "geojson": ".geojson"}
    suffix.update({"gpkg": ".gpkg", "imdf": ".zip", "osm": ".osm"})
    local = {"dxf", "png", "svg", "geojson", "gpkg"}  # need no georef
    for fmt in export_formats():
        styles = ["plan", "occupancy"] if fmt == "png" else ["plan"]
        for style in styles:
            name = f"export {fmt}" + (f" {style}" if fmt == "png" else "")
            target = work / f"{name.replace(' ', '-')}{suffix.get(fmt, '.' + fmt)}"
            extra = ["--style", style] if fmt == "png" else []
            if fmt not in local:
                extra.append(GEOREF)
            outputs = [target]
            if style == "occupancy":
                outputs += [target.with_suffix(".pgw"), target.with_suffix(".yaml")]
            args = ["export", str(opt), "--to", fmt, "-o", str(target), *extra]
            old_args = ["export", str(LAB), "--to", fmt, "-o", str(target), *extra]
            if quick:
                old_args.extend(["--margin", "4"] if fmt in ("png", "svg") else [GEOREF])
            commands[name] = Command(name, args, outputs, ("uniform", "write"), old_args)
    return commands


def prepare(command: Command, timing_runs: int = 2) -> None:
    """Make the old outputs once and time whole runs (and their writes)."""
    if command.old_args[0] == "__copy__":
        shutil.copyfile(command.old_args[1], command.old_args[2])
    else:
        subprocess.run(floored_cmd(*command.old_args), check=True, capture_output=True)
    command.old = {p: p.read_bytes() for p in command.outputs}
    runs = [timed_run(command) for _ in range(timing_runs)]
    command.seconds = max(r[0] for r in runs)
    command.write_seconds = max(r[1] for r in runs)
    restore(command)


def temporaries(command: Command) -> set[Path]:
    """floored's temporaries of the command's outputs (and nothing else)."""
    folder = command.outputs[0].parent
    prefixes = tuple(f".{out.name}." for out in command.outputs)
    return {
        folder / name
        for name in os.listdir(folder)
        if name.endswith(".tmp") and name.startswith(prefixes)
    }


def restore(command: Command) -> None:
    for path, data in command.old.items():
        path.write_bytes(data)


def timed_run(command: Command) -> tuple[float, float]:
    """One whole run: its seconds, and how long its temporaries existed."""
    start = time.perf_counter()
    proc = subprocess.Popen(
        floored_cmd(*command.args), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE
    )
    first = last = None
    while proc.poll() is None:
        if temporaries(command):
            now = time.perf_counter()
            first, last = first or now, now
        time.sleep(0.001)
    end = time.perf_counter()
    if proc.returncode not in (0, 3):  # 3: a plugin failed; the output is written
        raise SystemExit(f"{command.name}: exit {proc.returncode}: {proc.stderr.read()!r}")
    return end - start, (last - first) if first is not None and last is not None else 0.0


# ---------------------------------------------------------------- trials


@dataclass
class Tally:
    """What the trials of one command and one signal found."""

    trials: int = 0
    killed_while_writing: int = 0
    """Trials in which a temporary existed when the signal was sent."""
    finished_first: int = 0
    """Trials in which the command ended before the signal (nothing to kill)."""
    new: int = 0
    old: int = 0
    mixed: int = 0
    """Trials whose multi-file output was left each file whole, some old and some new (a
    kill between the renames), and all new after the next start."""
    corrupt: int = 0
    left_by_kill: int = 0
    """Trials after which a temporary was left beside the output."""
    left_after_next_start: int = 0
    """Temporaries still there after the next whole run of the command."""
    corrupt_examples: list[str] = field(default_factory=list)


def trial(command: Command, mode: str, sig: int, rng: random.Random, tally: Tally) -> None:
    """Run the command, send ``sig`` at a random moment, and check what is left."""
    restore(command)
    tally.trials += 1
    proc = subprocess.Popen(
        floored_cmd(*command.args), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    start = time.perf_counter()
    if mode == "uniform":
        delay = start + rng.uniform(0.0, command.seconds) - time.perf_counter()
        with contextlib.suppress(subprocess.TimeoutExpired):
            proc.wait(timeout=max(0.0, delay))
    else:  # while writing: wait for the temporary, then a random part of the write
        while proc.poll() is None and not temporaries(command):
            time.sleep(0.001)
        deadline = time.perf_counter() + rng.uniform(0.0, command.write_seconds)
        while proc.poll() is None and time.perf_counter() < deadline:
            time.sleep(0.001)
    if proc.poll() is None:
        writing = bool(temporaries(command))
        proc.send_signal(sig)
        tally.killed_while_writing += writing
    else:
        tally.finished_first += 1
    try:
        proc.wait(timeout=60)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
    states = [classify(p, command.old[p]) for p in command.outputs]
    whole = set(states) <= {"old"} or set(states) <= {"new"}
    left = temporaries(command)
    next_started = False
    if "corrupt" in states or "missing" in states:
        tally.corrupt += 1
        tally.corrupt_examples.append(
            f"{mode} {sig}: {dict(zip(map(str, command.outputs), states))}"
        )
    elif not whole:
        timed_run(command)  # the next start, over the mixed outputs as they are
        next_started = True
        after = [classify(p, command.old[p]) for p in command.outputs]
        if set(after) == {"new"} and sig == signal.SIGKILL:
            tally.mixed += 1
        else:
            tally.corrupt += 1
            tally.corrupt_examples.append(
                f"{mode} {sig}: {dict(zip(map(str, command.outputs), states))}, then {after}"
            )
    elif set(states) == {"new"}:
        tally.new += 1
    else:
        tally.old += 1
    if left:
        tally.left_by_kill += 1
        if not next_started:
            restore(command)
            timed_run(command)  # the next start
        tally.left_after_next_start += len(left & temporaries(command))
        for p in temporaries(command):  # should be none; the next trial starts clean
            p.unlink()


def shares(commands: dict[str, Command], trials: int) -> list[str]:
    """``trials`` command names, interleaved, each command's count in proportion to its
    weight (a whole optimize costs about three exports)."""
    total = sum(c.weight for c in commands.values())
    counts = {n: int(trials * c.weight / total) for n, c in commands.items()}
    for n in list(commands)[: trials - sum(counts.values())]:
        counts[n] += 1
    order: list[str] = []
    while len(order) < trials:
        for n in commands:
            if counts[n]:
                order.append(n)
                counts[n] -= 1
    return order


def run_campaign(
    trials: int,
    names: list[str] | None = None,
    sigterm: float = 0.25,
    seed: int = 1,
    timing_runs: int = 2,
    quick: bool = False,
    budget_s: float | None = None,
) -> dict[str, dict[str, Tally]]:
    """The campaign: ``trials`` shared among the commands; {command: {signal: Tally}}.
    ``budget_s``: stop starting trials after that many seconds (the table then counts
    the trials done; the commands' shares stay even, as they are interleaved)."""
    began = time.perf_counter()
    rng = random.Random(seed)
    with tempfile.TemporaryDirectory(prefix="floored-kill-") as tmp:
        commands = build_commands(Path(tmp), quick)
        if names:
            unknown = set(names) - set(commands)
            if unknown:
                raise SystemExit(f"unknown command {sorted(unknown)} (known: {sorted(commands)})")
            commands = {n: commands[n] for n in names}
        for c in commands.values():
            prepare(c, timing_runs)
            print(
                f"{c.name}: run {c.seconds:.2f} s, write {c.write_seconds * 1000:.0f} ms",
                file=sys.stderr,
                flush=True,
            )
        result: dict[str, dict[str, Tally]] = {
            n: {"SIGKILL": Tally(), "SIGTERM": Tally()} for n in commands
        }
        order = shares(commands, trials)
        seen: dict[str, int] = {}
        for i, name in enumerate(order):
            c = commands[name]
            seen[name] = seen.get(name, 0) + 1
            mode = c.modes[seen[name] % len(c.modes)]
            sig = signal.SIGTERM if rng.random() < sigterm else signal.SIGKILL
            trial(c, mode, sig, rng, result[name][sig.name])
            if (i + 1) % 50 == 0:
                print(f"{i + 1}/{len(order)} trials", file=sys.stderr, flush=True)
            if (i + 1) % 100 == 0:
                print(table(result), file=sys.stderr, flush=True)
            if budget_s is not None and time.perf_counter() - began > budget_s:
                print(f"time budget reached after {i + 1} trials", file=sys.stderr)
                break
    return result


def table(result: dict[str, dict[str, Tally]]) -> str:
    lines = [
        "| command | signal | trials | killed while writing | ended first | new | old "
        "| mixed, then new | corrupt | temporaries left by the kill | left after the next start |",
        "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    total = Tally()
    for name, by_signal in result.items():
        for sig, t in by_signal.items():
            if not t.trials:
                continue
            lines.append(
                f"| {name} | {sig} | {t.trials} | {t.killed_while_writing} | {t.finished_first} "
                f"| {t.new} | {t.old} | {t.mixed} | {t.corrupt} | {t.left_by_kill} "
                f"| {t.left_after_next_start} |"
            )
            for key in asdict(total):
                if key != "corrupt_examples":
                    setattr(total, key, getattr(total, key) + getattr(t, key))
    lines.append(
        f"| **all** | | {total.trials} | {total.killed_while_writing} | {total.finished_first} "
        f"| {total.new} | {total.old} | {total.mixed} | {total.corrupt} | {total.left_by_kill} "
        f"| {total.left_after_next_start} |"
    )
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=1000)
    parser.add_argument("--commands", help="comma-separated (default: all)")
    parser.add_argument("--sigterm", type=float, default=0.25, help="share of SIGTERM trials")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--json", metavar="FILE", help="also write the tallies as JSON")
    parser.add_argument(
        "--budget-minutes", type=float, help="start no trial after this many minutes"
    )
    args = parser.parse_args()
    names = [n.strip() for n in args.commands.split(",")] if args.commands else None
    start = time.perf_counter()
    budget = args.budget_minutes * 60 if args.budget_minutes else None
    result = run_campaign(args.trials, names, args.sigterm, args.seed, budget_s=budget)
    print(table(result))
    done = sum(t.trials for b in result.values() for t in b.values())
    print(f"\n{done} trials in {time.perf_counter() - start:.0f} s")
    for name, by_signal in result.items():
        for sig, t in by_signal.items():
            for example in t.corrupt_examples[:3]:
                print(f"corrupt: {name} {sig} {example}")
    if args.json:
        data = {n: {s: asdict(t) for s, t in b.items()} for n, b in result.items()}
        Path(args.json).write_text(json.dumps(data, indent=2))


if __name__ == "__main__":
    main()
