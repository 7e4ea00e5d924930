"""``floored batch``: optimise (and export) many floors, one Dask task per floor.

The floors come from a manifest (a text file of paths, one a line, relative to the
manifest, or a JSON list of such paths) or a folder (every ``*.floored.json`` in it).
Each floor is one task, :func:`process_floor`: a top-level function of a path and a
:class:`BatchOptions`, returning a small dict (one row of the report), so it pickles to
any Dask worker. A floor that fails, fails alone: its one-line error (floored's own
:class:`~floored.errors.InputError` or :class:`~floored.errors.OutputError` message) is
its row's ``error``. A floor whose cue failed or was rolled back (``floored optimize``'s
exit 3) is ``done-with-errors``: its outputs are written, its row says why, and it is
done again by the next batch. A floor whose outputs are complete (every output file exists and
the optimised document loads) is skipped unless ``force``, so a batch that was stopped
resumes where it was.

Dask is imported only here, inside :func:`run_batch`: the rest of floored never loads it.
"""

from __future__ import annotations

import csv
import io
import json
import logging
import math
import os
import sys
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, TextIO

from floored import formats
from floored.errors import InputError, OutputError, one_line_error
from floored.io.limits import Limits

if TYPE_CHECKING:
    from floored.model import Document
    from floored.registry import Registry

EXPORT_FORMATS: tuple[str, ...] = formats.EXPORT_FORMATS
"""What ``--to`` takes (:mod:`floored.formats`, as ``floored export --to``); the PNG is
the presentation plan. imdf and osm need the floor's georef (a floor without one fails
with that message)."""
EXPORT_SUFFIXES = {"imdf": ".imdf.zip"}
"""An output's suffix where it is not ``.FORMAT`` (an IMDF archive is a ZIP)."""

REPORT_JSON = "batch-report.json"
REPORT_CSV = "batch-report.csv"
CSV_COLUMNS = ("input", "status", "seconds", "error", "landmark_p90_m", "hallway_f", "map_f")
NATIVE_SUFFIX = ".floored.json"

STATUSES = ("ok", "done-with-errors", "failed", "skipped")
"""A row's ``status``: done; done with a cue's error, outputs written (``optimize``'s
exit 3); failed, no outputs; skipped, the outputs of an earlier batch complete."""
REDONE = ("failed", "done-with-errors")
"""Statuses of the previous report whose floor the next batch does again."""


@dataclass(frozen=True)
class BatchOptions:
    """What every floor's task needs to know (picklable: it travels to the workers)."""

    outdir: str
    to: tuple[str, ...] = ()
    force: bool = False
    cues: tuple[str, ...] | None = None
    params: dict[str, dict[str, str]] = field(default_factory=dict)
    plugin_dirs: tuple[str, ...] = ()
    cue_timeout: float | None = None
    limits: Limits = field(default_factory=Limits)
    evaluate: bool = True
    """Evaluate floors that have a truth (the report's landmark p90, hallway F, map F)."""


@dataclass(frozen=True)
class Floor:
    """One input of a batch and the files it makes."""

    input: str
    """The path as the manifest or folder gave it (absolute), as the report shows it."""
    outputs: tuple[str, ...]
    """The native optimised document first, then one file per export format."""


# ---------------------------------------------------------------- the floors


def floor_stem(path: str | os.PathLike[str]) -> str:
    """``lab`` for ``lab.floored.json`` (and ``lab.json``, ``lab``): the outputs' name."""
    name = Path(path).name
    for suffix in (NATIVE_SUFFIX, ".json"):
        if name.endswith(suffix) and len(name) > len(suffix):
            return name[: -len(suffix)]
    return name


def output_paths(path: str | os.PathLike[str], options: BatchOptions) -> tuple[str, ...]:
    """Every file the floor at ``path`` makes in ``options.outdir``, the document first."""
    stem = floor_stem(path)
    outdir = Path(options.outdir)
    files = [outdir / f"{stem}{NATIVE_SUFFIX}"] + [
        outdir / f"{stem}{EXPORT_SUFFIXES.get(fmt, '.' + fmt)}" for fmt in options.to
    ]
    return tuple(str(p) for p in files)


