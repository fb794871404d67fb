"""Vectorised 2-D geometry on axis-aligned boxes, in metres.

A box array has shape (b, 4) with rows (xmin, ymin, xmax, ymax). Points have shape (..., 2).
"""

from __future__ import annotations

import numpy as np


def inflate(boxes: np.ndarray, margin: float) -> np.ndarray:
    """Boxes (b, 4) grown by margin (m) on every side (a square, not rounded, inflation)."""
    return np.asarray(boxes, dtype=float) + np.array([-margin, -margin, margin, margin])


def border_boxes(bounds, thickness: float = 1.0) -> np.ndarray:
    """(4, 4) boxes of the given thickness (m) just outside bounds (xmin, ymin, xmax, ymax): the arena border."""
    x0, y0, x1, y1 = (float(b) for b in bounds)
    t = thickness
    return np.array([
        [x0 - t, y0 - t, x0, y1 + t], [x1, y0 - t, x1 + t, y1 + t],
        [x0 - t, y0 - t, x1 + t, y0], [x0 - t, y1, x1 + t, y1 + t],
    ])


def points_in_boxes(points: np.ndarray, boxes: np.ndarray) -> np.ndarray:
    """(..., b) bool: point inside (or on the border of) box. points (..., 2), boxes (b, 4)."""
    p = np.asarray(points, dtype=float)[..., None, :]
    return (
        (p[..., 0] >= boxes[:, 0]) & (p[..., 0] <= boxes[:, 2])
        & (p[..., 1] >= boxes[:, 1]) & (p[..., 1] <= boxes[:, 3])
    )


def point_box_distance(points: np.ndarray, boxes: np.ndarray) -> np.ndarray:
    """(..., b) Euclidean distance (m) from each point to each box, 0 inside."""
    p = np.asarray(points, dtype=float)[..., None, :]
    dx = np.maximum(np.maximum(boxes[:, 0] - p[..., 0], p[..., 0] - boxes[:, 2]), 0.0)
    dy = np.maximum(np.maximum(boxes[:, 1] - p[..., 1], p[..., 1] - boxes[:, 3]), 0.0)
    return np.hypot(dx, dy)


def boxes_overlap(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(na, nb) bool: the open interiors of box a[i] and box b[j] intersect (touching is not overlap)."""
    a = np.asarray(a, dtype=float)[:, None, :]
    b = np.asarray(b, dtype=float)[None, :, :]
    return (
        (a[..., 0] < b[..., 2]) & (b[..., 0] < a[..., 2])
        & (a[..., 1] < b[..., 3]) & (b[..., 1] < a[..., 3])
    )


def segment_box_entry(p0: np.ndarray, p1: np.ndarray, boxes: np.ndarray) -> np.ndarray:
    """(m, b) parameter t in [0, 1] where segment p0[i] -> p1[i] first touches box j, inf if never.

    p0, p1: (m, 2). A segment starting inside (or on the border of) a box gets t = 0 (Liang-Barsky
    slab test). A coordinate the segment does not change (a zero component of its direction) is in
    a box's slab for every t when it lies between the box's sides, borders included, else never:
    a segment along a box's edge touches it, whichever edge.
    """
    p0 = np.asarray(p0, dtype=float)[:, None, :]
    d = np.asarray(p1, dtype=float)[:, None, :] - p0
    lo = boxes[None, :, :2] - p0
    hi = boxes[None, :, 2:] - p0
    still = d == 0.0
    step = np.where(still, 1.0, d)
    t1 = np.where(still, np.where((lo <= 0.0) & (hi >= 0.0), -np.inf, np.inf), lo / step)
    t2 = np.where(still, np.inf, hi / step)
    enter = np.maximum(np.minimum(t1, t2).max(axis=-1), 0.0)
    leave = np.minimum(np.maximum(t1, t2).min(axis=-1), 1.0)
    return np.where(enter <= leave, enter, np.inf)
