"""The cost of the shipped case's tram superposition against its band limit (docs/benchmarks.md).

Data: BM_Halfspace_ShippedTram (tests/benchmarks/halfspace), native build, two threads,
2026-12-22. Run: python3 docs/figures/halfspace_cost.py (writes halfspace_cost.png beside it).
"""
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

band_hz = np.array([100, 200, 400, 800, 1600])
wall_s = np.array([0.127, 0.269, 0.777, 3.08, 15.9])
slope, intercept = np.polyfit(np.log(band_hz), np.log(wall_s), 1)
fig, ax = plt.subplots(figsize=(6, 4.2))
ax.loglog(band_hz, wall_s, "o-", label="railvib, native build, 2 threads")
f = np.array([100, 1600])
ax.loglog(f, np.exp(intercept) * f ** slope, "--", color="grey", label=f"fitted slope {slope:.2f}")
for p in (2.0, 3.0):
    ax.loglog(f, wall_s[2] * (f / 400.0) ** p, ":", lw=0.8, color="k")
    ax.annotate(f"slope {p:g}", (1600, wall_s[2] * 4 ** p), fontsize=8, ha="right")
ax.axvspan(443.5, 998, color="tab:green", alpha=0.12, label='the "auto" sequence (443.5-998 Hz)')
ax.set_xlabel("band limit f_B [Hz]")
ax.set_ylabel("wall time [s]")
ax.set_title("Tram superposition of the shipped case against its band limit")
ax.grid(True, which="both", lw=0.3)
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(Path(__file__).with_suffix(".png"), dpi=110)
print(f"fitted slope {slope:.3f}")