def read_sources(source: str | os.PathLike[str]) -> list[str]:
    """The input paths named by a manifest file or a folder, absolute, in order, each
    once. Raises InputError (exit 2) for a missing or malformed manifest, or one that
    names no floor."""
    src = Path(source)
    if src.is_dir():
        paths = sorted(str(p) for p in src.glob(f"*{NATIVE_SUFFIX}") if p.is_file())
        if not paths:
            raise InputError(f"no *{NATIVE_SUFFIX} in this folder", file=str(src))
        return [str(Path(p).resolve()) for p in paths]
    try:
        text = src.read_text(encoding="utf-8")
    except OSError as exc:
        raise InputError(
            f"cannot read the manifest: {exc.strerror or exc}", file=str(src)
        ) from None
    except UnicodeDecodeError as exc:
        raise InputError(
            f"the manifest is not UTF-8 text (byte {exc.start})", file=str(src)
        ) from None
    names = _manifest_names(text, str(src))
    if not names:
        raise InputError("the manifest names no floor", file=str(src))
    base = src.resolve().parent
    seen: dict[str, None] = {}
    for name in names:
        seen.setdefault(str((base / name).resolve()), None)
    return list(seen)


def _manifest_names(text: str, file: str) -> list[str]:
    """The paths of a manifest: a JSON list of strings, or one path a line (blank lines
    and lines starting with ``#`` left out)."""
    if text.lstrip().startswith("["):
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            where = f"line {exc.lineno} column {exc.colno}"
            raise InputError(f"malformed JSON: {exc.msg}", file=file, where=where) from None
        for i, item in enumerate(data):
            if not isinstance(item, str) or not item.strip():
                raise InputError("expected a path (a non-empty string)", file=file, where=f"[{i}]")
        return [item.strip() for item in data]
    lines = (line.strip() for line in text.splitlines())
    return [line for line in lines if line and not line.startswith("#")]


def plan_floors(sources: Sequence[str], options: BatchOptions) -> list[Floor]:
    """Each source with its outputs. Raises InputError when two floors would write the
    same file, or a floor's output would replace an input."""
    floors = [Floor(src, output_paths(src, options)) for src in sources]
    owner: dict[str, str] = {}
    inputs = {os.path.normcase(os.path.abspath(s)) for s in sources}
    for floor in floors:
        for out in floor.outputs:
            key = os.path.normcase(os.path.abspath(out))
            if key in inputs:
                raise InputError(
                    "is an input of this batch; its output would replace it "
                    "(choose another -o folder)",
                    file=out,
                )
            if key in owner:
                raise InputError(
                    f"both {owner[key]} and {floor.input} would write this file "
                    "(rename one of them)",
                    file=out,
                )
            owner[key] = floor.input
    return floors


# ---------------------------------------------------------------- one floor (a task)

_REGISTRIES: dict[tuple[tuple[str, ...], float | None], Registry] = {}
"""Each worker process discovers the cues once, not once per floor."""


def _worker_registry(options: BatchOptions) -> Registry:
    from floored.pipeline import DEFAULT_CUE_TIMEOUT
    from floored.registry import Registry

    timeout = options.cue_timeout if options.cue_timeout is not None else DEFAULT_CUE_TIMEOUT
    key = (options.plugin_dirs, timeout)
    if key not in _REGISTRIES:
        folders = [p for p in os.environ.get("FLOORED_PLUGIN_PATH", "").split(os.pathsep) if p]
        _REGISTRIES[key] = Registry.discover(
            plugin_dirs=[*folders, *options.plugin_dirs], import_timeout=timeout
        )
    return _REGISTRIES[key]


def outputs_complete(outputs: Sequence[str], limits: Limits | None = None) -> bool:
    """Whether every output exists and the first (the native document) loads."""
    if not all(Path(p).is_file() for p in outputs):
        return False
    from floored.io.native import load_document

    try:
        load_document(outputs[0], limits)
    except InputError:
        return False
    return True


def process_floor(path: str, options: BatchOptions, redo: bool = False) -> dict[str, Any]:
    """Optimise the floor at ``path``, export it and evaluate it when it has a truth.

    One Dask task. Complete outputs are kept (``skipped``) unless ``options.force`` or
    ``redo`` (the floor failed, or was done with errors, in the batch before). Returns
    its report row: ``input``, ``status`` (one of :data:`STATUSES`), ``seconds``, ``error`` (one line, empty when ok), ``outputs`` and the
    evaluation's key numbers (None without a truth). Never raises for a bad floor.
    """
    start = time.perf_counter()
    row = empty_row(path)
    outputs = output_paths(path, options)
    row["outputs"] = list(outputs)
    try:
        if not (options.force or redo) and outputs_complete(outputs, options.limits):
            row["status"] = "skipped"
        else:
            row.update(_optimize_floor(path, outputs, options))
    except InputError as exc:
        row["status"], row["error"] = "failed", _naming(path, str(exc))
    except OutputError as exc:
        row["status"] = "failed"
        row["error"] = _naming(
            path, f"internal error: {exc}; nothing was written, an existing file is kept"
        )
    except Exception as exc:  # noqa: BLE001 - a bug on one floor must not end the batch
        row["status"] = "failed"
        row["error"] = _naming(path, f"internal error: {one_line_error(exc)}")
    row["seconds"] = round(time.perf_counter() - start, 3)
    return row


