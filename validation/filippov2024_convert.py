#!/usr/bin/env python3
"""filippov2024_convert.py: the rheometer curves of Filippov, Sharma, Helmendach, Dijksman and
Cruz Hidalgo (Front. Phys. 12, 1412352 (2024), doi 10.3389/fphy.2024.1412352; data: github
lloxxa/DOI-10.3389-fphy.2024.1412352, Mushrooms/Sample_361/Fn_Rawdata) turned into setae's
CSV forms (issue 20). Python 3 standard library only.

Usage: filippov2024_convert.py OUTDIR RAW_Fn5N.csv [RAW_Fn7_5N.csv ...]
(each RAW file is one preload's Anton Paar export: 'Interval and data points' blocks of
Normal Force [N], Gap [mm], Time [s]; the preload is read from the name, ..._Fn7_5N.csv =
7.5 N).

Each file holds 5 cycles of 5 intervals: approach at 0.5 mm/s until the normal force reaches
the preload, three holds at a fixed gap (10 s each; the name's 5Hz_10Deg: a torsional
oscillation during the middle hold, which setae does not model: its points are left out), and
retraction at 0.5 mm/s. Sign
convention of setae: Q > 0 pushes (compression), Q < 0 pulls; the approach
delta = g_c - gap, with g_c the gap at which the approach force first exceeds CONTACT_N (the
first contact), so delta_max = g_c - (gap at the end of the hold).

Writes into OUTDIR:
  s361_FnP_cycle1_hold.csv    t,Q   the first cycle's hold (t = 0 half-way through the approach,
                                    which setae's step-hold-retract makes a step)
  s361_FnP_cycle1_t.csv       t,Q   the first cycle's retraction (t from the start of the
                                    retraction), every point of the export (0.05 s apart)
  s361_FnP_cycle1_delta.csv   delta,Q  the same against the approach
  s361_pulloff.csv            protocol.delta_max,Q_pulloff,sigma: per preload, the mean over
                              the 5 cycles of delta_max and of the pull-off force (the most
                              negative Q on retraction), sigma the standard deviation of the
                              pull-off over the cycles; '#' lines give the preload and the
                              cycles' numbers.
"""
import math
import os
import re
import sys

CONTACT_N = 0.05  # [N]: the approach force that marks the first contact (noise is ~0.005 N)


def intervals(path):
    """{interval number: [(F [N], gap [mm], t [s]), ...]} of an Anton Paar CSV export."""
    out, cur = {}, None
    with open(path, newline="") as f:
        for line in f:
            fields = [x.strip() for x in line.rstrip("\r\n").split(",")]
            if fields and fields[0].startswith("Interval and data points"):
                cur = int(fields[1])
                out[cur] = []
                continue
            if cur is None or len(fields) < 5 or not fields[1].isdigit():
                continue
            try:
                row = (float(fields[2]), float(fields[3]), float(fields[4]))
            except ValueError:
                continue  # a point the instrument left empty
            if all(math.isfinite(v) for v in row):
                out[cur].append(row)
    return out


