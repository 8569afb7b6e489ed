#!/usr/bin/env python3
"""Benchmark of a speed study in Python (docs/benchmarks.md, "Python: a speed study").

Times, in one run on the same machine: the shipped case at 10-70 km/h with the soil's Green's
functions kept (railvib.GreensCache), the same seven runs without it, one simulate at 30 km/h
(the shipped case) and at 70 km/h (the study's highest band), and the seven vehicle-track runs
alone; prints the times and the ratios the issue's criterion asks for.

    PYTHONPATH=build/release/python python3 tests/benchmarks/python/speed_study_bench.py
"""

import os
import platform
import time

import railvib

SPEEDS_KM_PER_H = [10, 20, 30, 40, 50, 60, 70]


def timed(f):
    start = time.perf_counter()
    result = f()
    return time.perf_counter() - start, result


def at_speed(v):
    case = railvib.Case.default()
    case["vehicle.speed_m_per_s"] = v / 3.6
    return case


def main():
    railvib.set_log_level("error")
    cases = {v: at_speed(v) for v in SPEEDS_KM_PER_H}
    greens = railvib.GreensCache()
    study, runs = timed(lambda: [railvib.simulate(cases[v], greens=greens) for v in SPEEDS_KM_PER_H])
    no_cache, _ = timed(lambda: [railvib.simulate(cases[v]) for v in SPEEDS_KM_PER_H])
    one_30, _ = timed(lambda: railvib.simulate(cases[30]))
    one_70, _ = timed(lambda: railvib.simulate(cases[70]))
    tracks, _ = timed(lambda: [railvib.track(cases[v]) for v in SPEEDS_KM_PER_H])
    bands = [r["soil"]["band_limit_hz"] for r in runs]
    print(f"railvib {railvib.__version__} ({railvib.git_revision}), {platform.processor() or platform.machine()}, "
          f"{os.cpu_count()} CPUs, OMP_NUM_THREADS={os.environ.get('OMP_NUM_THREADS', 'unset')}")
    print("converged bands [Hz]: " + ", ".join(f"{v} km/h {b:.0f}" for v, b in zip(SPEEDS_KM_PER_H, bands)))
    print(f"Green's functions: {greens.evaluated_bins} bins evaluated, {greens.reused_bins} reused")
    print(f"study, Green's functions kept     {study:7.2f} s")
    print(f"study, each run on its own        {no_cache:7.2f} s   (kept/own {study / no_cache:.3f})")
    print(f"one simulate, 30 km/h             {one_30:7.2f} s")
    print(f"one simulate, 70 km/h             {one_70:7.2f} s")
    print(f"7 vehicle-track runs              {tracks:7.2f} s")
    print(f"study / (simulate 30 km/h + 7 tracks) = {study / (one_30 + tracks):.3f}")
    print(f"study / (simulate 70 km/h + 7 tracks) = {study / (one_70 + tracks):.3f}")


if __name__ == "__main__":
    main()
