"""Only floored.app and the export's Qt backend may import Qt (ARCHITECTURE.md point 1):
the model, cues, I/O, DXF export and the whole headless pipeline run without it."""

from __future__ import annotations

import pkgutil
import subprocess
import sys

import floored

QT_MODULES = {"floored.export.qt_backend", "floored.pytest_plugin", "floored.__main__"}
"""Left out: the Qt backend, the pytest plugin (pytest-qt), and __main__ (it runs the CLI)."""


def headless_modules() -> list[str]:
    """Every floored module outside floored.app and the Qt backend."""
    names = []
    for info in pkgutil.walk_packages(floored.__path__, "floored."):
        if info.name.startswith("floored.app") or info.name in QT_MODULES:
            continue
        names.append(info.name)
    return names


def test_headless_modules_do_not_import_qt():
    modules = headless_modules()
    assert "floored.builtin_cues.walls" in modules and "floored.cli" in modules
    code = (
        "import importlib, sys\n"
        f"for name in {modules!r}:\n"
        "    importlib.import_module(name)\n"
        "bad = sorted(m for m in sys.modules if m.startswith(('PySide6', 'shiboken6')))\n"
        "print(','.join(bad))\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout.strip()
    assert out == "", f"Qt imported by the headless modules: {out}"


def test_a_headless_optimize_and_dxf_export_load_no_qt(tmp_path):
    code = (
        "import sys\n"
        "from floored.cli import main\n"
        f"assert main(['simulate', '--building', 'lab', '--particles', '40', '-o', "
        f"r'{tmp_path / 'lab.json'}']) == 0\n"
        f"assert main(['optimize', r'{tmp_path / 'lab.json'}', '-o', r'{tmp_path / 'o.json'}']) == 0\n"
        f"assert main(['export', r'{tmp_path / 'o.json'}', '--to', 'dxf', '-o', "
        f"r'{tmp_path / 'o.dxf'}']) == 0\n"
        "print(any(m.startswith('PySide6') for m in sys.modules))\n"
    )
    out = (
        subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
        .stdout.strip()
        .splitlines()
    )
    assert out[-1] == "False"
