"""The command line (FORMAT.md section 3).

Exit status: 0 done; 2 bad input or usage, one line on standard error naming the file
and the place in it; 1 an internal error (a bug: one line, and the traceback only when
FLOORED_DEBUG is set); 3 (``optimize``, an addition to FORMAT.md) done with errors: a
cue failed or had its fixes rolled back, and OUT and the report were still written.
Every output file is written atomically, so a failed command leaves none behind.
"""

from __future__ import annotations

import argparse
import contextlib
import gc
import json
import os
import sys
import traceback
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from floored import __version__
from floored.errors import InputError, OutputError
from floored.formats import ALL_STYLES, EXPORT_FORMATS, GEOJSON, GEOREF_REQUIRED

if TYPE_CHECKING:
    from floored.model import Document

EXIT_OK, EXIT_INTERNAL, EXIT_INPUT = 0, 1, 2
EXIT_DONE_WITH_ERRORS = 3
"""optimize: OUT written, but a cue failed or had its fixes rolled back (see the report)."""


class _Parser(argparse.ArgumentParser):
    """An argparse parser whose usage errors are one line and exit 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        raise _UsageError(f"{self.prog}: {message} (see '{self.prog} --help')")


class _UsageError(Exception):
    pass


def _examples(*lines: str) -> str:
    return "example:\n" + "\n".join(f"  {line}" for line in lines)


DEFERRED_MODULES = ("numpy.f2py", "numpy.testing")
"""numpy submodules floored never uses that scipy's import would execute: its array-API
layer (``scipy._lib.array_api_compat``) reads every attribute of numpy, which imports
each of numpy's lazy submodules; numpy.f2py (a Fortran wrapper generator, with
charset_normalizer) and numpy.testing (with unittest) cost about 0.15 s of every
``floored optimize``. Deferred, they are executed only when something uses them."""


def defer_unused_imports(names: Sequence[str] = DEFERRED_MODULES) -> list[str]:
    """Make each of ``names`` not imported yet a lazy module (:class:`importlib.util.
    LazyLoader`): importing it, or reading it as its package's attribute, is free, and
    its code runs on the first use of one of its attributes, as Python's lazy imports
    do. Returns the names deferred; a module that cannot be found is left alone."""
    import importlib.util

    deferred = []
    for name in names:
        if name in sys.modules:
            continue
        try:
            spec = importlib.util.find_spec(name)
        except (ImportError, ValueError):
            continue
        if spec is None or spec.loader is None or not hasattr(spec.loader, "exec_module"):
            continue
        spec.loader = importlib.util.LazyLoader(spec.loader)
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module
        spec.loader.exec_module(module)
        parent, _, child = name.rpartition(".")
        if parent in sys.modules:
            setattr(sys.modules[parent], child, module)
        deferred.append(name)
    return deferred


# ---------------------------------------------------------------- commands


def cmd_simulate(args: argparse.Namespace) -> int:
    """Write a simulated crowdsourced input, with its truth."""
    from floored.io.native import load_document, parse_document, save_document
    from floored.sim.buildings import BUILDINGS
    from floored.sim.simulate import simulate

    if args.building in BUILDINGS:
        truth_doc = BUILDINGS[args.building]()
    else:
        if not Path(args.building).exists():
            names = ", ".join(sorted(BUILDINGS))
            raise InputError(
                f"no such building or file (built-in buildings: {names})", file=args.building
            )
        source = load_document(args.building)
        if source.truth is None:
            raise InputError(
                "a building FILE needs a 'truth' section", file=args.building, where="truth"
            )
        from floored.io.native import document_to_dict

        truth_doc = document_to_dict(source)
    if args.particles < 1:
        raise InputError("--particles must be at least 1")
    doc = parse_document(simulate(truth_doc, seed=args.seed, n_particles=args.particles))
    save_document(doc, args.output)
    print(
        f"wrote {args.output}: {len(doc.landmarks)} landmarks x {args.particles} samples, "
        f"{len(doc.traces)} traces (seed {args.seed})"
    )
    return EXIT_OK


def cmd_evaluate(args: argparse.Namespace) -> int:
    """Compare the current map with the truth."""
    from floored.evaluate import evaluate_map, require_truth
    from floored.io.native import load_document
    from floored.mapping import build_uncorrected_map, current_map
    from floored.report import format_evaluation

    doc = load_document(args.doc)
    truth_doc = load_document(args.truth) if args.truth else None
    truth = require_truth(doc, truth_doc, args.doc)
    floor_map = current_map(doc)
    result = evaluate_map(floor_map, truth)
    before = None
    if floor_map.source != "uncorrected" and (args.plot or not args.json):
        before = evaluate_map(build_uncorrected_map(doc), truth)
    _progress_done()
    if args.plot:
        from floored.plots import plot_error_cdfs

        curves = {floor_map.source: result}
        if before is not None:
            curves = {"uncorrected": before, **curves}
        plot_error_cdfs(curves, args.plot, title=doc.name or Path(args.doc).name)
    if args.json:
        print(json.dumps(result.to_dict(), indent=2))
    elif before is not None:
        from floored.report import format_comparison

        print(format_comparison(before, result, title=f"{doc.name or args.doc}: before and after"))
    else:
        print(format_evaluation(result, title=f"{doc.name or args.doc} ({floor_map.source} map)"))
    return EXIT_OK


def cmd_export(args: argparse.Namespace) -> int:
    """Export the current map."""
    from floored.io.native import load_document

    if args.resolution <= 0:
        raise InputError("--resolution must be > 0 (metres per pixel)")
    from floored.export.sheet import parse_scale
    from floored.export.walls import check_thickness

    check_thickness(args.wall_thickness)  # bad DXF options fail before any reading
    parse_scale(args.scale)
    georef = None
    if args.georef is not None:
        from floored.io.geojson import parse_georef

        georef = parse_georef(args.georef)
    doc = load_document(args.doc)
    if georef is not None:
        doc.georef = georef  # overrides the document's own, for this export only
    _refuse_overwrite(args)
    try:
        written = _export(args, doc)
    except InputError as exc:
        if exc.where == "georef":  # say whose georef: the option's or the file's
            if args.georef is not None:
                exc.where = f"--georef {args.georef}"
            else:
                exc.in_file(args.doc)
        raise
    _progress_done()
    print("wrote " + ", ".join(str(p) for p in written))
    return EXIT_OK


def _export(args: argparse.Namespace, doc: Document) -> list[Path]:
    """Write the export that ``args`` asks for; the files written."""
    if args.to == GEOJSON:
        from floored.io.geojson import export_geojson

        export_geojson(doc, args.output)
        return [Path(args.output)]
    from floored.export import export_document

    return export_document(
        doc,
        args.to,
        args.output,
        style=args.style,
        resolution=args.resolution,
        margin=args.margin,
        robot_radius=args.robot_radius,
        wall_thickness=args.wall_thickness,
        scale=args.scale,
    )


def _refuse_overwrite(args: argparse.Namespace) -> None:
    """An export never replaces its input or another floored document, unless --force."""
    from floored.export.guard import check_export_target

    check_export_target(args.doc, args.output, args.to, args.style, force=args.force)


def _registry(args: argparse.Namespace):  # noqa: ANN202 - imported lazily
    from floored.registry import Registry

    folders = [p for p in os.environ.get("FLOORED_PLUGIN_PATH", "").split(os.pathsep) if p]
    return Registry.discover(
        plugin_dirs=[*folders, *(args.plugins or [])], import_timeout=_cue_timeout(args)
    )


def _cue_timeout(args: argparse.Namespace) -> float:
    """--cue-timeout, checked (the default where a command has no such option)."""
    from floored.pipeline import DEFAULT_CUE_TIMEOUT

    seconds = getattr(args, "cue_timeout", None)
    if seconds is None:
        return DEFAULT_CUE_TIMEOUT
    if not (0 < seconds < float("inf")):
        raise InputError(f"--cue-timeout: expected a positive number of seconds, got {seconds}")
    return seconds


def _parse_sets(items: list[str]) -> dict[str, dict[str, str]]:
    out: dict[str, dict[str, str]] = {}
    for item in items:
        name, sep, value = item.partition("=")
        cue, dot, param = name.partition(".")
        if not sep or not dot or not cue or not param:
            raise InputError(f"--set {item!r}: expected CUE.PARAM=VALUE")
        out.setdefault(cue, {})[param] = value
    return out


def cmd_optimize(args: argparse.Namespace) -> int:
    """Run the structure cues headless and write the optimised document."""
    with _startup_without_collector() as started:
        from floored.io.native import load_document, save_document

        doc = load_document(args.doc)  # first: a bad or too large document fails at once
        # The pipeline and the solver stack (scipy, OpenCV) every run needs, imported now,
        # in this process: each cue's child process (--isolate) starts with them loaded.
        import floored.adjust.engine  # noqa: F401
        import floored.checks  # noqa: F401
        from floored.pipeline import optimize

        started()  # plugins are imported with the collector on: their code is not ours
        registry, cue_ids, sets = _optimize_inputs(args)
        report = optimize(
            doc,
            registry,
            cue_ids=cue_ids,
            params=sets,
            timeout=_cue_timeout(args),
            feedback=_progress_feedback(),
            isolate=args.isolate,
        )
        save_document(doc, args.output)
    _progress_done()
    print(report.table())
    print(f"wrote {args.output}")
    if not report.ok:
        print("floored: done with errors (see the report); exit status 3", file=sys.stderr)
        return EXIT_DONE_WITH_ERRORS
    return EXIT_OK


def _optimize_inputs(args: argparse.Namespace):  # noqa: ANN202 - a Registry, imported lazily
    """optimize's registry, --cues (None: all) and --set values, checked against the
    cues' manifests (no cue is imported)."""
    from floored.cues.options import check_values

    registry = _registry(args)
    loaded = {r.id: r for r in registry.loaded()}
    cue_ids = None
    if args.cues:
        cue_ids = [c.strip() for c in args.cues.split(",") if c.strip()]
        unknown = [c for c in cue_ids if c not in loaded]
        if unknown:
            raise InputError(
                f"--cues: unknown cue {unknown[0]!r} (loaded: {', '.join(loaded) or 'none'})"
            )
    sets = _parse_sets(args.set or [])
    for cue_id, values in sets.items():
        if cue_id not in loaded:
            raise InputError(f"--set: unknown cue {cue_id!r} (loaded: {', '.join(loaded)})")
        check_values(loaded[cue_id].options, values, cue_id)  # from the manifest: no import
    return registry, cue_ids, sets


