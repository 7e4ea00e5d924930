"""Plain-text reports of evaluations, for the terminal."""

from __future__ import annotations

import numpy as np

from floored.evaluate import AreaScore, Evaluation


def _pct(score: AreaScore) -> str:
    return (
        f"P {100 * score.precision:5.1f}%   R {100 * score.recall:5.1f}%   "
        f"F {100 * score.f_score:5.1f}%"
    )


def format_evaluation(ev: Evaluation, title: str) -> str:
    """A short table of every metric."""
    loc, ori = ev.location_error_m, ev.orientation_error_deg
    a = ev.alignment
    ious = list(ev.room_iou.values())
    lines = [
        title,
        f"  landmark location error     p50 {loc.p50:5.2f} m   p90 {loc.p90:5.2f} m   "
        f"max {loc.max:5.2f} m   ({loc.n} landmarks)",
        f"  ... after the alignment     p50 {ev.location_error_aligned_m.p50:5.2f} m   "
        f"p90 {ev.location_error_aligned_m.p90:5.2f} m   max {ev.location_error_aligned_m.max:5.2f} m",
        f"  landmark orientation error  p50 {ori.p50:5.2f} deg p90 {ori.p90:5.2f} deg "
        f"max {ori.max:5.2f} deg",
        f"  hallway area                {_pct(ev.hallway)}",
        f"  hallway area, aligned       {_pct(ev.hallway_aligned)}",
        f"  whole map, aligned          {_pct(ev.whole_map)}   "
        f"(turned {a['rotation_deg']:+.1f} deg, moved {a['dx']:+.2f}, {a['dy']:+.2f} m)",
    ]
    if ious:
        lines.append(
            f"  rooms                       mean IoU {np.mean(ious):.3f} over "
            f"{len(ious)} rooms, shape labels right {100 * ev.room_shape_accuracy:.0f}%"
        )
    if ev.missing_landmarks:
        lines.append(f"  not in the map: {', '.join(ev.missing_landmarks)}")
    return "\n".join(lines)


def format_comparison(before: Evaluation, after: Evaluation, title: str) -> str:
    """The uncorrected map's metrics beside the current map's, for the terminal."""

    def mean_iou(ev: Evaluation) -> float:
        return float(np.mean(list(ev.room_iou.values()))) if ev.room_iou else float("nan")

    rows = [
        (
            "landmark location p90 (m)",
            before.location_error_m.p90,
            after.location_error_m.p90,
            "{:.2f}",
        ),
        (
            "  after the alignment (m)",
            before.location_error_aligned_m.p90,
            after.location_error_aligned_m.p90,
            "{:.2f}",
        ),
        (
            "landmark orientation p90 (deg)",
            before.orientation_error_deg.p90,
            after.orientation_error_deg.p90,
            "{:.2f}",
        ),
        ("hallway F-score", 100 * before.hallway.f_score, 100 * after.hallway.f_score, "{:.1f}%"),
        (
            "  after the alignment",
            100 * before.hallway_aligned.f_score,
            100 * after.hallway_aligned.f_score,
            "{:.1f}%",
        ),
        (
            "whole map F-score, aligned",
            100 * before.whole_map.f_score,
            100 * after.whole_map.f_score,
            "{:.1f}%",
        ),
        ("room IoU, mean", mean_iou(before), mean_iou(after), "{:.3f}"),
        (
            "room shapes labelled right",
            100 * before.room_shape_accuracy,
            100 * after.room_shape_accuracy,
            "{:.0f}%",
        ),
    ]
    lines = [title, f"  {'':<32}{'uncorrected':>12}{'optimized':>12}"]
    for name, b, a, fmt in rows:
        lines.append(f"  {name:<32}{fmt.format(b):>12}{fmt.format(a):>12}")
    return "\n".join(lines)
