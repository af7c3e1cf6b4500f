#!/usr/bin/env python3
"""filippov2024_cycles.py: the repeated cycles of Filippov, Sharma, Helmendach, Dijksman and
Cruz Hidalgo (Front. Phys. 12, 1412352 (2024), doi 10.3389/fphy.2024.1412352; data: github
lloxxa/DOI-10.3389-fphy.2024.1412352, Mushrooms/Sample_361/Cycles_RawData/{1Hz,5Hz,10Hz})
reduced to one row per loading cycle (issue 22, part 3). Python 3 standard library only.

Usage: filippov2024_cycles.py OUT.csv RAW.csv [RAW.csv ...]
(each RAW file one Anton Paar export, named ..._Fn15N_<f>Hz_<D>s.csv, D = 0_5 for 0.5 s).

What the files hold (read from the data, not from a description; the repository has none):
each file is 5 loading cycles of 5 intervals at the 15 N preload: approach at 0.5 mm/s from a
gap of 20 mm until the normal force reaches 15 N; a 10 s hold at a fixed gap; a torsional
oscillation of 10 degrees (the names' 10Deg) at f Hz for D s at the same gap (the names' <f>Hz_<D>s:
f D = 5 to 50 oscillations, the 'Cycles' of the repository's *_treated figures); a 10 s hold;
retraction at 0.5 mm/s back to 20 mm (the fifth to 25 mm). So the frequency is that of the
shear oscillation during the hold, not of the normal loading: the normal cycle is the same
slow one (period ~86 s + D) in every file.

Per cycle (the conventions of filippov2024_convert.py: Q > 0 compression, g_c the gap where the
approach force first exceeds CONTACT_N):
  delta_max  g_c - (gap at the end of the second hold) [mm]
  Q_max      the largest force on the approach [N] (the preload)
  Q_hold     the force at the end of the second hold [N] (just before the retraction)
  t_hold     from the end of the approach to the start of the retraction [s] (10 + D + 10)
  t_rest     from the retraction passing g_c to the next cycle's first contact [s] (empty for the
             last cycle)
  stroke     the gap travelled, max - min over the cycle [mm]
  Q_pulloff  the most negative force on the retraction [N]
"""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from filippov2024_convert import CONTACT_N, intervals  # noqa: E402


def name_of(path):
    """(f [Hz], D [s]) from ..._<f>Hz_<D>s.csv."""
    m = re.search(r"_(\d+)Hz_(\d+)(?:_(\d+))?s\.csv$", os.path.basename(path))
    if not m:
        sys.exit("%s: expected a name ending in _<f>Hz_<D>s.csv (D = 0_5 for 0.5)" % path)
    return float(m.group(1)), float(m.group(2) + ("." + m.group(3) if m.group(3) else ""))


def rows_of(path):
    f, D = name_of(path)
    iv = intervals(path)
    keys = sorted(iv)
    if len(keys) < 5 or len(keys) % 5:
        sys.exit("%s: %d intervals, expected cycles of 5" % (path, len(keys)))
    cyc = []
    for c in range(len(keys) // 5):
        k = keys[5 * c:5 * c + 5]
        app, ret = iv[k[0]], iv[k[4]]
        hold = iv[k[1]] + iv[k[2]] + iv[k[3]]
        if not app or not hold or not ret:
            sys.exit("%s: cycle %d: an empty interval" % (path, c + 1))
        i_c = next((i for i, r in enumerate(app) if r[0] > CONTACT_N), None)
        if i_c is None:
            sys.exit("%s: cycle %d: no contact on the approach" % (path, c + 1))
        gc, t_c = app[i_c][1], app[i_c][2]
        g_hold = hold[-1][1]
        # the retraction passes g_c: the first point at or above it
        t_out = next((t for F, g, t in ret if g >= gc), ret[-1][2])
        gaps = [g for F, g, t in app + hold + ret]
        cyc.append({"gc": gc, "t_c": t_c, "t_out": t_out,
                    "delta_max": gc - g_hold,
                    "Q_max": max(F for F, g, t in app + iv[k[1]]),
                    "Q_hold": hold[-1][0],
                    "t_hold": ret[0][2] - app[-1][2],
                    "stroke": max(gaps) - min(gaps),
                    "Q_pulloff": min(F for F, g, t in ret)})
    out = []
    for i, c in enumerate(cyc):
        rest = cyc[i + 1]["t_c"] - c["t_out"] if i + 1 < len(cyc) else None
        out.append((f, D, f * D, i + 1, c["delta_max"], c["Q_max"], c["Q_hold"], c["t_hold"],
                    rest, c["stroke"], c["Q_pulloff"]))
    return out


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__)
    rows = []
    for path in argv[2:]:
        r = rows_of(path)
        rows += r
        print("filippov2024_cycles: %s: %d cycles" % (os.path.basename(path), len(r)),
              file=sys.stderr)
    rows.sort(key=lambda r: (r[0], r[1], r[3]))
    srcs = sorted(set(os.path.basename(p) for p in argv[2:]))
    with open(argv[1], "w") as f:
        f.write("# Filippov, Sharma, Helmendach, Dijksman, Cruz Hidalgo, Front. Phys. 12, 1412352"
                " (2024), doi 10.3389/fphy.2024.1412352; data github.com/lloxxa/"
                "DOI-10.3389-fphy.2024.1412352, Mushrooms/Sample_361/Cycles_RawData (%d files:"
                " %s)\n" % (len(srcs), " ".join(srcs)))
        f.write("# 361-pillar array, preload 15 N; per loading cycle. frequency_Hz, osc_s: the"
                " torsional oscillation (10 deg) during the hold (not the normal loading);"
                " osc_cycles = their product\n# units: delta_max, stroke [mm]; Q_max, Q_hold, Q_pulloff"
                " [N] (Q > 0 compression); t_hold, t_rest [s]; derived by"
                " validation/filippov2024_cycles.py\n")
        f.write("frequency_Hz,osc_s,osc_cycles,cycle,delta_max,Q_max,Q_hold,t_hold,t_rest,stroke,"
                "Q_pulloff\n")
        for r in rows:
            f.write("%g,%g,%g,%d,%.5g,%.5g,%.5g,%.4g,%s,%.5g,%.6g\n" % (
                r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7],
                "" if r[8] is None else "%.4g" % r[8], r[9], r[10]))


if __name__ == "__main__":
    main(sys.argv)