@contextlib.contextmanager
def _startup_without_collector() -> Iterator[Callable[[], None]]:
    """Hold Python's cyclic garbage collector while a command imports its modules and
    reads its input, until it calls the function this yields.

    Imports make long-lived objects only (modules, functions, classes), yet each
    700 of them set off a collection over ever more objects: some 15 passes, about
    0.05-0.1 s of ``floored optimize``'s imports of scipy, for no garbage. floored's own
    imports only: a plugin's import may be anything, and runs with the collector on.
    Once started, what was made is frozen out of later passes (:func:`gc.freeze`, as
    after a server's start-up), and the collector runs as usual; at the end of the
    command it is as it was before (unfrozen, on or off)."""
    enabled, frozen = gc.isenabled(), gc.get_freeze_count() > 0
    gc.disable()
    done = False

    def started() -> None:
        nonlocal done
        if not done:
            done = True
            if not frozen:
                gc.freeze()
            if enabled:
                gc.enable()

    try:
        yield started
    finally:
        started()
        if not frozen:
            gc.unfreeze()


def cmd_plugins(args: argparse.Namespace) -> int:
    """List every registered cue and whether it loaded."""
    registry = _registry(args)
    rows = [("id", "name", "version", "origin", "status", "error")]
    for r in sorted(registry.records, key=lambda r: (not r.loaded, r.id)):
        rows.append((r.id, r.name, r.version, r.origin, r.status, r.error or r.note))
    widths = [max(len(row[i]) for row in rows) for i in range(5)]
    for row in rows:
        print("  ".join(cell.ljust(widths[i]) for i, cell in enumerate(row[:5])) + "  " + row[5])
    if args.params:
        for r in registry.loaded():  # the options come from the manifests: no import
            print(f"\n{r.id}: {r.name}")
            for spec in r.options:
                print(f"  --set {r.id}.{spec.describe()}")
    return EXIT_OK


