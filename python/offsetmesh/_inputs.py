"""Checks of the caller's arrays (ValueError naming the entity) and the Triangle-style .poly text
the module hands to data_input for them."""
import math
import numbers

import numpy as np


def points_array(name, value, allow_empty=False):
    """VALUE as an (n, 2) float64 array of finite coordinates; ValueError naming NAME otherwise."""
    try:
        a = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise ValueError(f"{name}: not an array of numbers ({e})") from None
    if a.ndim != 2 or a.shape[1] != 2:
        raise ValueError(f"{name}: shape {a.shape}; expected (n, 2), one row x, y per point")
    if a.shape[0] == 0 and not allow_empty:
        raise ValueError(f"{name}: empty; a domain needs at least 3 vertices")
    bad = ~np.isfinite(a).all(axis=1)
    if bad.any():
        i = int(np.argmax(bad))
        raise ValueError(f"{name}: row {i} is ({a[i, 0]!r}, {a[i, 1]!r}); coordinates must be finite (no NaN or infinity)")
    return a


def index_array(name, value, columns, count, what="vertex"):
    """VALUE as an (m, COLUMNS) int array of indices in 0..COUNT-1; ValueError naming NAME otherwise."""
    a = np.asarray(value)
    if a.size == 0:
        a = a.reshape(0, columns)
    if a.ndim != 2 or a.shape[1] != columns:
        raise ValueError(f"{name}: shape {a.shape}; expected (m, {columns}), one row of {columns} {what} indices each")
    if a.dtype.kind == "f":
        if not np.isfinite(a).all() or (a != np.round(a)).any():
            i = int(np.argmax((~np.isfinite(a) | (a != np.round(a))).any(axis=1)))
            raise ValueError(f"{name}: row {i} is {a[i].tolist()}; indices must be integers")
    elif a.dtype.kind not in "iu":
        raise ValueError(f"{name}: dtype {a.dtype}; expected integer {what} indices")
    a = a.astype(np.int64)
    out = (a < 0) | (a >= count)
    if out.any():
        i = int(np.argmax(out.any(axis=1)))
        raise ValueError(f"{name}: row {i} is {a[i].tolist()}; {what} indices run from 0 to {count - 1}")
    return a


def marker_array(name, value, count):
    a = np.asarray(value)
    if a.ndim == 2 and a.shape[1] == 1:
        a = a[:, 0]
    if a.ndim != 1 or a.shape[0] != count:
        raise ValueError(f"{name}: shape {a.shape}; expected ({count},), one marker per segment")
    if a.dtype.kind == "f":
        if not np.isfinite(a).all() or (a != np.round(a)).any():
            raise ValueError(f"{name}: markers must be integers")
    elif a.dtype.kind not in "iu":
        raise ValueError(f"{name}: dtype {a.dtype}; expected integer markers")
    return a.astype(np.int64)


def regions_array(name, value):
    """Triangle's regions: rows x, y, attribute[, max area] (area <= 0: no constraint)."""
    a = np.asarray(value, dtype=np.float64)
    if a.size == 0:
        return a.reshape(0, 4)
    if a.ndim != 2 or a.shape[1] not in (3, 4):
        raise ValueError(f"{name}: shape {a.shape}; expected (r, 3) or (r, 4): x, y, attribute[, max area]")
    bad = ~np.isfinite(a).all(axis=1)
    if bad.any():
        i = int(np.argmax(bad))
        raise ValueError(f"{name}: row {i} is {a[i].tolist()}; values must be finite")
    if a.shape[1] == 3:
        a = np.hstack([a, np.zeros((a.shape[0], 1))])
    return a


def number(value):
    return repr(float(value))


def poly_text(vertices, segments, markers, holes, regions):
    """The Triangle .poly file of the arrays (vertices numbered from 0)."""
    out = [f"{len(vertices)} 2 0 0"]
    out += [f"{i} {number(x)} {number(y)}" for i, (x, y) in enumerate(vertices)]
    out.append(f"{len(segments)} 1")
    out += [f"{i} {a} {b} {m}" for i, ((a, b), m) in enumerate(zip(segments.tolist(), markers.tolist()))]
    out.append(f"{len(holes)}")
    out += [f"{i} {number(x)} {number(y)}" for i, (x, y) in enumerate(holes)]
    out.append(f"{len(regions)}")
    for i, (x, y, attribute, area) in enumerate(regions):
        out.append(f"{i} {number(x)} {number(y)} {number(attribute)} {number(area if area > 0 else -1)}")
    return "\n".join(out) + "\n"


def triangle_style(d, name="the Triangle-style dict"):
    """The .poly text of a dict with Triangle's keys: vertices, segments, segment_markers, holes,
    regions (the `triangle` wrapper's input)."""
    if "vertices" not in d:
        raise ValueError(f"{name}: no 'vertices'")
    unknown = sorted(set(d) - {"vertices", "segments", "segment_markers", "holes", "regions", "vertex_markers"})
    if unknown:
        raise ValueError(f"{name}: unknown key(s) {', '.join(map(repr, unknown))}; expected vertices, segments, "
                         "segment_markers, holes, regions")
    vertices = points_array("vertices", d["vertices"])
    n = len(vertices)
    if n < 3:
        raise ValueError(f"vertices: {n} row(s); a domain needs at least 3 vertices")
    segments = d.get("segments")
    if segments is None:
        segments = np.column_stack([np.arange(n), (np.arange(n) + 1) % n])
    segments = index_array("segments", segments, 2, n)
    if len(segments) == 0:
        raise ValueError("segments: empty; give the boundary segments, or leave segments out for the closed "
                         "polygon through the vertices in order")
    markers = d.get("segment_markers")
    markers = np.ones(len(segments), dtype=np.int64) if markers is None else marker_array("segment_markers", markers, len(segments))
    holes = points_array("holes", d["holes"], allow_empty=True) if d.get("holes") is not None else np.zeros((0, 2))
    regions = regions_array("regions", d["regions"]) if d.get("regions") is not None else np.zeros((0, 4))
    return poly_text(vertices, segments, markers, holes, regions), vertices


def is_number(x):
    return isinstance(x, numbers.Real) and not isinstance(x, bool)


def positive_number(name, x):
    if not is_number(x) or not math.isfinite(float(x)) or float(x) <= 0:
        raise ValueError(f"{name}: {x!r}; expected a positive finite number")
    return float(x)
