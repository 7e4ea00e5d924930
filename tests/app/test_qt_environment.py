"""The Qt environment the editor and the exporters need: offscreen platform and real fonts.

A machine without fonts still lists fontconfig's aliases ("Sans Serif", ...) and draws
every character as the same empty box, so the checks below look at the glyphs themselves.
"""

import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from PySide6.QtCore import QByteArray, Qt  # noqa: E402
from PySide6.QtGui import (  # noqa: E402
    QColor,
    QFont,
    QFontDatabase,
    QFontInfo,
    QImage,
    QPainter,
    QRawFont,
)
from PySide6.QtSvg import QSvgRenderer  # noqa: E402

TEXT = "Floored 123"


def _render(text: str, font: QFont) -> QImage:
    img = QImage(240, 60, QImage.Format.Format_RGB32)
    img.fill(QColor("white"))
    painter = QPainter(img)
    painter.setPen(QColor("black"))
    painter.setFont(font)
    painter.drawText(img.rect(), Qt.AlignmentFlag.AlignCenter, text)
    painter.end()
    return img


def _changed_pixels(img: QImage) -> int:
    white = QColor("white").rgb()
    return sum(
        1 for y in range(img.height()) for x in range(img.width()) if img.pixel(x, y) != white
    )


def test_offscreen_platform(qapp):
    assert qapp.platformName() == os.environ["QT_QPA_PLATFORM"]


def test_font_database_has_families(qapp):
    assert QFontDatabase.families(), "no font families: install fonts-dejavu-core"


def test_default_font_has_real_glyphs(qapp):
    font = QFont(qapp.font().family(), 16)
    assert QFontInfo(font).family(), "the default font resolves to no real font file"
    raw = QRawFont.fromFont(font)
    assert raw.isValid()
    missing = [ch for ch in TEXT if not ch.isspace() and not raw.supportsCharacter(ch)]
    assert not missing, f"default font lacks glyphs for {missing!r}"


def test_text_is_painted(qapp):
    font = QFont(qapp.font().family(), 16)
    assert _changed_pixels(_render(TEXT, font)) >= 20
    # Missing fonts draw every character as the same box: distinct letters must differ.
    assert _render("I", font) != _render("W", font)


def test_svg_module_works(qapp):
    svg = (
        b'<svg xmlns="http://www.w3.org/2000/svg" width="8" height="8">'
        b'<rect width="8" height="8"/></svg>'
    )
    assert QSvgRenderer(QByteArray(svg)).isValid()
