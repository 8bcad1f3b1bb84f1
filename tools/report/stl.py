"""A minimal STL reader (ASCII and binary) and the 2-D geometry the trajectory plots need."""

import re
import struct

import numpy as np

from common import warn


def read_stl(path):
    """Triangles (n, 3, 3) of a binary or ASCII STL file."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        warn(f"{path}: {e}")
        return np.zeros((0, 3, 3))
    if len(data) >= 84:
        n = struct.unpack_from("<I", data, 80)[0]
        if 84 + 50 * n == len(data):
            rec = np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")])
            return np.frombuffer(data, dtype=rec, count=n, offset=84)["v"].astype(float)
    verts = re.findall(rb"vertex\s+(\S+)\s+(\S+)\s+(\S+)", data)
    v = np.array([[float(a), float(b), float(c)] for a, b, c in verts])
    return v[: len(v) // 3 * 3].reshape(-1, 3, 3) if len(v) else np.zeros((0, 3, 3))


def section_segments(tris, axis, level):
    """Segments where the triangles cut the plane coordinate[axis] == level, as (m, 2, 3)."""
    segs = []
    for t in tris:
        d = t[:, axis] - level
        pts = []
        for i in range(3):
            a, b = t[i], t[(i + 1) % 3]
            da, db = d[i], d[(i + 1) % 3]
            if da == 0.0:
                pts.append(a)
            if (da < 0 < db) or (db < 0 < da):
                s = da / (da - db)
                pts.append(a + s * (b - a))
        if len(pts) >= 2:
            segs.append([pts[0], pts[1]])
    return np.array(segs) if segs else np.zeros((0, 2, 3))


def quat_matrix(q):
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def box_corners(center, size, q):
    c = np.array(center, float)
    h = 0.5 * np.array(size, float)
    R = quat_matrix(q)
    return np.array([c + R @ (h * np.array(s)) for s in np.array(np.meshgrid([-1, 1], [-1, 1], [-1, 1])).T.reshape(-1, 3)])


def hull2d(pts):
    pts = sorted(set(map(tuple, np.round(pts, 9))))
    if len(pts) < 3:
        return np.array(pts)

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])




def entry_triangles(entry):
    """Triangles (n, 3, 3) in the world of one scenario.json mesh entry: {"file"} (an STL; other
    formats are skipped with a warning), or an SDF shape {"vertices", "triangles"}, placed by its
    "scale", "q" [w, x, y, z] and "p" when present (docs/maps.md section 5)."""
    if isinstance(entry, str):
        entry = {"file": entry}
    path = entry.get("file") or ""
    if path:
        if not path.lower().endswith(".stl"):
            warn(f"{path}: only STL meshes are drawn, skipped")
            return np.zeros((0, 3, 3))
        tris = read_stl(path)
    else:
        v = np.array(entry.get("vertices", []), float).reshape(-1, 3)
        t = np.array(entry.get("triangles", []), int).reshape(-1, 3)
        tris = v[t] if len(t) else np.zeros((0, 3, 3))
    if "p" in entry:
        s = np.array(entry.get("scale", [1, 1, 1]), float)
        r = quat_matrix(entry.get("q", [1, 0, 0, 0]))
        tris = (tris * s) @ r.T + np.array(entry["p"], float)
    return tris