def _naming(path: str, message: str) -> str:
    """``message`` on one line, starting with the input's path (once)."""
    line = " ".join(message.split())
    return line if line.startswith(path) else f"{path}: {line}"


def empty_row(path: str) -> dict[str, Any]:
    """A report row with nothing known yet."""
    return {
        "input": path,
        "status": "failed",
        "seconds": 0.0,
        "error": "",
        "landmark_p90_m": None,
        "hallway_f": None,
        "map_f": None,
        "outputs": [],
    }


def _optimize_floor(path: str, outputs: Sequence[str], options: BatchOptions) -> dict[str, Any]:
    """Load, optimise, export (first) and save (last, so that a loadable document means
    the floor is done), and evaluate."""
    from floored.io.limits import using_limits
    from floored.io.native import load_document, save_document
    from floored.pipeline import DEFAULT_CUE_TIMEOUT, optimize

    timeout = options.cue_timeout if options.cue_timeout is not None else DEFAULT_CUE_TIMEOUT
    with using_limits(options.limits):
        doc = load_document(path)
        cue_ids = list(options.cues) if options.cues is not None else None
        report = optimize(
            doc, _worker_registry(options), cue_ids=cue_ids, params=options.params, timeout=timeout
        )
        for fmt, out in zip(options.to, outputs[1:]):
            _export(doc, fmt, out)
        save_document(doc, outputs[0])
        result: dict[str, Any] = {"status": "ok", "error": ""}
        if options.evaluate:
            result.update(evaluation_numbers(doc))
    if not report.ok:
        problems = [
            f"{r.cue_id}: {r.error or 'canceled'}" for r in report.runs if r.error or r.canceled
        ]
        problems += [f"not run: {why}" for why in report.not_run]
        result["status"] = "done-with-errors"
        result["error"] = _naming(
            path, "done with errors (outputs written): " + "; ".join(problems)
        )
    return result


def _export(doc: Document, fmt: str, out: str) -> None:
    if fmt == formats.GEOJSON:
        from floored.io.geojson import export_geojson

        export_geojson(doc, out)
    else:
        from floored.export import export_document

        export_document(doc, fmt, out)


def evaluation_numbers(doc: Document) -> dict[str, float | None]:
    """Landmark location p90 (m), hallway F and whole-map F of the document's current map
    against its truth; all None without a truth."""
    numbers: dict[str, float | None] = {"landmark_p90_m": None, "hallway_f": None, "map_f": None}
    if doc.truth is None:
        return numbers
    from floored.evaluate import evaluate_map
    from floored.mapping import current_map

    result = evaluate_map(current_map(doc), doc.truth)
    numbers["landmark_p90_m"] = _finite(result.location_error_m.p90)
    numbers["hallway_f"] = _finite(result.hallway.f_score)
    numbers["map_f"] = _finite(result.whole_map.f_score)
    return numbers


def _finite(value: float) -> float | None:
    return round(float(value), 4) if math.isfinite(value) else None


# ---------------------------------------------------------------- the report


@dataclass
class BatchResult:
    """Every floor's row, in the order of the manifest, and the run's totals."""

    rows: list[dict[str, Any]]
    seconds: float
    engine: str

    def count(self, status: str) -> int:
        """How many floors ended with ``status``."""
        return sum(1 for r in self.rows if r["status"] == status)

    @property
    def ok(self) -> bool:
        """Whether every floor is ok or skipped (none failed or done with errors)."""
        return self.count("failed") == 0 and self.count("done-with-errors") == 0

    def to_dict(self) -> dict[str, Any]:
        """The JSON report."""
        from floored import __version__

        return {
            "floored": __version__,
            "engine": self.engine,
            "seconds": round(self.seconds, 3),
            "floors": len(self.rows),
            "ok": self.count("ok"),
            "done_with_errors": self.count("done-with-errors"),
            "failed": self.count("failed"),
            "skipped": self.count("skipped"),
            "rows": self.rows,
        }

    def csv_text(self) -> str:
        """The CSV report: one line per floor, :data:`CSV_COLUMNS`."""
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow(CSV_COLUMNS)
        for row in self.rows:
            writer.writerow(["" if row.get(c) is None else row[c] for c in CSV_COLUMNS])
        return buffer.getvalue()

    def write(self, outdir: str | os.PathLike[str]) -> list[Path]:
        """Write ``batch-report.json`` and ``batch-report.csv`` atomically."""
        from floored.io.atomic import write_bytes_atomic

        folder = Path(outdir)
        json_path, csv_path = folder / REPORT_JSON, folder / REPORT_CSV
        data = json.dumps(self.to_dict(), indent=2, ensure_ascii=False, allow_nan=False)
        write_bytes_atomic(json_path, data.encode("utf-8") + b"\n")
        write_bytes_atomic(csv_path, self.csv_text().encode("utf-8"))
        return [json_path, csv_path]