def cmd_batch(args: argparse.Namespace) -> int:
    """Optimise (and export) many floors on Dask; exit 3 when any floor failed."""
    from floored import batch

    if args.workers is not None and args.workers < 1:
        raise InputError(f"--workers must be at least 1, not {args.workers}")
    outdir = Path(args.output)
    if outdir.exists() and not outdir.is_dir():
        raise InputError("-o must be a folder, and this is a file", file=str(outdir))
    from floored.cues.options import check_values

    registry = _registry(args)
    loaded = {r.id: r for r in registry.loaded()}
    cue_ids = [c.strip() for c in args.cues.split(",") if c.strip()] if args.cues else None
    unknown = [c for c in cue_ids or [] if c not in loaded]
    if unknown:
        raise InputError(f"--cues: unknown cue {unknown[0]!r} (loaded: {', '.join(loaded)})")
    sets = _parse_sets(args.set or [])
    for cue_id, values in sets.items():
        if cue_id not in loaded:
            raise InputError(f"--set: unknown cue {cue_id!r} (loaded: {', '.join(loaded)})")
        check_values(loaded[cue_id].options, values, cue_id)  # from the manifest: no import
    options = batch.BatchOptions(
        outdir=str(outdir.resolve()),
        to=batch.parse_formats(args.to),
        force=args.force,
        cues=tuple(cue_ids) if cue_ids is not None else None,
        params=sets,
        plugin_dirs=tuple(str(Path(p).resolve()) for p in args.plugins or ()),
        cue_timeout=_cue_timeout(args),
        limits=_limits(args),
        evaluate=not args.no_evaluate,
    )
    floors = batch.plan_floors(batch.read_sources(args.source), options)
    _progress_done()  # the batch draws its own bar, per floor
    progress = batch.Progress(len(floors), quiet=args.quiet)
    result = batch.run_batch(
        floors, options, workers=args.workers, scheduler=args.scheduler, progress=progress
    )
    print(batch.summary(result, outdir))
    if not result.ok:  # a floor failed, or was done with errors (its outputs written)
        print("\n".join(batch.problem_lines(result)), file=sys.stderr)
        return EXIT_DONE_WITH_ERRORS
    return EXIT_OK


