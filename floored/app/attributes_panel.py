"""The attributes dock: what the selected room or door is called and what it is for.

It shows the selection's attributes and asks for changes through signals; the window
turns each change into one undoable command (see :mod:`floored.app.attribute_edits`),
so the panel never edits the document itself and undo refreshes it like any view.
"""

from __future__ import annotations

from PySide6.QtCore import Signal
from PySide6.QtWidgets import (
    QComboBox,
    QDoubleSpinBox,
    QFormLayout,
    QLabel,
    QLineEdit,
    QStackedWidget,
    QVBoxLayout,
    QWidget,
)

from floored.geometry import ring_polygon
from floored.model import Landmark, Room
from floored.model.attributes import (
    DEFAULT_DOOR_WIDTH,
    DOOR_TYPES,
    DOOR_WIDTH_KEY,
    MAX_DOOR_WIDTH,
    MIN_DOOR_WIDTH,
    ROOM_USES,
    door_type,
    room_attributes,
)

NO_TYPE = "(not set)"
UNSET_WIDTH = MIN_DOOR_WIDTH - 0.01
"""The width spin box's lowest value, shown as "default": no ``door_width`` key."""


class AttributesPanel(QWidget):
    """A properties form for one room or one door (a hint for anything else)."""

    roomEdited = Signal(str, str, str)
    """(room id, attribute, new value; "" clears it)."""
    doorEdited = Signal(str, object, object)
    """(landmark id, width in metres or None, type or None)."""

    def __init__(self, parent: QWidget | None = None):
        super().__init__(parent)
        self._room: Room | None = None
        self._door: Landmark | None = None
        layout = QVBoxLayout(self)
        layout.setContentsMargins(6, 6, 6, 6)
        self.title = QLabel("")
        self.title.setObjectName("attributes_title")
        self.title.setWordWrap(True)
        font = self.title.font()
        font.setBold(True)
        self.title.setFont(font)
        layout.addWidget(self.title)
        self.pages = QStackedWidget()
        layout.addWidget(self.pages)
        layout.addStretch(1)

        self.hint = QLabel("Select a room or a door on the canvas to name it.")
        self.hint.setWordWrap(True)
        self.hint.setStyleSheet("color: #666")
        self.pages.addWidget(self.hint)

        room_page = QWidget()
        form = QFormLayout(room_page)
        form.setContentsMargins(0, 4, 0, 0)
        self.name = QLineEdit()
        self.name.setObjectName("room_name")
        self.name.setPlaceholderText("e.g. Lab 2")
        self.number = QLineEdit()
        self.number.setObjectName("room_number")
        self.number.setPlaceholderText("e.g. 2.14")
        self.use = QComboBox()
        self.use.setObjectName("room_use")
        self.use.setEditable(True)  # a suggested use, or any text
        self.use.setInsertPolicy(QComboBox.InsertPolicy.NoInsert)
        self.use.addItems(["", *ROOM_USES])
        self.use.setToolTip("What the room is for: a suggestion from the list, or any text")
        form.addRow("&Name", self.name)
        form.addRow("N&umber", self.number)
        form.addRow("U&se", self.use)
        self.pages.addWidget(room_page)
        self.name.editingFinished.connect(lambda: self._room_changed("name", self.name.text()))
        self.number.editingFinished.connect(
            lambda: self._room_changed("number", self.number.text())
        )
        self.use.activated.connect(lambda _i: self._room_changed("use", self.use.currentText()))
        self.use.lineEdit().editingFinished.connect(
            lambda: self._room_changed("use", self.use.currentText())
        )

        door_page = QWidget()
        form = QFormLayout(door_page)
        form.setContentsMargins(0, 4, 0, 0)
        self.width = QDoubleSpinBox()
        self.width.setObjectName("door_width")
        self.width.setRange(UNSET_WIDTH, MAX_DOOR_WIDTH)
        self.width.setDecimals(2)
        self.width.setSingleStep(0.05)
        self.width.setSuffix(" m")
        self.width.setSpecialValueText(f"default ({DEFAULT_DOOR_WIDTH:.2f} m)")
        self.width.setKeyboardTracking(False)
        self.kind = QComboBox()
        self.kind.setObjectName("door_type")
        self.kind.addItems([NO_TYPE, *DOOR_TYPES])
        form.addRow("&Width", self.width)
        form.addRow("&Type", self.kind)
        self.pages.addWidget(door_page)
        self.width.editingFinished.connect(self._door_changed)
        self.kind.activated.connect(lambda _i: self._door_changed())
        self.show_nothing()

    # -- showing

    def show_nothing(self, text: str = "") -> None:
        """No single room or door is selected (``text`` says what is)."""
        self._room = self._door = None
        self.title.setText(text or "Nothing selected")
        self.pages.setCurrentIndex(0)

    def show_room(self, room: Room) -> None:
        """Show a room's name, number and use."""
        self._room, self._door = None, None  # no edits while the fields fill
        values = room_attributes(room)
        area = abs(ring_polygon(room.polygon).area)
        self.title.setText(f"Room {room.id} · {room.shape} · {area:.1f} m²")
        for field, key in ((self.name, "name"), (self.number, "number")):
            if not field.hasFocus() or field.text() != values.get(key, ""):
                field.setText(values.get(key, ""))
        self.use.setCurrentText(values.get("use", ""))
        self.pages.setCurrentIndex(1)
        self._room = room

    def show_door(self, door: Landmark, placed: str = "") -> None:
        """Show a door's width and type (``placed``: how sure the solve is of its place,
        see :mod:`floored.app.standard_errors`)."""
        self._room, self._door = None, None
        self.title.setText(f"Door {door.id}" + (f" · {placed}" if placed else ""))
        width = door.extra.get(DOOR_WIDTH_KEY)
        try:
            self.width.setValue(float(width) if width is not None else UNSET_WIDTH)
        except (TypeError, ValueError):
            self.width.setValue(UNSET_WIDTH)
        self.kind.setCurrentText(door_type(door) or NO_TYPE)
        self.pages.setCurrentIndex(2)
        self._door = door

    def current_id(self) -> tuple[str, str] | None:
        """("room" | "door", id) of what the form shows, if anything."""
        if self._room is not None:
            return ("room", self._room.id)
        if self._door is not None:
            return ("door", self._door.id)
        return None

    # -- asking for changes

    def _room_changed(self, key: str, value: str) -> None:
        room = self._room
        if room is None:
            return
        value = value.strip()
        if value != room_attributes(room).get(key, ""):
            self.roomEdited.emit(room.id, key, value)

    def _door_changed(self) -> None:
        door = self._door
        if door is None:
            return
        value = self.width.value()
        width = None if value < MIN_DOOR_WIDTH else round(value, 3)
        text = self.kind.currentText()
        kind = None if text == NO_TYPE else text
        before = door.extra.get(DOOR_WIDTH_KEY)
        if (width, kind) != (before, door_type(door)):
            self.doorEdited.emit(door.id, width, kind)
