#!/usr/bin/env python3
"""bvh_root_path.py FILE SCALE FIRST LAST: the root's travel and turn over source frames
FIRST..LAST of a BVH file, computed from the text alone (python stdlib, no project code),
to check puppet-bake's root-motion extraction against (tests/bake/test_bvh.c).

Prints one line: "duration=S chord=M speed=V turn=D path_turn=P" where
  chord      horizontal distance (metres: file units * SCALE) between the root positions at
             FIRST and LAST; speed = chord / duration;
  turn       the body's net turn in degrees (positive from +Z towards +X): the root's
             rotation matrices from its Euler channels (in file order) at FIRST and LAST,
             the relative rotation R(LAST) R(FIRST)^T applied to +Z and projected on the
             ground: its heading, within (-180, 180];
  path_turn  the change of direction of the path: total-least-squares lines through each
             half of the horizontal root positions, the angle between them doubled (what a
             path-based heading would say; printed to show why it is not used)."""
import math
import sys


def axis_matrix(axis, deg):
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    if axis == "x":
        return [[1, 0, 0], [0, c, -s], [0, s, c]]
    if axis == "y":
        return [[c, 0, s], [0, 1, 0], [-s, 0, c]]
    return [[c, -s, 0], [s, c, 0], [0, 0, 1]]


def mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def transpose(a):
    return [[a[j][i] for j in range(3)] for i in range(3)]


def read_root(path):
    with open(path, errors="replace") as f:
        text = f.read()
    head, _, motion = text.partition("MOTION")
    toks = head.split()
    root_channels = None
    i = 0
    while i < len(toks):
        if toks[i] == "CHANNELS":
            n = int(toks[i + 1])
            if root_channels is None:
                root_channels = [c.lower() for c in toks[i + 2:i + 2 + n]]
            i += 2 + n
            continue
        i += 1
    lines = motion.strip().splitlines()
    frame_time = float(lines[1].split(":")[1])
    rows = [[float(v) for v in ln.split()] for ln in lines[2:] if ln.strip()]
    ix, iz = root_channels.index("xposition"), root_channels.index("zposition")
    rot = [(k, c[0]) for k, c in enumerate(root_channels) if c.endswith("rotation")]
    frames = []
    for r in rows:
        m = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
        for k, axis in rot:  # R = R1 * R2 * R3 in channel order
            m = mul(m, axis_matrix(axis, r[k]))
        frames.append(((r[ix], r[iz]), m))
    return frame_time, frames


def fitted_heading(points):
    n = len(points)
    mx = sum(p[0] for p in points) / n
    mz = sum(p[1] for p in points) / n
    sxx = sum((p[0] - mx) ** 2 for p in points)
    szz = sum((p[1] - mz) ** 2 for p in points)
    sxz = sum((p[0] - mx) * (p[1] - mz) for p in points)
    ang = 0.5 * math.atan2(2 * sxz, sxx - szz)
    ux, uz = math.cos(ang), math.sin(ang)
    cx, cz = points[-1][0] - points[0][0], points[-1][1] - points[0][1]
    if ux * cx + uz * cz < 0:
        ux, uz = -ux, -uz
    return math.atan2(ux, uz)


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


def main():
    path, scale, first, last = sys.argv[1], float(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
    frame_time, frames = read_root(path)
    part = frames[first:last + 1]
    pts = [(x * scale, z * scale) for (x, z), _ in part]
    duration = (last - first) * frame_time
    chord = math.hypot(pts[-1][0] - pts[0][0], pts[-1][1] - pts[0][1])
    rel = mul(part[-1][1], transpose(part[0][1]))
    turn = math.atan2(rel[0][2], rel[2][2])  # rel * (0, 0, 1), on the ground
    n = len(part)
    mid = (n - 1) // 2
    path_turn = 2 * wrap(fitted_heading(pts[mid:]) - fitted_heading(pts[:mid + 1]))
    print("duration=%.6f chord=%.6f speed=%.6f turn=%.4f path_turn=%.4f" % (
        duration, chord, chord / duration, math.degrees(turn), math.degrees(path_turn)))


if __name__ == "__main__":
    main()