def previous_rows(outdir: str | os.PathLike[str]) -> dict[str, dict[str, Any]]:
    """The rows of the report an earlier batch left in ``outdir``, by input (empty when
    there is none or it does not read)."""
    try:
        data = json.loads((Path(outdir) / REPORT_JSON).read_text(encoding="utf-8"))
        rows = [r for r in data["rows"] if isinstance(r, dict)]
        return {r["input"]: r for r in rows if "input" in r and "status" in r}
    except (OSError, ValueError, KeyError, TypeError):
        return {}


def _resumed(row: dict[str, Any], before: dict[str, Any] | None) -> dict[str, Any]:
    """A skipped floor keeps the evaluation of the run that made its outputs."""
    if row["status"] == "skipped" and before is not None and before["status"] in ("ok", "skipped"):
        for key in ("landmark_p90_m", "hallway_f", "map_f"):
            row[key] = before.get(key)
    return row


# ---------------------------------------------------------------- progress


class Progress:
    """A one-line progress bar on a terminal; silent when ``stream`` is not a TTY or
    ``quiet`` (``floored batch --quiet``)."""

    def __init__(
        self, total: int, stream: TextIO | None = None, width: int = 30, quiet: bool = False
    ) -> None:
        from floored.progress import is_terminal

        self.total, self.done, self.failed, self.with_errors = total, 0, 0, 0
        self.stream = stream if stream is not None else sys.stderr
        self.width = width
        self.active = not quiet and is_terminal(self.stream)
        self.start = time.perf_counter()

    def update(self, row: dict[str, Any]) -> None:
        """Count one finished floor and redraw."""
        self.done += 1
        self.failed += row["status"] == "failed"
        self.with_errors += row["status"] == "done-with-errors"
        if not self.active:
            return
        filled = self.width * self.done // max(self.total, 1)
        elapsed = time.perf_counter() - self.start
        failed = f", {self.with_errors} with errors" if self.with_errors else ""
        failed += f", {self.failed} failed" if self.failed else ""
        self.stream.write(
            f"\r[{'#' * filled}{'.' * (self.width - filled)}] {self.done}/{self.total} floors"
            f"{failed}, {elapsed:.0f} s"
        )
        self.stream.flush()

    def close(self) -> None:
        """End the bar's line."""
        if self.active:
            self.stream.write("\n")
            self.stream.flush()


# ---------------------------------------------------------------- the run


def run_batch(
    floors: Sequence[Floor],
    options: BatchOptions,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    processes: bool = True,
    progress: Progress | None = None,
) -> BatchResult:
    """Run every floor as a Dask task and write the reports into ``options.outdir``.

    ``scheduler``: the address of an existing Dask scheduler (its workers must have
    floored installed and see the same paths); else a LocalCluster of ``workers``
    single-threaded workers (processes unless ``processes`` is False), closed at the
    end.
    """
    start = time.perf_counter()
    try:
        Path(options.outdir).mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(
            f"cannot make the folder: {exc.strerror or exc}", file=options.outdir
        ) from None
    before = previous_rows(options.outdir)
    progress = progress or Progress(len(floors))
    failed_before = {f.input for f in floors if before.get(f.input, {}).get("status") in REDONE}
    with _Engine(workers, scheduler, processes) as (client, engine):
        rows = _gather(client, floors, options, failed_before, progress.update)
    progress.close()
    rows = [_resumed(row, before.get(row["input"])) for row in rows]
    result = BatchResult(rows, time.perf_counter() - start, engine)
    result.write(options.outdir)
    return result


