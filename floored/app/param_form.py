"""A cue's parameter form, built from its declarations (as QGIS's ParametersPanel does),
so plugin authors write no widgets."""

from __future__ import annotations

from typing import Any

from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QDoubleSpinBox,
    QFormLayout,
    QLabel,
    QSpinBox,
    QWidget,
)

from floored.cues.api import Param

FLOAT_RANGE = 1e9


def label_for(param: Param) -> str:
    """'min_confidence' -> 'Min confidence'; a trailing unit ('reach_m' with unit 'm')
    is left to the spin box's suffix."""
    name = param.name
    if param.unit and name.endswith(f"_{param.unit}"):
        name = name[: -len(param.unit) - 1]
    text = name.replace("_", " ").strip()
    return text[:1].upper() + text[1:]


def _digits(value: float | None) -> int:
    if value is None:
        return 0
    text = f"{float(value):.6f}".rstrip("0")
    return len(text.split(".")[1]) if "." in text else 0


def _decimals(p: Param) -> int:
    """Enough decimals to show the default and the range exactly (2 to 6)."""
    return min(6, max(2, _digits(p.default), _digits(p.minimum), _digits(p.maximum)))


class ParamForm(QWidget):
    """One widget per declared parameter: float/int spin boxes with their range, a
    check box for a bool, a combo box for a choice; the help text is the tooltip."""

    def __init__(self, params: tuple[Param, ...], parent: QWidget | None = None):
        super().__init__(parent)
        self.params = params
        self.widgets: dict[str, QWidget] = {}
        layout = QFormLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.setFieldGrowthPolicy(QFormLayout.FieldGrowthPolicy.AllNonFixedFieldsGrow)
        short = [label_for(p) for p in params]
        for p in params:
            widget = self._widget(p)
            tip = p.help + (f" ({p.unit})" if p.unit else "")
            widget.setToolTip(tip)
            widget.setObjectName(f"param_{p.name}")
            text = label_for(p)
            if short.count(text) > 1:  # 'vote_bin_m' and 'vote_bin_deg': keep the unit
                text = (p.name[:1].upper() + p.name[1:]).replace("_", " ")
            label = QLabel(text)
            label.setToolTip(tip)
            layout.addRow(label, widget)
            self.widgets[p.name] = widget
        self.reset()

    @staticmethod
    def _widget(p: Param) -> QWidget:
        if p.type == "float":
            box = QDoubleSpinBox()
            box.setDecimals(_decimals(p))
            box.setRange(
                p.minimum if p.minimum is not None else -FLOAT_RANGE,
                p.maximum if p.maximum is not None else FLOAT_RANGE,
            )
            span = box.maximum() - box.minimum()
            box.setSingleStep(0.05 if span <= 2 else 0.5 if span <= 50 else 1.0)
            if p.unit:
                box.setSuffix(f" {p.unit}")
            return box
        if p.type == "int":
            ibox = QSpinBox()
            ibox.setRange(
                int(p.minimum) if p.minimum is not None else -(2**31) + 1,
                int(p.maximum) if p.maximum is not None else 2**31 - 1,
            )
            if p.unit:
                ibox.setSuffix(f" {p.unit}")
            return ibox
        if p.type == "bool":
            return QCheckBox()
        combo = QComboBox()
        combo.addItems(list(p.choices))
        return combo

    def reset(self) -> None:
        """Show every parameter's default."""
        for p in self.params:
            self.set_value(p.name, p.default)

    def set_value(self, name: str, value: Any) -> None:
        widget = self.widgets[name]
        if isinstance(widget, QDoubleSpinBox):
            widget.setValue(float(value))
        elif isinstance(widget, QSpinBox):
            widget.setValue(int(value))
        elif isinstance(widget, QCheckBox):
            widget.setChecked(bool(value))
        elif isinstance(widget, QComboBox):
            widget.setCurrentText(str(value))

    def values(self) -> dict[str, Any]:
        """The values shown, typed as declared."""
        out: dict[str, Any] = {}
        for p in self.params:
            widget = self.widgets[p.name]
            if isinstance(widget, QDoubleSpinBox):
                out[p.name] = float(widget.value())
            elif isinstance(widget, QSpinBox):
                out[p.name] = int(widget.value())
            elif isinstance(widget, QCheckBox):
                out[p.name] = widget.isChecked()
            elif isinstance(widget, QComboBox):
                out[p.name] = widget.currentText()
        return out
