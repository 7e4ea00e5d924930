"""The raster exports: occupancy map with its world file and ROS YAML, PNG and SVG plan."""

from __future__ import annotations

import math
import re
from pathlib import Path

import cv2
import numpy as np
import pytest
from export_floor import make_floor

from floored.export import export_document
from floored.export import layers as L
from floored.export.drawing import build_scene
from floored.export.occupancy import FREE, OCCUPIED, UNKNOWN, WALL_THICKNESS
from floored.export.qt_backend import nice_length, plan_frame

RES = 0.05


def _yaml(path: Path) -> dict[str, str]:
    return dict(line.split(": ", 1) for line in path.read_text().splitlines())


@pytest.fixture
def occupancy(floor, tmp_path):
    paths = export_document(floor, "png", tmp_path / "occ.png", style="occupancy")
    img = cv2.imread(str(paths[0]), cv2.IMREAD_UNCHANGED)
    return paths, img


def _ros_pixel(meta: dict[str, str], height: int, x: float, y: float) -> tuple[int, int]:
    """(col, row) of the pixel holding (x, y), as map_server reads the YAML."""
    res = float(meta["resolution"])
    ox, oy, _ = (float(v) for v in meta["origin"].strip("[]").split(","))
    col = math.floor((x - ox) / res)
    row = height - 1 - math.floor((y - oy) / res)
    return col, row


def test_occupancy_files_and_yaml(occupancy, tmp_path):
    paths, img = occupancy
    assert [p.name for p in paths] == ["occ.png", "occ.pgw", "occ.yaml"]
    assert img.ndim == 2 and img.dtype == np.uint8
    assert set(np.unique(img)) <= {FREE, OCCUPIED, UNKNOWN}
    meta = _yaml(tmp_path / "occ.yaml")
    assert meta["image"] == '"occ.png"'
    assert meta["mode"] == "trinary" and meta["negate"] == "0"
    assert float(meta["resolution"]) == RES
    assert float(meta["occupied_thresh"]) == 0.65 and float(meta["free_thresh"]) == 0.196
    # map_server: p = (255 - v) / 255; free below free_thresh, occupied above occupied_thresh
    p = {v: (255 - v) / 255 for v in (FREE, OCCUPIED, UNKNOWN)}
    assert p[FREE] < 0.196 and p[OCCUPIED] > 0.65 and 0.196 < p[UNKNOWN] < 0.65
    ox, oy, theta = (float(v) for v in meta["origin"].strip("[]").split(","))
    assert (ox, oy, theta) == pytest.approx((0.0 - 2.0, -6.0 - 2.0, 0.0))
    assert img.shape == (round((15 + 4) / RES), round((44 + 4) / RES))


@pytest.mark.parametrize(
    ("x", "y", "want"),
    [
        (7.0, 0.0, OCCUPIED),  # wall W1
        (7.0, 3.0, OCCUPIED),  # wall W2
        (12.0, -5.0, OCCUPIED),  # R2's outline (no wall was mapped there)
        (5.0, 5.5, FREE),  # inside R1
        (24.0, 7.0, FREE),  # inside circular R3
        (20.0, 1.5, FREE),  # hallway H1
        (30.0, 1.5, FREE),  # where H1 meets H2: two hallways stay open to each other
        (5.0, 3.0, FREE),  # doorway L1 carved through wall W2
        (14.0, 0.0, FREE),  # doorway L2
        (37.0, 1.5, UNKNOWN),  # the hole inside loop hallway H2
        (-1.5, -7.5, UNKNOWN),  # far outside
    ],
)
def test_occupancy_pixels(occupancy, tmp_path, x, y, want):
    _, img = occupancy
    col, row = _ros_pixel(_yaml(tmp_path / "occ.yaml"), img.shape[0], x, y)
    assert img[row, col] == want


def test_yaml_maps_wall_pixels_back_to_their_metres(occupancy, tmp_path):
    _, img = occupancy
    meta = _yaml(tmp_path / "occ.yaml")
    res = float(meta["resolution"])
    ox, oy, _ = (float(v) for v in meta["origin"].strip("[]").split(","))
    col, _row = _ros_pixel(meta, img.shape[0], 7.0, 0.0)
    rows = np.nonzero(img[:, col] == OCCUPIED)[0]
    ys = oy + (img.shape[0] - rows - 0.5) * res  # pixel centres in metres
    # At x = 7 the occupied pixels are the walls at y = 0, 3 and 8 and nothing else.
    nearest = np.min(np.abs(ys[:, None] - np.array([0.0, 3.0, 8.0])[None, :]), axis=1)
    assert np.all(nearest <= WALL_THICKNESS / 2 + res)
    for wall_y in (0.0, 3.0, 8.0):
        assert np.any(np.abs(ys - wall_y) <= res / 2 + 1e-9)
    assert ox + (col + 0.5) * res == pytest.approx(7.0, abs=res / 2 + 1e-9)


def test_world_file_agrees(occupancy, tmp_path):
    _, img = occupancy
    a, d, b, e, c, f = (float(v) for v in (tmp_path / "occ.pgw").read_text().split())
    assert (a, d, b, e) == (RES, 0.0, 0.0, -RES)
    meta = _yaml(tmp_path / "occ.yaml")
    ox, oy, _ = (float(v) for v in meta["origin"].strip("[]").split(","))
    assert c == pytest.approx(ox + RES / 2)
    assert f == pytest.approx(oy + (img.shape[0] - 0.5) * RES)
    col, row = round((7.0 - c) / a), round((0.0 - f) / e)  # wall W1 at (7, 0)
    assert img[row, col] == OCCUPIED
    assert (c + col * a, f + row * e) == pytest.approx((7.0, 0.0), abs=RES)


