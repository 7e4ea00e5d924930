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
        f"  landmark orientation error  p50 {ori.p50:5.2f} deg p90 {ori.p90:5.2f} deg "
        f"max {ori.max:5.2f} deg",
        f"  hallway area                {_pct(ev.hallway)}",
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
