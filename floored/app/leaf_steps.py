"""Stepping through the leaves of a grouped tree list (proposals, validator problems)."""

from __future__ import annotations

from PySide6.QtWidgets import QAbstractItemView, QTreeWidget, QTreeWidgetItem

CENTRE = QAbstractItemView.ScrollHint.PositionAtCenter


class LeafSteps:
    """``next``/``previous`` over ``self._leaves`` of ``self.tree``, in list order; the
    first (last) leaf when none is current. A mixin for the panels that have both."""

    tree: QTreeWidget
    _leaves: list[QTreeWidgetItem]

    def _index(self) -> int:
        item = self.tree.currentItem()
        return self._leaves.index(item) if item in self._leaves else -1

    def step_to(self, leaf: QTreeWidgetItem) -> None:
        """Make ``leaf`` current, in the middle of the list when it has to scroll (a row
        at the very edge reads as cut off)."""
        self.tree.setCurrentItem(leaf)
        self.tree.scrollToItem(leaf, CENTRE)

    def next(self) -> None:
        """Select the next leaf (the first when none is selected)."""
        if self._leaves:
            self.step_to(self._leaves[min(self._index() + 1, len(self._leaves) - 1)])

    def previous(self) -> None:
        """Select the previous leaf."""
        if self._leaves:
            self.step_to(self._leaves[max(self._index() - 1, 0)])
