#!/usr/bin/env python3
"""param_study.py: a parameter study with the Python binding (issue 23).

The pull-off force of the paper's Section 2 example (models/winkler_slp.ini: a standard solid on
a Winkler foundation, the SLP criterion) against the retraction speed V, from a threaded sweep
of 13 speeds over three decades, and the force curves Q(t) of three of them from single runs.
The figure (two panels) is written with matplotlib's Agg backend (no display needed).

    PYTHONPATH=PREFIX/lib/python3/dist-packages python3 examples/python/param_study.py [OUT.png]

Exit 77 (skipped) with a message when matplotlib is missing (Debian: python3-matplotlib)."""
import os
import sys

import numpy as np

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("SKIPPED: param_study.py needs matplotlib (Debian: python3-matplotlib)")
    sys.exit(77)

import setae

here = os.path.dirname(os.path.abspath(__file__))
scene_file = os.path.join(here, "..", "..", "models", "winkler_slp.ini")
out = sys.argv[1] if len(sys.argv) > 1 else "param_study.png"

scene = setae.Scene.load(scene_file)
V = np.logspace(-3, 0, 13)
table = setae.sweep(scene, {"protocol.V": V}, threads=2)
ok = table["status"] == "ok"
if not ok.all():
    for row in table[~ok]:
        print("V = %g: %s: %s" % (row["protocol.V"], row["status"], row["message"]))
    sys.exit(1)

fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
ax1.semilogx(table["protocol.V"], -table["Q_pulloff"], "o-")
ax1.set_xlabel("retraction speed V [mm/s]")
ax1.set_ylabel("pull-off force -Q_pulloff [N]")
ax1.set_title("pull-off against V (sweep, 2 threads)")
for v in (1e-3, 1e-2, 1e-1):
    s = scene.copy()
    s["protocol.V"] = v
    r = s.run()
    ax2.plot(r.rows["t"], r.rows["Q"], label="V = %g" % v)
    print("V = %-6g Q_pulloff = %.10g t_pulloff = %.10g (%d rows)"
          % (v, r.summary["Q_pulloff"], r.summary["t_pulloff"], len(r.rows)))
ax2.set_xscale("symlog", linthresh=10)
ax2.set_xlabel("t [s]")
ax2.set_ylabel("Q [N]")
ax2.set_title("force curves")
ax2.legend()
fig.tight_layout()
fig.savefig(out, dpi=100)
print("wrote", out)
