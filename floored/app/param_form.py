"""A cue's option form, built from its declared options (as QGIS's ParametersPanel
does), so plugin authors write no widgets.

One field class per option kind, and the kind comes from the option's Python type
(:mod:`floored.cues.options`): ``float`` a spin box with its unit, ``int`` an integer
spin box, ``bool`` a check box, ``Literal[...]`` a combo box, ``Degrees`` an angle box.
The form reads the options from the cue's manifest, so building it imports no cue code.
"""

from __future__ import annotations

from typing import Any, ClassVar

from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QDoubleSpinBox,
    QFormLayout,
    QLabel,
    QSpinBox,
    QWidget,
)

from floored.cues.options import OptionSpec

FLOAT_RANGE = 1e9


def label_for(spec: OptionSpec) -> str:
    """'min_confidence' -> 'Min confidence'; a trailing unit ('reach_m' with unit 'm')
    is left to the spin box's suffix."""
    name = spec.name
    if spec.unit and name.endswith(f"_{spec.unit}"):
        name = name[: -len(spec.unit) - 1]
    text = name.replace("_", " ").strip()
    return text[:1].upper() + text[1:]


def _digits(value: float | None) -> int:
    if value is None:
        return 0
    text = f"{float(value):.6f}".rstrip("0")
    return len(text.split(".")[1]) if "." in text else 0


def _decimals(spec: OptionSpec) -> int:
    """Enough decimals to show the default and the range exactly (2 to 6)."""
    return min(6, max(2, _digits(spec.default), _digits(spec.minimum), _digits(spec.maximum)))


class Field:
    """One option's widget, and how to show and read its value."""

    kind: ClassVar[str]

    def __init__(self, spec: OptionSpec):
        self.spec = spec
        self.widget = self.make()

    def make(self) -> QWidget:
        raise NotImplementedError

    def set(self, value: Any) -> None:
        raise NotImplementedError

    def get(self) -> Any:
        raise NotImplementedError


class FloatField(Field):
    """A number with its unit as the spin box's suffix."""

    kind = "float"

    def make(self) -> QWidget:
        s = self.spec
        box = QDoubleSpinBox()
        box.setDecimals(_decimals(s))
        box.setRange(
            s.minimum if s.minimum is not None else -FLOAT_RANGE,
            s.maximum if s.maximum is not None else FLOAT_RANGE,
        )
        span = box.maximum() - box.minimum()
        box.setSingleStep(0.05 if span <= 2 else 0.5 if span <= 50 else 1.0)
        if s.unit:
            box.setSuffix(f" {s.unit}")
        return box

    def set(self, value: Any) -> None:
        self.widget.setValue(float(value))  # type: ignore[attr-defined]

    def get(self) -> Any:
        return float(self.widget.value())  # type: ignore[attr-defined]


class AngleField(FloatField):
    """An angle in degrees: a degree sign, one decimal, half-degree steps, and
    wrapping round when the option spans a whole turn."""

    kind = "angle"

    def make(self) -> QWidget:
        s = self.spec
        box = QDoubleSpinBox()
        box.setDecimals(max(1, min(3, _digits(s.default))))
        box.setRange(
            s.minimum if s.minimum is not None else -360.0,
            s.maximum if s.maximum is not None else 360.0,
        )
        box.setSingleStep(0.5)
        box.setSuffix("°")
        box.setWrapping(box.maximum() - box.minimum() >= 360.0)
        return box


class IntField(Field):
    """A whole number, with its unit."""

    kind = "int"

    def make(self) -> QWidget:
        s = self.spec
        box = QSpinBox()
        box.setRange(
            int(s.minimum) if s.minimum is not None else -(2**31) + 1,
            int(s.maximum) if s.maximum is not None else 2**31 - 1,
        )
        if s.unit:
            box.setSuffix(f" {s.unit}")
        return box

    def set(self, value: Any) -> None:
        self.widget.setValue(int(value))  # type: ignore[attr-defined]

    def get(self) -> Any:
        return int(self.widget.value())  # type: ignore[attr-defined]


class BoolField(Field):
    """A check box."""

    kind = "bool"

    def make(self) -> QWidget:
        return QCheckBox()

    def set(self, value: Any) -> None:
        self.widget.setChecked(bool(value))  # type: ignore[attr-defined]

    def get(self) -> Any:
        return self.widget.isChecked()  # type: ignore[attr-defined]


class ChoiceField(Field):
    """A combo box of the choices."""

    kind = "choice"

    def make(self) -> QWidget:
        combo = QComboBox()
        combo.addItems(list(self.spec.choices))
        return combo

    def set(self, value: Any) -> None:
        self.widget.setCurrentText(str(value))  # type: ignore[attr-defined]

    def get(self) -> Any:
        return self.widget.currentText()  # type: ignore[attr-defined]


FIELDS: dict[str, type[Field]] = {
    f.kind: f for f in (FloatField, AngleField, IntField, BoolField, ChoiceField)
}
"""The field class of each option kind (every kind of :data:`floored.cues.options.KINDS`)."""


class ParamForm(QWidget):
    """One field per declared option; the help text is the tooltip."""

    def __init__(self, specs: tuple[OptionSpec, ...], parent: QWidget | None = None):
        super().__init__(parent)
        self.specs = specs
        self.fields: dict[str, Field] = {}
        self.widgets: dict[str, QWidget] = {}
        layout = QFormLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.setFieldGrowthPolicy(QFormLayout.FieldGrowthPolicy.AllNonFixedFieldsGrow)
        short = [label_for(s) for s in specs]
        for s in specs:
            field = FIELDS[s.kind](s)
            tip = s.help + (f" ({s.unit})" if s.unit else "")
            field.widget.setToolTip(tip)
            field.widget.setObjectName(f"param_{s.name}")
            text = label_for(s)
            if short.count(text) > 1:  # 'vote_bin_m' and 'vote_bin_deg': keep the unit
                text = (s.name[:1].upper() + s.name[1:]).replace("_", " ")
            label = QLabel(text)
            label.setToolTip(tip)
            layout.addRow(label, field.widget)
            self.fields[s.name] = field
            self.widgets[s.name] = field.widget
        self.reset()

    def reset(self) -> None:
        """Show every option's default."""
        for s in self.specs:
            self.set_value(s.name, s.default)

    def set_value(self, name: str, value: Any) -> None:
        """Show ``value`` for option ``name``."""
        self.fields[name].set(value)

    def values(self) -> dict[str, Any]:
        """The values shown, typed as declared."""
        return {name: field.get() for name, field in self.fields.items()}
