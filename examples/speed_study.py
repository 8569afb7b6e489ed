#!/usr/bin/env python3
"""The shipped T2000 case at 10 to 70 km/h: PPV and KB_Fmax at each receiver against speed.

The soil's Green's functions are computed once and kept across the speeds (railvib.GreensCache):
each further speed costs its vehicle-track run and the superposition. Writes speed_study.png and
speed_study.csv into the folder given (default: the current one).

    PYTHONPATH=build/release/python python3 examples/speed_study.py [OUT_DIR]
"""

import csv
import pathlib
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import railvib  # noqa: E402

SPEEDS_KM_PER_H = [10, 20, 30, 40, 50, 60, 70]


def main(out_dir):
    out_dir.mkdir(parents=True, exist_ok=True)
    railvib.set_log_level("warn")
    case = railvib.Case.default()
    greens = railvib.GreensCache()
    rows = []
    start = time.perf_counter()
    for v in SPEEDS_KM_PER_H:
        case["vehicle.speed_m_per_s"] = v / 3.6
        run = railvib.simulate(case, greens=greens)
        for r in run["metrics"]["receivers"]:
            rows.append({"speed_km_per_h": v, "receiver": r["name"],
                         "ppv_mm_per_s": 1e3 * r["ppv_m_per_s"]["vector_sum"], "kb_fmax": r["KB_Fmax"]["max"]})
        print(f"{v:3d} km/h: " + ", ".join(f"{r['name']} {1e3 * r['ppv_m_per_s']['vector_sum']:.2f} mm/s"
                                          for r in run["metrics"]["receivers"]))
    print(f"{len(SPEEDS_KM_PER_H)} speeds in {time.perf_counter() - start:.1f} s "
          f"(Green's functions: {greens.evaluated_bins} bins evaluated, {greens.reused_bins} reused)")
    with open(out_dir / "speed_study.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    plot(rows, out_dir / "speed_study.png")


def plot(rows, path):
    fig, (ax_ppv, ax_kb) = plt.subplots(1, 2, figsize=(10, 4))
    for name in dict.fromkeys(r["receiver"] for r in rows):
        mine = [r for r in rows if r["receiver"] == name]
        speeds = [r["speed_km_per_h"] for r in mine]
        ax_ppv.plot(speeds, [r["ppv_mm_per_s"] for r in mine], "o-", label=name)
        ax_kb.plot(speeds, [r["kb_fmax"] for r in mine], "o-", label=name)
    ax_ppv.set(xlabel="speed [km/h]", ylabel="PPV of the velocity vector [mm/s]", yscale="log")
    ax_kb.set(xlabel="speed [km/h]", ylabel="KB_Fmax (DIN 4150-2) [-]", yscale="log")
    for ax in (ax_ppv, ax_kb):
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(title="receiver")
    fig.suptitle("T2000 bogie over the step: ground vibration against speed (railvib)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)


if __name__ == "__main__":
    main(pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else pathlib.Path("."))