def cycles(iv):
    """The cycles (approach, hold rows, retraction) of 5 intervals each."""
    keys = sorted(iv)
    res = []
    for c in range(len(keys) // 5):
        k = keys[5 * c:5 * c + 5]
        # the hold without its middle interval, the torsional oscillation (5 Hz, sampled at
        # 10 Hz: the force scatters over four branches there)
        res.append((iv[k[0]], iv[k[1]] + iv[k[3]], iv[k[4]]))
    return res


def preload_of(path):
    m = re.search(r"Fn(\d+)(?:_(\d+))?N\.csv$", os.path.basename(path))
    if not m:
        sys.exit("%s: expected a name ending in FnP.csv or FnP_Q.csv (the preload)" % path)
    return float(m.group(1) + ("." + m.group(2) if m.group(2) else ""))


def write(path, header, rows):
    with open(path, "w") as f:
        f.write(header)
        for r in rows:
            f.write(",".join("%.6g" % v for v in r) + "\n")


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__)
    outdir = argv[1]
    os.makedirs(outdir, exist_ok=True)
    summary = []
    for path in argv[2:]:
        P = preload_of(path)
        tag = ("%g" % P).replace(".", "_")
        cyc = cycles(intervals(path))
        if not cyc:
            sys.exit("%s: no cycle of 5 intervals" % path)
        dmax, pull = [], []
        for i, (app, hold, ret) in enumerate(cyc):
            gc = next((g for F, g, t in app if F > CONTACT_N), None)
            if gc is None or not hold or not ret:
                sys.exit("%s: cycle %d: no contact on the approach" % (path, i + 1))
            g_hold = hold[-1][1]
            dmax.append(gc - g_hold)
            pull.append(min(F for F, g, t in ret))
            if i == 0:
                # the hold against setae's step: t = 0 when the approach is half done
                th = next(t for F, g, t in app if gc - g >= 0.5 * (gc - g_hold))
                note = ("# Filippov et al., Front. Phys. 12, 1412352 (2024), doi 10.3389/"
                        "fphy.2024.1412352; derived from %s, cycle 1, the 30 s hold at "
                        "delta_max = %.4f mm\n# units: t [s] from the half-way point of the "
                        "approach (setae's step), Q [N] (compression > 0)\n"
                        % (os.path.basename(path), gc - g_hold))
                write(os.path.join(outdir, "s361_Fn%s_cycle1_hold.csv" % tag), note + "t,Q\n",
                      [(t - th, F) for F, g, t in hold])
                t0 = ret[0][2]
                src = os.path.basename(path)
                note = ("# Filippov et al., Front. Phys. 12, 1412352 (2024), doi 10.3389/"
                        "fphy.2024.1412352; derived from %s, cycle 1, retraction at 0.5 mm/s\n"
                        "# units: t [s] from the start of the retraction, delta [mm] = g_c - gap"
                        " (g_c = %.4f mm, first contact), Q [N] (compression > 0)\n" % (src, gc))
                write(os.path.join(outdir, "s361_Fn%s_cycle1_t.csv" % tag), note + "t,Q\n",
                      [(t - t0, F) for F, g, t in ret])
                # delta must change from point to point (a repeated gap is dropped)
                drows, last = [], None
                for F, g, t in ret:
                    d = gc - g
                    if last is None or d != last:
                        drows.append((d, F))
                        last = d
                write(os.path.join(outdir, "s361_Fn%s_cycle1_delta.csv" % tag),
                      note + "delta,Q\n", drows)
        n = len(pull)
        mp = sum(pull) / n
        sd = math.sqrt(sum((p - mp) ** 2 for p in pull) / (n - 1)) if n > 1 else abs(mp)
        summary.append((P, sum(dmax) / n, mp, sd, dmax, pull))
    summary.sort()
    with open(os.path.join(outdir, "s361_pulloff.csv"), "w") as f:
        f.write("# Filippov et al., Front. Phys. 12, 1412352 (2024), doi 10.3389/fphy.2024.1412352:"
                " 361-pillar array, per preload the mean over 5 cycles\n"
                "# units: delta_max [mm] (approach from first contact to the end of the hold),"
                " Q_pulloff [N] (< 0: tension), sigma [N] (std over the cycles)\n")
        for P, d, mp, sd, dl, pl in summary:
            f.write("# preload %g N: delta_max %s mm; Q_pulloff %s N\n" % (
                P, " ".join("%.4g" % x for x in dl), " ".join("%.4g" % x for x in pl)))
        f.write("protocol.delta_max,Q_pulloff,sigma\n")
        for P, d, mp, sd, dl, pl in summary:
            f.write("%.6g,%.6g,%.6g\n" % (d, mp, sd))


if __name__ == "__main__":
    main(sys.argv)
