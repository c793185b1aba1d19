#!/usr/bin/env python3
"""check_gen_glb.py: an independent check of a generated character against its design
figures, computed from the .glb alone with the Python standard library (no project code).

    check_gen_glb.py FILE.glb DESIGN.json [--hock-min METRES] [--gait]

Reads the glTF binary (nodes, skin, mesh, animations), poses every key of every
locomotion clip by forward kinematics (LINEAR / STEP keys, slerp for rotations) and
skins the mesh, then checks for each contact of design.json:
  - the planted foot slides backward (along -forward) at the design speed within 1%,
    with no sideways or vertical drift, over every frame of its stance;
  - the contact measured from the motion (foot at its lowest and moving at the design
    speed) matches the design interval within one frame, so the duty factor does too;
  - the foot's own vertices touch the ground while planted (lowest point within 5 mm of
    0) and the swing lifts it; the whole mesh never goes below the ground;
  - with --hock-min, the foot's parent joint (hock, wrist) stays above that height.
With --gait, the quadruped's gaits are checked from the measured contacts: the walk has
three or more paws down at every key, the trot moves diagonal pairs together, the gallop
has a flight phase. Exits 0 when everything holds, 1 otherwise (each failure printed).
"""
import json
import math
import struct
import sys

COMPONENTS = {5120: ('b', 1), 5121: ('B', 1), 5122: ('h', 2), 5123: ('H', 2), 5125: ('I', 4), 5126: ('f', 4)}
WIDTH = {'SCALAR': 1, 'VEC2': 2, 'VEC3': 3, 'VEC4': 4, 'MAT4': 16}


def read_glb(path):
    data = open(path, 'rb').read()
    magic, version, length = struct.unpack_from('<4sII', data, 0)
    if magic != b'glTF' or version != 2 or length != len(data):
        raise ValueError('%s: not a glTF 2.0 binary' % path)
    off, doc, binary = 12, None, b''
    while off < length:
        clen, ctype = struct.unpack_from('<II', data, off)
        chunk = data[off + 8:off + 8 + clen]
        if ctype == 0x4E4F534A:
            doc = json.loads(chunk.decode('utf-8'))
        elif ctype == 0x004E4942:
            binary = chunk
        off += 8 + clen
    return doc, binary


def accessor(doc, binary, index):
    acc = doc['accessors'][index]
    view = doc['bufferViews'][acc['bufferView']]
    fmt, size = COMPONENTS[acc['componentType']]
    width = WIDTH[acc['type']]
    stride = view.get('byteStride', size * width)
    base = view.get('byteOffset', 0) + acc.get('byteOffset', 0)
    out = []
    for i in range(acc['count']):
        vals = struct.unpack_from('<%d%s' % (width, fmt), binary, base + i * stride)
        if acc.get('normalized'):
            scale = float((1 << (8 * size - (1 if fmt.islower() else 0))) - 1)
            vals = tuple(max(v / scale, -1.0) for v in vals)
        out.append(vals)
    return out


