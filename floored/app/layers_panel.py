"""The layers panel, which is also the legend: a check box, the symbol and the count of
each canvas layer (QGIS's Layers panel). Visibility is kept in the settings."""

from __future__ import annotations

from PySide6.QtCore import QPointF, QRectF, Qt, Signal
from PySide6.QtGui import QBrush, QColor, QIcon, QPainter, QPen, QPixmap
from PySide6.QtWidgets import QTreeWidget, QTreeWidgetItem, QVBoxLayout, QWidget

from floored.app import style
from floored.app.style import LayerStyle

SWATCH = 18


def swatch(layer: LayerStyle) -> QIcon:
    """The legend symbol of a layer, drawn the way the canvas draws it."""
    pix = QPixmap(SWATCH * 2, SWATCH * 2)  # drawn at 2x for crisp high-dpi icons
    pix.setDevicePixelRatio(2.0)
    pix.fill(Qt.GlobalColor.transparent)
    p = QPainter(pix)
    p.setRenderHint(QPainter.RenderHint.Antialiasing)
    r = QRectF(2.5, 4.5, SWATCH - 5, SWATCH - 9)
    pen = QPen(layer.stroke, max(1.0, min(layer.width, 2.5)))
    if layer.dash:
        pen.setStyle(Qt.PenStyle.DashLine)
    if layer.symbol == "area":
        p.setPen(pen)
        p.setBrush(layer.brush())
        p.drawRect(r)
    elif layer.symbol == "line":
        p.setPen(pen)
        p.drawLine(QPointF(2, SWATCH - 5), QPointF(SWATCH - 2, 5))
    elif layer.symbol == "dots":
        p.setPen(Qt.PenStyle.NoPen)
        p.setBrush(
            QBrush(QColor(layer.stroke.red(), layer.stroke.green(), layer.stroke.blue(), 170))
        )
        for x, y in ((4, 6), (9, 4), (13, 8), (6, 11), (11, 13), (15, 12), (8, 8)):
            p.drawEllipse(QPointF(x, y), 1.4, 1.4)
    elif layer.key == "labels":
        p.setPen(QPen(style.TEXT))
        font = p.font()
        font.setPixelSize(11)
        font.setBold(True)
        p.setFont(font)
        p.drawText(QRectF(0, 0, SWATCH, SWATCH), Qt.AlignmentFlag.AlignCenter, "R1")
    else:
        p.setPen(QPen(QColor(255, 255, 255), 1.2))
        p.setBrush(QBrush(layer.fill or layer.stroke))
        if layer.key == "landmarks":
            p.setPen(QPen(layer.stroke, 1.4))
            p.drawLine(QPointF(2, SWATCH / 2), QPointF(SWATCH - 2, SWATCH / 2))
            p.setPen(QPen(QColor(255, 255, 255), 1.0))
            p.setBrush(QBrush(style.DOOR))
            p.drawRect(QRectF(SWATCH / 2 - 4, SWATCH / 2 - 4, 8, 8))
        else:
            p.setPen(QPen(QColor(60, 60, 60), 1.0))
            p.drawEllipse(QPointF(SWATCH / 2, SWATCH / 2), 4.5, 4.5)
    p.end()
    return QIcon(pix)


class LayersPanel(QWidget):
    """Layer visibility toggles with their legend symbols and counts."""

    visibilityChanged = Signal(str, bool)

    def __init__(self, parent: QWidget | None = None):
        super().__init__(parent)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        self.tree = QTreeWidget()
        self.tree.setObjectName("layers")
        self.tree.setHeaderHidden(True)
        self.tree.setRootIsDecorated(False)
        self.tree.setColumnCount(2)
        self.tree.setIconSize(self.tree.iconSize().expandedTo(self.tree.iconSize()))
        self.items: dict[str, QTreeWidgetItem] = {}
        for layer in style.LAYERS:
            item = QTreeWidgetItem([layer.title, ""])
            item.setIcon(0, swatch(layer))
            item.setFlags(item.flags() | Qt.ItemFlag.ItemIsUserCheckable)
            item.setCheckState(
                0, Qt.CheckState.Checked if layer.default_visible else Qt.CheckState.Unchecked
            )
            item.setData(0, Qt.ItemDataRole.UserRole, layer.key)
            item.setTextAlignment(1, Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
            item.setForeground(1, QBrush(QColor(120, 120, 120)))
            self.tree.addTopLevelItem(item)
            self.items[layer.key] = item
        self.tree.resizeColumnToContents(1)
        self.tree.header().setStretchLastSection(False)
        self.tree.header().setSectionResizeMode(0, self.tree.header().ResizeMode.Stretch)
        self.tree.header().setSectionResizeMode(1, self.tree.header().ResizeMode.ResizeToContents)
        self.tree.itemChanged.connect(self._changed)
        layout.addWidget(self.tree)

    def _changed(self, item: QTreeWidgetItem, column: int) -> None:
        if column == 0:
            key = item.data(0, Qt.ItemDataRole.UserRole)
            self.visibilityChanged.emit(key, item.checkState(0) == Qt.CheckState.Checked)

    def set_visible(self, key: str, visible: bool) -> None:
        self.items[key].setCheckState(
            0, Qt.CheckState.Checked if visible else Qt.CheckState.Unchecked
        )

    def is_visible(self, key: str) -> bool:
        return self.items[key].checkState(0) == Qt.CheckState.Checked

    def set_counts(self, counts: dict[str, int], available: dict[str, bool]) -> None:
        """Show how many elements each layer has; layers without any are greyed out."""
        for key, item in self.items.items():
            n = counts.get(key, 0)
            item.setText(1, f"{n:,}" if key != "labels" else "")
            enabled = available.get(key, True)
            item.setDisabled(not enabled)