def cmd_gui(args: argparse.Namespace) -> int:
    """Open the editor on DOC, or on the bundled sample floor."""
    from floored.io.native import load_document

    doc = load_document(args.doc) if args.doc else None  # a bad file: one line, exit 2
    registry = _registry(args) if getattr(args, "plugins", None) else None
    from floored.app import run_gui

    return run_gui(doc, args.doc, registry=registry)


COMMANDS: dict[str, Callable[[argparse.Namespace], int]] = {
    "simulate": cmd_simulate,
    "evaluate": cmd_evaluate,
    "export": cmd_export,
    "optimize": cmd_optimize,
    "plugins": cmd_plugins,
    "gui": cmd_gui,
    "batch": cmd_batch,
}


def build_parser() -> argparse.ArgumentParser:
    """The parser for every command."""
    parser = _Parser(
        prog="floored",
        description="Turn rough crowdsourced indoor maps into accurate floor plans.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog=_examples(
            "floored simulate --building lab --seed 1 -o lab.floored.json",
            "floored evaluate lab.floored.json",
        ),
    )
    parser.add_argument("--version", action="version", version=f"floored {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    p = sub.add_parser(
        "simulate",
        help="write a simulated crowdsourced input with its truth",
        description="Simulate people walking a floor with phones: dead-reckoned traces and "
        "landmark sightings fused by a particle filter, written with the floor's truth.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog=_examples(
            "floored simulate --building office --seed 3 -o office.floored.json",
            "floored simulate --building my-floor.truth.json --seed 1 -o sim.json",
        ),
    )
    p.add_argument(
        "--building",
        required=True,
        metavar="NAME|FILE",
        help="a built-in floor (office, lab, grid, corridor, wing45, lshape) or a document "
        "with a truth section",
    )
    p.add_argument("--seed", type=int, default=1, help="random seed (default 1)")
    p.add_argument("--particles", type=int, default=500, help="particles (default 500)")
    p.add_argument("-o", "--output", required=True, metavar="DOC", help="output document")

    p = sub.add_parser(
        "evaluate",
        help="compare the map with the truth",
        description="The paper's metrics: landmark errors, hallway and whole-map "
        "precision/recall/F-score of area, room IoU and shape labels. A raw input is "
        "evaluated on its uncorrected map.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog=_examples(
            "floored evaluate lab.floored.json --plot lab-cdf.png",
            "floored evaluate out.floored.json --truth lab.truth.json --json",
        ),
    )
    p.add_argument("doc", metavar="DOC")
    p.add_argument("--truth", metavar="TRUTH", help="a document whose truth to use")
    p.add_argument("--json", action="store_true", help="print the metrics as JSON")
    p.add_argument("--plot", metavar="PNG", help="write CDFs of the landmark errors")

    plugin_help = "also load the cues in this plugin folder (repeatable; see FLOORED_PLUGIN_PATH)"
    timeout_help = (
        "seconds a plugin's import, a cue's run and the acceptance of its proposals may "
        "each take before the cue is stopped and reported (default 120)"
    )
    p = sub.add_parser(
        "optimize",
        help="run the structure cues headless",
        description="Run the structure cues in order (walls, corners, rooms, then plugins), "
        "accept what each cue's default policy accepts, print a report and write OUT. "
        "Exit status 3: OUT written, but a cue failed or had its fixes rolled back.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog=_examples(
            "floored optimize lab.floored.json -o lab-opt.floored.json",
            "floored optimize lab.floored.json -o out.json --cues walls,corners "
            "--set corners.tolerance_deg=8",
        ),
    )
    p.add_argument("doc", metavar="DOC")
    p.add_argument("-o", "--output", required=True, metavar="OUT")
    p.add_argument("--cues", metavar="A,B", help="run only these cues (ids, comma-separated)")
    p.add_argument(
        "--set", action="append", metavar="CUE.PARAM=VALUE", help="set a cue parameter (repeatable)"
    )
    p.add_argument("--plugins", action="append", metavar="DIR", help=plugin_help)
    p.add_argument("--cue-timeout", type=float, metavar="SECONDS", help=timeout_help)
    p.add_argument(
        "--isolate",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="run each cue in a child process of its own, so that os._exit, a crash or a "
        "hang in a plugin ends only that cue (default: on where the system can fork; "
        "about 0.03-0.05 s a cue)",
    )

    p = sub.add_parser(
        "plugins",
        help="list every registered cue and whether it loaded",
        description="List every cue found in the floored.cues entry points and plugin "
        "folders: id, name, version, where it came from, status and error.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog=_examples(
            "floored plugins",
            "floored plugins --params",
            "floored plugins --plugins ~/floored-cues",
        ),
    )
    p.add_argument("--plugins", action="append", metavar="DIR", help=plugin_help)
    p.add_argument("--cue-timeout", type=float, metavar="SECONDS", help=timeout_help)
    p.add_argument(
        "--params",
        action="store_true",
        help="also list each loaded cue's parameters, as --set takes them",
    )

    p = sub.add_parser(
        "export",
        help="export the current map",
        description="Export the document's current map (for a raw input, its uncorrected "
        "map) as GeoJSON, a GeoPackage, DXF, PNG, SVG, an IMDF archive (.zip) or OSM indoor "
        "XML (.osm).",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog=_examples(
            "floored export lab.floored.json --to geojson -o lab.geojson",
            "floored export lab.floored.json --to geojson --georef 52.52,13.405,30 "
            "-o lab-wgs84.geojson",
            "floored export lab.floored.json --to png --style occupancy "
            "--resolution 0.05 -o lab.png",
            "floored export lab.floored.json --to imdf --georef 52.52,13.405,30 -o lab.zip",
            "floored export lab.floored.json --to dxf --scale 1:200 --wall-thickness 0.2 "
            "-o lab.dxf",
            "floored export lab.floored.json --to gpkg -o lab.gpkg",
        ),
    )
    p.add_argument("doc", metavar="DOC")
    p.add_argument("--to", required=True, choices=EXPORT_FORMATS)
    p.add_argument("-o", "--output", required=True, metavar="FILE")
    p.add_argument(
        "--style",
        choices=ALL_STYLES,
        default="plan",
        help="png: a presentation plan or a robot occupancy map (default plan)",
    )
    p.add_argument(
        "--resolution", type=float, default=0.05, help="png: metres per pixel (default 0.05)"
    )
    p.add_argument("--margin", type=float, default=2.0, help="png/svg: metres (default 2)")
    p.add_argument(
        "--georef",
        metavar="LAT,LON,BEARING",
        help="place the plan on Earth (overrides the document's georef): local (0,0) is at "
        "LAT,LON (WGS 84 degrees) and the plan's +y axis points BEARING degrees clockwise "
        "from north (90: +y is east). geojson: WGS 84 lon/lat instead of local metres; "
        "png/svg: turns the north arrow; imdf/osm: required (or the document's georef). "
        "Write --georef=-33.86,151.21,0 when LAT is negative",
    )
    p.add_argument(
        "--wall-thickness",
        type=float,
        default=0.15,
        metavar="M",
        help="dxf: walls M metres thick, drawn as outlines with a solid fill and opened at "
        "each door (default 0.15)",
    )
    p.add_argument(
        "--scale",
        metavar="1:N",
        help="dxf: the plot scale, which sizes the sheet and the text (room tags 2.5 mm, "
        "titles 3.5 mm on paper); default: the finest of 1:100, 1:200, 1:500, ... that "
        "fits an A3 to A1 sheet",
    )
    p.add_argument(
        "--robot-radius",
        type=float,
        default=0.0,
        metavar="M",
        help="occupancy: inflate the walls into the free cells by M metres, as a costmap "
        "does (default 0: none)",
    )
    p.add_argument(
        "--force",
        action="store_true",
        help="overwrite FILE even when it is the input or another floored document",
    )

    p = sub.add_parser(
        "gui",
        help="open the editor (the default command)",
        description="Open the floor plan editor on DOC (default: the bundled sample lab): "
        "run cues, review their proposals, edit, undo, save and export.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog=_examples("floored gui lab.floored.json", "floored"),
    )
    p.add_argument("doc", metavar="DOC", nargs="?", help="a document (default: the sample)")
    p.add_argument("--plugins", action="append", metavar="DIR", help=plugin_help)
    p = sub.add_parser(
        "batch",
        help="optimise (and export) many floors on Dask",
        description="Optimise every floor of a manifest (a text file of paths, one a line, "
        "relative to it, or a JSON list) or a folder (its *.floored.json), one Dask task "
        "per floor, and write OUTDIR/NAME.floored.json, the exports, batch-report.json and "
        "batch-report.csv. Floors whose outputs are complete are skipped (resume) unless "
        "--force. Exit status 3: a floor failed (the others are done; see the report).",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog=_examples(
            "floored batch floors/ -o out/ --to geojson,dxf",
            "floored batch floors.txt -o out/ --workers 4",
            "floored batch floors.json -o out/ --scheduler tcp://10.0.0.5:8786",
        ),
    )
    p.add_argument("source", metavar="MANIFEST|DIR")
    p.add_argument("-o", "--output", required=True, metavar="OUTDIR", help="output folder")
    p.add_argument(
        "--to",
        metavar="F,G",
        help=f"also export each floor: {', '.join(EXPORT_FORMATS)} (comma-separated; "
        f"{' and '.join(GEOREF_REQUIRED)} need the floor's georef)",
    )
    engine = p.add_mutually_exclusive_group()
    engine.add_argument(
        "--workers",
        type=int,
        metavar="N",
        help="worker processes of the local Dask cluster (default: one per CPU)",
    )
    engine.add_argument(
        "--scheduler", metavar="ADDRESS", help="use this existing Dask scheduler instead"
    )
    p.add_argument(
        "--force", action="store_true", help="redo floors whose outputs are already complete"
    )
    p.add_argument(
        "--no-evaluate",
        action="store_true",
        help="leave out the evaluation of floors that have a truth (faster)",
    )
    p.add_argument("--cues", metavar="A,B", help="run only these cues (ids, comma-separated)")
    p.add_argument(
        "--set", action="append", metavar="CUE.PARAM=VALUE", help="set a cue parameter (repeatable)"
    )
    p.add_argument("--plugins", action="append", metavar="DIR", help=plugin_help)
    p.add_argument("--cue-timeout", type=float, metavar="SECONDS", help=timeout_help)

    for name in ("simulate", "evaluate", "optimize", "export", "gui", "batch"):
        _add_limit_options(sub.choices[name])
    for name in PROGRESS_COMMANDS:
        sub.choices[name].add_argument(
            "-q",
            "--quiet",
            action="store_true",
            help="no progress bar (there is none anyway when standard error is not a terminal)",
        )
    return parser