def quat_matrix(t, q, s):
    x, y, z, w = q
    n = math.sqrt(x * x + y * y + z * z + w * w) or 1.0
    x, y, z, w = x / n, y / n, z / n, w / n
    r = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
         [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
         [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
    return [[r[i][0] * s[0], r[i][1] * s[1], r[i][2] * s[2], t[i]] for i in range(3)] + [[0.0, 0.0, 0.0, 1.0]]


def mat_mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def slerp(a, b, u):
    d = sum(x * y for x, y in zip(a, b))
    if d < 0:
        b, d = [-x for x in b], -d
    if d > 0.9995:
        r = [x + u * (y - x) for x, y in zip(a, b)]
    else:
        th = math.acos(min(1.0, d))
        sa, sb = math.sin((1 - u) * th) / math.sin(th), math.sin(u * th) / math.sin(th)
        r = [sa * x + sb * y for x, y in zip(a, b)]
    n = math.sqrt(sum(x * x for x in r))
    return [x / n for x in r]


class Character:
    def __init__(self, path):
        self.doc, self.bin = read_glb(path)
        doc = self.doc
        self.nodes = doc['nodes']
        self.parent = {c: i for i, n in enumerate(self.nodes) for c in n.get('children', [])}
        self.index = {n.get('name'): i for i, n in enumerate(self.nodes)}
        order, seen = [], set()

        def visit(i):
            if i in seen:
                return
            if i in self.parent:
                visit(self.parent[i])
            seen.add(i)
            order.append(i)
        for i in range(len(self.nodes)):
            visit(i)
        self.order = order
        skin = doc['skins'][0]
        self.joints = skin['joints']
        self.ibm = [[[m[c * 4 + r] for c in range(4)] for r in range(4)] for m in accessor(doc, self.bin, skin['inverseBindMatrices'])]
        prim = doc['meshes'][0]['primitives'][0]
        self.pos = accessor(doc, self.bin, prim['attributes']['POSITION'])
        self.vj = accessor(doc, self.bin, prim['attributes']['JOINTS_0'])
        self.vw = accessor(doc, self.bin, prim['attributes']['WEIGHTS_0'])
        self.clips = {a.get('name'): a for a in doc.get('animations', [])}

    def tracks(self, name):
        an = self.clips[name]
        out = {}
        for ch in an['channels']:
            smp = an['samplers'][ch['sampler']]
            times = [t[0] for t in accessor(self.doc, self.bin, smp['input'])]
            vals = accessor(self.doc, self.bin, smp['output'])
            interp = smp.get('interpolation', 'LINEAR')
            if interp == 'CUBICSPLINE':
                vals = vals[1::3]
            out[(ch['target']['node'], ch['target']['path'])] = (times, vals, interp)
        return out

    @staticmethod
    def sample(tracks, key, time, default):
        if key not in tracks:
            return default
        times, vals, interp = tracks[key]
        if time <= times[0]:
            return list(vals[0])
        if time >= times[-1]:
            return list(vals[-1])
        lo, hi = 0, len(times) - 1
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if times[mid] <= time:
                lo = mid
            else:
                hi = mid
        u = (time - times[lo]) / (times[hi] - times[lo])
        if interp == 'STEP' or u <= 1e-9:
            return list(vals[lo])
        if key[1] == 'rotation':
            return slerp(vals[lo], vals[hi], u)
        return [a + u * (b - a) for a, b in zip(vals[lo], vals[hi])]

    def world(self, tracks, time):
        w = {}
        for i in self.order:
            n = self.nodes[i]
            if 'matrix' in n:
                m = n['matrix']
                local = [[m[c * 4 + r] for c in range(4)] for r in range(4)]
            else:
                local = quat_matrix(self.sample(tracks, (i, 'translation'), time, n.get('translation', [0, 0, 0])),
                                    self.sample(tracks, (i, 'rotation'), time, n.get('rotation', [0, 0, 0, 1])),
                                    self.sample(tracks, (i, 'scale'), time, n.get('scale', [1, 1, 1])))
            w[i] = mat_mul(w[self.parent[i]], local) if i in self.parent else local
        return w

    def skinned_min_y(self, world, vertices):
        rows = [mat_mul(world[j], self.ibm[k])[1] for k, j in enumerate(self.joints)]
        lo = math.inf
        for v in vertices:
            p, js, ws = self.pos[v], self.vj[v], self.vw[v]
            y = 0.0
            for j, wt in zip(js, ws):
                if wt:
                    r = rows[j]
                    y += wt * (r[0] * p[0] + r[1] * p[1] + r[2] * p[2] + r[3])
            lo = min(lo, y)
        return lo


def in_interval(start, end, r):
    """r (in [0, 1]) inside the contact [start, end], which may wrap around 1."""
    if start <= end:
        return start - 1e-6 <= r <= end + 1e-6
    return r >= start - 1e-6 or r <= end + 1e-6


def main(argv):
    args = list(argv[1:])
    hock_min, gait = None, False
    if '--hock-min' in args:
        i = args.index('--hock-min')
        hock_min = float(args[i + 1])
        del args[i:i + 2]
    if '--gait' in args:
        gait = True
        args.remove('--gait')
    if len(args) != 2:
        print(__doc__)
        return 2
    ch = Character(args[0])
    design = json.load(open(args[1]))
    fwd_axis = {'+z': (0, 0, 1), '-z': (0, 0, -1), '+x': (1, 0, 0), '-x': (-1, 0, 0)}[design['forward']]
    fps = float(design['fps'])
    failures = []

    def fail(msg):
        failures.append(msg)
        print('FAIL ' + msg)

    all_vertices = range(len(ch.pos))
    for clip in design['clips']:
        name = clip['name']
        if name not in ch.clips:
            fail('%s: no animation of that name in the file' % name)
            continue
        if not clip.get('locomotion'):
            continue
        N = clip['frames']
        speed = clip['design_speed']
        tr = ch.tracks(name)
        last_time = max(t[0][-1] for t in tr.values()) if tr else 0.0
        if abs(last_time * fps - N) > 1e-3:
            fail('%s: %g s long, design says %d frames' % (name, last_time, N))
        worlds = [ch.world(tr, k / fps) for k in range(N + 1)]
        root = [n for n in range(len(ch.nodes)) if n not in ch.parent and 'mesh' not in ch.nodes[n]][0]
        for k in range(N + 1):
            if any(abs(worlds[k][root][i][3] - worlds[0][root][i][3]) > 1e-6 for i in range(3)):
                fail('%s: the root moves (the clip is not in place)' % name)
                break
        mesh_lo = min(ch.skinned_min_y(worlds[k], all_vertices) for k in range(0, N, 4))
        if not -0.005 <= mesh_lo <= 0.005:
            fail('%s: lowest point of the mesh %.4f m, expected ~0' % (name, mesh_lo))
        planted_sets = [set() for _ in range(N)]
        duty_total, lines = 0.0, []
        for ct in clip['contacts']:
            j = ch.index.get(ct['joint'])
            if j is None:
                fail('%s: contact joint %s not in the file' % (name, ct['joint']))
                continue
            p = [(w[j][0][3], w[j][1][3], w[j][2][3]) for w in worlds]
            ymin = min(q[1] for q in p[:N])
            # stance from the design interval: every frame [k, k+1] inside it
            vmin, vmax, drift, ys = math.inf, -math.inf, 0.0, []
            whole = ct['start'] == 0 and ct['end'] >= 1
            for k in range(N):
                if whole or (in_interval(ct['start'], ct['end'], k / N) and in_interval(ct['start'], ct['end'], (k + 1) / N)):
                    v = [(b - a) * fps for a, b in zip(p[k], p[k + 1])]
                    back = -sum(a * b for a, b in zip(v, fwd_axis))
                    side = math.sqrt(max(0.0, sum(a * a for a in v) - back * back))
                    vmin, vmax, drift = min(vmin, back), max(vmax, back), max(drift, side)
                    ys += [p[k][1], p[k + 1][1]]
            if vmin > vmax:
                fail('%s %s: no stance frames in the design interval' % (name, ct['joint']))
                continue
            tol = 0.01 * speed + 1e-4
            if vmin < speed - tol or vmax > speed + tol or drift > tol:
                fail('%s %s: stance speed %.4f..%.4f m/s (drift %.4f), design %.4f' % (name, ct['joint'], vmin, vmax, drift, speed))
            if max(ys) - min(ys) > 1e-3 or min(ys) > ymin + 1e-3:
                fail('%s %s: planted at %.4f..%.4f m, lowest %.4f' % (name, ct['joint'], min(ys), max(ys), ymin))
            # contact measured from the motion: at the lowest height and moving at the design speed
            planted = []
            for k in range(N):
                low = p[k][1] <= ymin + 1e-3
                vb = -sum((a - b) * fps * c for a, b, c in zip(p[k], p[(k - 1) % N], fwd_axis))
                va = -sum((b - a) * fps * c for a, b, c in zip(p[k], p[k + 1], fwd_axis))
                planted.append(low and (abs(vb - speed) <= tol or abs(va - speed) <= tol))
            count = sum(planted)
            duty = count / N if count < N else 1.0
            # keys planted = stance frames + 1 (both ends), design duty in frames
            expect = round(ct['duty'] * N) + (0 if ct['duty'] >= 1 else 1)
            if abs(count - min(expect, N)) > 1:
                fail('%s %s: %d keys planted, design duty %.4f (%d keys)' % (name, ct['joint'], count, ct['duty'], expect))
            for k in range(N):
                if planted[k]:
                    planted_sets[k].add(ct['joint'])
            duty_total += ct['duty']
            # the paw's own vertices touch the ground while planted; the swing lifts it
            own = [v for v in all_vertices if any(jj == ch.joints.index(j) and wt > 0.5 for jj, wt in zip(ch.vj[v], ch.vw[v]))]
            lows = [ch.skinned_min_y(worlds[k], own) for k in range(N) if planted[k]]
            if own and lows and not (-0.005 <= max(lows) <= 0.005 and min(lows) >= -0.005):
                fail('%s %s: planted, its lowest vertex at %.4f..%.4f m' % (name, ct['joint'], min(lows), max(lows)))
            lift = max(q[1] for q in p[:N]) - ymin
            if count < N and lift < 0.02:
                fail('%s %s: the swing lifts it %.3f m only' % (name, ct['joint'], lift))
            hock = ''
            if hock_min is not None:
                hp = ch.parent[j]
                hy = min(w[hp][1][3] for w in worlds)
                hock = ', %s >= %.3f m' % (ch.nodes[hp]['name'], hy)
                if hy < hock_min:
                    fail('%s %s: its parent %s comes down to %.3f m (< %.3f)' % (name, ct['joint'], ch.nodes[hp]['name'], hy, hock_min))
            lines.append('  %-12s %-18s stance %.4f..%.4f m/s, planted y %.4f, %2d/%d keys, lowest vertex %.4f%s'
                         % (name, ct['joint'], vmin, vmax, ymin, count, N, min(lows) if lows else math.nan, hock))
        mean_duty = duty_total / max(1, len(clip['contacts']))
        if abs(mean_duty - clip['duty_factor']) > 1e-4:
            fail('%s: duty factor %.4f, contacts give %.4f' % (name, clip['duty_factor'], mean_duty))
        print('%s: design %.4f m/s, duty %.4f, mesh lowest %.4f m' % (name, speed, clip['duty_factor'], mesh_lo))
        print('\n'.join(lines))
        if gait and len(clip['contacts']) == 4 and speed > 0:
            down = [len(s) for s in planted_sets]
            pattern = ''.join(str(d) for d in down)
            print('  paws down per key: ' + pattern)
            if name == 'walk' and min(down) < 3:
                fail('walk: only %d paws down at some key (a walk keeps three down)' % min(down))
            if name == 'trot':
                pairs = [('hind_paw_l', 'front_paw_r'), ('hind_paw_r', 'front_paw_l')]
                for a, b in pairs:
                    if any((a in s) != (b in s) for s in planted_sets):
                        fail('trot: %s and %s do not move together' % (a, b))
                if max(down) > 2 and sum(1 for d in down if d > 2) > 2:
                    fail('trot: more than two paws down too often')
            if name == 'gallop' and min(down) != 0:
                fail('gallop: no flight phase (a key with no paw down)')
    if failures:
        print('%d failure(s)' % len(failures))
        return 1
    print('ok')
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