def test_occupancy_at_another_resolution_and_margin(floor, tmp_path):
    export_document(floor, "png", tmp_path / "o.png", style="occupancy", resolution=0.1, margin=0.5)
    img = cv2.imread(str(tmp_path / "o.png"), cv2.IMREAD_UNCHANGED)
    assert img.shape == (160, 450)
    meta = _yaml(tmp_path / "o.yaml")
    col, row = _ros_pixel(meta, img.shape[0], 7.0, 0.0)
    assert img[row, col] == OCCUPIED


def _plan(floor, path: Path) -> tuple[np.ndarray, object]:
    export_document(floor, "png", path)
    frame, _legend = plan_frame(build_scene(floor), RES, 2.0)
    img = cv2.cvtColor(cv2.imread(str(path), cv2.IMREAD_COLOR), cv2.COLOR_BGR2RGB)
    return img, frame


def _at(img: np.ndarray, frame, x: float, y: float) -> tuple[int, int, int]:
    col, row = frame.to_pixel(x, y)
    return tuple(int(v) for v in img[int(row), int(col)])


def test_plan_png_colours(floor, tmp_path):
    img, frame = _plan(floor, tmp_path / "plan.png")
    assert img.shape[1] == frame.width and img.shape[0] > frame.height  # legend below
    room = L.STYLES[L.ROOM].fill
    assert _at(img, frame, 12.0, -4.0) == room  # R2, away from its label
    assert _at(img, frame, 26.0, 5.0) == room  # circular R3
    assert _at(img, frame, 3.0, 1.5) == L.STYLES[L.HALL].fill
    assert _at(img, frame, 37.0, 1.5) == (255, 255, 255)  # H2's hole is not hallway
    assert _at(img, frame, -1.0, -7.0) == (255, 255, 255)
    assert max(_at(img, frame, 7.0, 0.0)) < 60  # wall W1 is dark


def test_plan_png_is_tagged_for_1_to_100(floor, tmp_path):
    from PySide6.QtGui import QImage

    export_document(floor, "png", tmp_path / "plan.png")
    image = QImage(str(tmp_path / "plan.png"))
    assert image.dotsPerMeterX() == round(100 / RES)
    assert image.text("Title") == "test floor"


def _arrow_box(img: np.ndarray, frame) -> tuple[int, int, int, int]:
    """Bounding box (xmin, ymin, xmax, ymax) of the dark pixels around the north arrow."""
    box = img[frame.height :, -100:]
    ys, xs = np.nonzero(box.max(axis=2) < 100)
    return int(xs.min()), int(ys.min()), int(xs.max()), int(ys.max())


def test_north_arrow_turns_with_georef(tmp_path):
    up_img, frame = _plan(make_floor(), tmp_path / "up.png")
    down_img, _ = _plan(make_floor(180.0), tmp_path / "down.png")
    left_img, _ = _plan(make_floor(90.0), tmp_path / "left.png")
    up, down, left = (_arrow_box(i, frame) for i in (up_img, down_img, left_img))
    # The N beyond the tip reaches farther than the arrow's tail does.
    assert up[1] < down[1] and up[3] < down[3]  # north up: the N on top
    assert left[0] < up[0]  # rotation_deg 90: local +y points east, so north is left


def test_scale_bar_length():
    assert nice_length(7.3) == 5 and nice_length(20) == 20 and nice_length(0.3) == 0.2


def test_scale_bar_is_true_to_the_resolution(floor, tmp_path):
    img, frame = _plan(floor, tmp_path / "plan.png")
    legend = img.shape[0] - frame.height
    row = frame.height + int(legend * 0.55 + 3)  # through the middle of the bar
    dark = np.nonzero(img[row, : frame.width // 3].max(axis=1) < 200)[0]  # fill and outline
    assert 10 / RES == pytest.approx(dark.max() - dark.min(), abs=2)  # a 10 m bar


def test_svg_matches_the_png_plan(floor, tmp_path):
    from PySide6.QtCore import QRectF
    from PySide6.QtGui import QColor, QImage, QPainter
    from PySide6.QtSvg import QSvgRenderer

    img, frame = _plan(floor, tmp_path / "plan.png")
    (svg_path,) = export_document(floor, "svg", tmp_path / "plan.svg")
    text = svg_path.read_text()
    width_mm = float(re.search(r'width="([\d.]+)mm"', text).group(1))
    assert width_mm == pytest.approx(frame.width * RES * 10)  # 1 px = 0.05 m: 0.5 mm at 1:100
    renderer = QSvgRenderer(str(svg_path))
    assert renderer.isValid()
    out = QImage(img.shape[1], img.shape[0], QImage.Format.Format_RGB32)
    out.fill(QColor("white"))
    painter = QPainter(out)
    renderer.render(painter, QRectF(0, 0, img.shape[1], img.shape[0]))
    painter.end()
    for x, y in ((12.0, -4.0), (3.0, 1.5), (37.0, 1.5)):
        col, row = (int(v) for v in frame.to_pixel(x, y))
        c = out.pixelColor(col, row)
        assert (c.red(), c.green(), c.blue()) == _at(img, frame, x, y)
    assert "<text" in text or "R1" in text