PROGRESS_COMMANDS = ("optimize", "evaluate", "export", "batch")
"""Commands that draw a progress bar on standard error when it is a terminal."""


def _progress_feedback():  # noqa: ANN202 - imported lazily
    """A pipeline Feedback that moves the command's progress bar."""
    from floored import progress
    from floored.cues.api import Feedback

    return Feedback(on_progress=progress.feedback_progress)


def _progress_done() -> None:
    """Clear the command's progress bar before the command prints its results."""
    from floored import progress

    progress.finish()


def _add_limit_options(p: argparse.ArgumentParser) -> None:
    """--max-extent, --max-samples, --max-trace-points (README: Limits and guarantees)."""
    from floored.io import limits as lim

    g = p.add_argument_group("limits (a document beyond one is refused, exit 2)")
    g.add_argument(
        "--max-extent",
        type=float,
        default=lim.MAX_EXTENT_M,
        metavar="M",
        help=f"largest floor width or height in metres (default {lim.MAX_EXTENT_M:g})",
    )
    g.add_argument(
        "--max-samples",
        type=int,
        default=lim.MAX_SAMPLES,
        metavar="N",
        help=f"most landmark samples in all (default {lim.MAX_SAMPLES:,})",
    )
    g.add_argument(
        "--max-trace-points",
        type=int,
        default=lim.MAX_TRACE_POINTS,
        metavar="N",
        help=f"most trace points in all (default {lim.MAX_TRACE_POINTS:,})",
    )