class _Engine:
    """A Dask client on ``scheduler`` or on a new LocalCluster; closes what it opened."""

    def __init__(self, workers: int | None, scheduler: str | None, processes: bool) -> None:
        self.workers, self.scheduler, self.processes = workers, scheduler, processes
        self.cluster: Any = None
        self.client: Any = None

    def __enter__(self) -> tuple[Any, str]:
        from distributed import Client, LocalCluster

        logging.getLogger("distributed").setLevel(logging.ERROR)
        if self.scheduler:
            try:
                self.client = Client(self.scheduler, timeout="10s")
            except (OSError, TimeoutError, ValueError) as exc:
                raise InputError(
                    f"--scheduler {self.scheduler}: cannot connect: {' '.join(str(exc).split())}"
                ) from None
            return self.client, f"dask scheduler {self.scheduler}"
        n = self.workers or os.cpu_count() or 1
        self.cluster = LocalCluster(
            n_workers=n,
            threads_per_worker=1,
            processes=self.processes,
            dashboard_address=":0",  # any free port: never a clash with another cluster
            silence_logs=logging.ERROR,
        )
        self.client = Client(self.cluster)
        kind = "process" if self.processes else "thread"
        kind += ("es" if self.processes else "s") if n > 1 else ""
        return self.client, f"dask LocalCluster, {n} worker {kind}"

    def __exit__(self, *exc: object) -> None:
        if self.client is not None:
            self.client.close()
        if self.cluster is not None:
            self.cluster.close()


def _gather(
    client: Any,
    floors: Sequence[Floor],
    options: BatchOptions,
    redo: set[str],
    on_row: Callable[[dict[str, Any]], None],
) -> list[dict[str, Any]]:
    """Submit one task per floor; return the rows in the floors' order. The floors in
    ``redo`` are done again even when their outputs are complete (a floor done with
    errors has them). A task that the engine itself loses (a worker killed by a
    segfault) is a failed row too."""
    import uuid

    from distributed import as_completed

    token = uuid.uuid4().hex[:12]  # a shared scheduler may run other batches too
    futures = [
        client.submit(
            process_floor,
            f.input,
            options,
            f.input in redo,
            key=f"floored-batch-{token}-{i}",
            pure=False,
        )
        for i, f in enumerate(floors)
    ]
    index = {fut.key: i for i, fut in enumerate(futures)}
    rows: list[dict[str, Any] | None] = [None] * len(floors)
    for fut in as_completed(futures):
        i = index[fut.key]
        try:
            row = fut.result()
        except Exception as exc:  # noqa: BLE001 - the engine lost the task
            row = empty_row(floors[i].input)
            row["outputs"] = list(floors[i].outputs)
            row["error"] = _naming(
                floors[i].input, f"the task failed on its worker: {type(exc).__name__}: {exc}"
            )
        rows[i] = row
        on_row(row)
        fut.release()
    return [r for r in rows if r is not None]


def parse_formats(text: str | None) -> tuple[str, ...]:
    """``--to geojson,dxf`` as ``("geojson", "dxf")``; InputError for an unknown one."""
    if not text:
        return ()
    formats = [f.strip().lower() for f in text.split(",") if f.strip()]
    for fmt in formats:
        if fmt not in EXPORT_FORMATS:
            raise InputError(f"--to: unknown format {fmt!r} (use {', '.join(EXPORT_FORMATS)})")
    return tuple(dict.fromkeys(formats))


def summary(result: BatchResult, outdir: str | os.PathLike[str]) -> str:
    """The line printed at the end of a batch."""
    errors = result.count("done-with-errors")
    with_errors = f"{errors} done with errors, " if errors else ""
    return (
        f"batch: {len(result.rows)} floors, {result.count('ok')} ok, {with_errors}"
        f"{result.count('failed')} failed, {result.count('skipped')} skipped in "
        f"{result.seconds:.1f} s ({result.engine}); report {Path(outdir) / REPORT_JSON}"
    )


def failures(rows: Iterable[dict[str, Any]]) -> list[str]:
    """One line per failed floor."""
    return [r["error"] or f"{r['input']}: failed" for r in rows if r["status"] == "failed"]


def problem_lines(result: BatchResult) -> list[str]:
    """What ``floored batch`` prints on standard error when a floor failed or was done
    with errors: one line per such floor, then the exit-status line."""
    lines = [f"floored: failed: {line}" for line in failures(result.rows)]
    lines += [
        f"floored: {r['error'] or r['input'] + ': done with errors'}"
        for r in result.rows
        if r["status"] == "done-with-errors"
    ]
    failed, errors = result.count("failed"), result.count("done-with-errors")
    parts = [f"{failed} failed"] if failed else []
    parts += [f"{errors} done with errors (outputs written)"] if errors else []
    lines.append(
        f"floored: done with errors: {' and '.join(parts)} of {len(result.rows)} floors "
        "(see the report); exit status 3"
    )
    return lines
