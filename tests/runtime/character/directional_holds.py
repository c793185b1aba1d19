#!/usr/bin/env python3
"""directional_holds.py FRAMES.jsonl LEVELS HEADING_DEG [--json OUT]

Per hold of a make_traces.py --sweep trace (1 s ramps, 2 s holds, levels up then down;
the last 1.5 s of each hold): the requested speed, the delivered speed (median of
puppet-run's delivered_speed, signed along the request), and the heading error (median
of the angle between the delivered ground velocity, frame.delivered_velocity, and the
stick's direction of travel, HEADING_DEG about +Y from +Z), in degrees. Prints a table
line per hold; --json writes them as a list."""
import json
import math
import statistics
import sys


def holds(path, levels, heading_deg):
    frames = [json.loads(line) for line in open(path)]
    h = math.radians(heading_deg)
    want = (math.sin(h), math.cos(h))
    out = []
    for i, lv in enumerate(levels + levels[-2::-1]):
        t0, t1 = 2.5 + 3 * i, 4.0 + 3 * i
        fr = [f for f in frames if t0 <= f["t"] < t1]
        d = [f["delivered_speed"] for f in fr if f["delivered_speed"] is not None]
        errs = []
        for f in fr:
            v = f.get("delivered_velocity")
            if v is None or math.hypot(v[0], v[1]) < 0.05:
                continue
            a = math.atan2(v[0], v[1]) - math.atan2(want[0], want[1])
            errs.append(abs(math.degrees(math.atan2(math.sin(a), math.cos(a)))))
        req = sum(f["requested_speed"] for f in fr) / max(1, len(fr))
        med = statistics.median(d) if d else float("nan")
        herr = statistics.median(errs) if errs else float("nan")
        out.append({"level": lv, "requested": req, "delivered": med,
                    "speed_error_pct": 100.0 * (med - req) / req if req > 0 else float("nan"),
                    "heading_error_deg": herr, "samples": len(d),
                    "inside": all(f["inside"] for f in fr)})
    return out


if __name__ == "__main__":
    if len(sys.argv) not in (4, 6):
        sys.exit(__doc__)
    res = holds(sys.argv[1], [float(v) for v in sys.argv[2].split(",")], float(sys.argv[3]))
    for r in res:
        print("  hold %.2f m/s: requested %.3f, delivered %.3f (%+.1f%%), heading error %.1f deg, %d samples%s" % (
            r["level"], r["requested"], r["delivered"], r["speed_error_pct"], r["heading_error_deg"], r["samples"],
            "" if r["inside"] else ", outside the border"))
    if len(sys.argv) == 6 and sys.argv[4] == "--json":
        json.dump(res, open(sys.argv[5], "w"), indent=1)