def _limits(args: argparse.Namespace):  # noqa: ANN202 - imported lazily
    """The limits the command's options ask for."""
    from floored.io.limits import Limits

    values = {
        "max_extent": getattr(args, "max_extent", None),
        "max_samples": getattr(args, "max_samples", None),
        "max_trace_points": getattr(args, "max_trace_points", None),
    }
    for key, value in values.items():
        if value is not None and not value > 0:
            raise InputError(f"--{key.replace('_', '-')} must be > 0, not {value}")
    return Limits(**{k: v for k, v in values.items() if v is not None})


@contextlib.contextmanager
def _command_progress(args: argparse.Namespace):  # noqa: ANN202 - a context manager
    """The command's progress bar (floored/progress.py): on a terminal, for the long
    commands, from the start (loading included) to :func:`_progress_done`."""
    if args.command not in PROGRESS_COMMANDS:
        yield
        return
    from floored import progress

    progress.start(args.command, quiet=args.quiet)
    try:
        yield
    finally:
        progress.finish()


def main(argv: Sequence[str] | None = None) -> int:
    """Run one command; returns the exit status."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        if args.command is None:  # plain `floored`: the editor on the bundled sample
            return cmd_gui(argparse.Namespace(doc=None, plugins=None))
        defer_unused_imports()
        from floored.io.atomic import sigterm_cleanup
        from floored.io.limits import using_limits

        # A SIGTERM removes the temporary file being written (not in the editor: Qt).
        cleanup = sigterm_cleanup() if args.command != "gui" else contextlib.nullcontext()
        with cleanup, using_limits(_limits(args)), _command_progress(args):
            return COMMANDS[args.command](args)
    except _UsageError as exc:
        print(exc, file=sys.stderr)
        return EXIT_INPUT
    except InputError as exc:
        print(f"floored: {exc}", file=sys.stderr)
        return EXIT_INPUT
    except OutputError as exc:  # floored's own output failed its read-back: a bug
        print(
            f"floored: internal error: {exc}; nothing was written, an existing file is kept",
            file=sys.stderr,
        )
        return EXIT_INTERNAL
    except KeyboardInterrupt:
        print("floored: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # the reader went away (floored plugins | head): not an error
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return EXIT_OK
    except Exception as exc:  # a bug: say so in one line, never a traceback by default
        if os.environ.get("FLOORED_DEBUG"):
            traceback.print_exc()
        print(
            f"floored: internal error: {type(exc).__name__}: {exc} "
            "(set FLOORED_DEBUG=1 for the traceback)",
            file=sys.stderr,
        )
        return EXIT_INTERNAL


if __name__ == "__main__":
    sys.exit(main())
