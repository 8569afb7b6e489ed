"""Figures of a `railvib simulate` run folder.

Each function takes arrays already read (SI units, as in the files) and returns a matplotlib
figure; the units shown are converted here only (mm/s, kN, dB as stored). Axes: x along the
track, y across, z up.
"""

from __future__ import annotations

import numpy as np

from report_figures import (COMPONENT_COLOURS, COMPONENT_NAMES, MARKER_COLOUR, criterion_lines, legend,
                            mark_instants, new_figure, power_law_fit)

COMPONENTS = ("x", "y", "z")
DEFECT_LABEL = "wheel over the defect"


def ground_velocity_figure(name: str, time_s: np.ndarray, velocity: dict[str, np.ndarray],
                           defect_times_s: list[float]):
    """Velocity of one receiver against time, one panel per component [mm/s], defect instants marked."""
    fig, axes = new_figure(3, 1, height_per_row=1.9, sharex=True)
    for row, c in enumerate(COMPONENTS):
        ax = axes[row][0]
        if c in velocity:
            ax.plot(time_s, 1e3 * velocity[c], color=COMPONENT_COLOURS[c], label=f"v{c}")
        mark_instants(ax, defect_times_s, DEFECT_LABEL)
        ax.set_ylabel(f"v{c} [mm/s]")
        ax.set_title(COMPONENT_NAMES[c], loc="left", fontsize=9)
    legend(axes[0][0], loc="upper right")
    axes[-1][0].set_xlabel("time [s]")
    fig.suptitle(f"Ground velocity at {name}", fontsize=10)
    return fig


def spectra_figure(frequency_hz: np.ndarray, spectra: dict[str, dict[str, np.ndarray]], fmax_hz: float):
    """Narrow-band RMS amplitude per line [mm/s] against frequency, one panel per receiver."""
    names = list(spectra)
    fig, axes = new_figure(len(names), 1, height_per_row=2.1, sharex=True)
    keep = frequency_hz <= fmax_hz
    for row, name in enumerate(names):
        ax = axes[row][0]
        for c in COMPONENTS:
            if c in spectra[name]:
                ax.plot(frequency_hz[keep], 1e3 * spectra[name][c][keep], color=COMPONENT_COLOURS[c],
                        label=f"v{c}")
        ax.set_ylabel("RMS [mm/s]")
        ax.set_title(name, loc="left", fontsize=9)
    legend(axes[0][0], loc="upper right")
    axes[-1][0].set_xlabel("frequency [Hz]")
    return fig


def band_bars(ax, labels: list[str], levels: dict[str, list[float | None]]) -> None:
    """Grouped one-third-octave bars per component, from a floor below the lowest level."""
    values = [v for c in COMPONENTS for v in levels.get(c, []) if v is not None and np.isfinite(v)]
    if not values:
        return
    floor = 10.0 * np.floor(min(values) / 10.0) - 10.0
    positions = np.arange(len(labels))
    width = 0.27
    for k, c in enumerate(COMPONENTS):
        heights = np.array([np.nan if v is None else v for v in levels.get(c, [])], dtype=float)
        if heights.size == 0:
            continue
        ax.bar(positions + (k - 1) * width, heights - floor, width=width, bottom=floor,
               color=COMPONENT_COLOURS[c], label=f"v{c}")
    ax.set_xticks(positions)
    ax.set_xticklabels(labels, rotation=90)
    ax.set_ylim(floor, max(values) + 0.25 * (max(values) - floor))  # room for the legend


def third_octave_figure(name: str, labels: list[str], lv_db: dict, vdb: dict,
                        vdb_lines: list[tuple[float, str]]):
    """One-third-octave levels of one receiver: Lv re 1e-9 m/s above, VdB with its criterion below."""
    fig, axes = new_figure(2, 1, height_per_row=2.8)
    band_bars(axes[0][0], labels, lv_db)
    axes[0][0].set_ylabel("Lv [dB re 1e-9 m/s]")
    axes[0][0].set_title(f"{name}: band levels over the averaging duration", loc="left", fontsize=9)
    legend(axes[0][0], loc="upper right", ncol=3)
    band_bars(axes[1][0], labels, vdb)
    criterion_lines(axes[1][0], vdb_lines)
    axes[1][0].set_ylabel("Lv [VdB re 1 µin/s]")
    axes[1][0].set_title(f"{name}: the same in VdB (FTA)", loc="left", fontsize=9)
    axes[1][0].set_xlabel("one-third-octave band, nominal centre [Hz]")
    legend(axes[1][0], loc="upper right", ncol=4)
    fig.tight_layout()
    return fig


def kb_f_figure(time_s: np.ndarray, series: dict[str, tuple[str, np.ndarray]], lines: list[tuple[float, str]],
                defect_times_s: list[float]):
    """KB_F(t) of each receiver's governing component, with the DIN 4150-2 lines and defect instants."""
    fig, axes = new_figure(1, 1, height_per_row=3.6)
    ax = axes[0][0]
    for name, (component, values) in series.items():
        ax.plot(time_s, values, label=f"{name} (v{component})")
    criterion_lines(ax, lines)
    mark_instants(ax, defect_times_s, DEFECT_LABEL)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("KB_F [-]")
    ax.set_ylim(bottom=0.0)
    legend(ax, loc="upper right")
    return fig


def ppv_distance_figure(distance_m: np.ndarray, ppv: dict[str, np.ndarray]):
    """PPV against distance, log-log: vector sum and components, with a power law a r^-b fitted to the vector sum.

    Returns the figure and the fit (a [mm/s at 1 m], b), or None for the fit with fewer than two distances.
    """
    fig, axes = new_figure(1, 1, height_per_row=3.8, width=7.5)
    ax = axes[0][0]
    order = np.argsort(distance_m)
    ax.plot(distance_m[order], 1e3 * ppv["vector_sum"][order], "ko", label="vector sum")
    for c in COMPONENTS:
        ax.plot(distance_m[order], 1e3 * ppv[c][order], marker="s", markersize=4, linestyle="none",
                color=COMPONENT_COLOURS[c], label=f"v{c}")
    fit = power_law_fit(distance_m, 1e3 * ppv["vector_sum"])
    if fit is not None:
        r = np.geomspace(distance_m[distance_m > 0].min() * 0.8, distance_m.max() * 1.25, 50)
        ax.plot(r, fit[0] * r ** (-fit[1]), "k--", linewidth=1.0,
                label=f"fit ${fit[0]:.3g}\\,r^{{-{fit[1]:.3g}}}$ mm/s")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("distance from the track centre line [m]")
    ax.set_ylabel("PPV [mm/s]")
    legend(ax, loc="lower left")
    return fig, fit


def din4150_3_figure(points: dict[str, dict[str, tuple]], curve: dict):
    """PPV [mm/s] against dominant frequency [Hz] per receiver and component, over the guideline curve.

    points: receiver -> component -> (f_dom [Hz], PPV [m/s]); curve: {"frequency_hz": [...], "limit": [m/s]},
    linear between the corners and constant beyond the last one.
    """
    fig, axes = new_figure(1, 1, height_per_row=3.8, width=7.5)
    ax = axes[0][0]
    f = list(curve["frequency_hz"]) + [max(315.0, 2 * curve["frequency_hz"][-1])]
    v = [1e3 * x for x in curve["limit"]] + [1e3 * curve["limit"][-1]]
    ax.plot(f, v, "r-", linewidth=1.5, label="DIN 4150-3 foundation guideline")
    markers = "osD^v<>p*h"
    for i, (name, by_component) in enumerate(points.items()):
        for c, (frequency, ppv) in by_component.items():
            if isinstance(frequency, (int, float)) and isinstance(ppv, (int, float)) and frequency > 0 and ppv > 0:
                ax.plot(frequency, 1e3 * ppv, linestyle="none", marker=markers[i % len(markers)],
                        color=COMPONENT_COLOURS[c], label=f"{name} v{c}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(1.0, f[-1])
    ax.set_xlabel("dominant frequency [Hz]")
    ax.set_ylabel("PPV [mm/s]")
    legend(ax, loc="lower right", fontsize="small", ncol=2)
    return fig


def sleeper_force_figure(time_s: np.ndarray, forces: dict[str, np.ndarray], defect_times_s: list[float]):
    """Forces of the sleepers near the defect on the soil [kN, downward positive] against time."""
    fig, axes = new_figure(1, 1, height_per_row=3.6)
    ax = axes[0][0]
    for label, force in forces.items():
        ax.plot(time_s, 1e-3 * force, label=label)
    mark_instants(ax, defect_times_s, DEFECT_LABEL)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("sleeper force on the soil [kN]")
    legend(ax, loc="upper right", ncol=2)
    return fig


def contact_force_figure(time_s: np.ndarray, forces: dict[str, np.ndarray], static_n: dict[str, float],
                         defect_times_s: list[float]):
    """Wheel-rail contact forces [kN] against time, with the static wheel loads and zero."""
    fig, axes = new_figure(1, 1, height_per_row=3.6)
    ax = axes[0][0]
    for (wheel, force), colour in zip(forces.items(), ("#1f77b4", "#d62728")):
        ax.plot(time_s, 1e-3 * force, color=colour, label=f"{wheel} wheel")
        if wheel in static_n:
            ax.axhline(1e-3 * static_n[wheel], color=colour, linestyle=":", linewidth=0.9,
                       label=f"{wheel} static load")
    ax.axhline(0.0, color="black", linewidth=0.6)
    mark_instants(ax, defect_times_s, DEFECT_LABEL)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("contact force [kN]")
    legend(ax, loc="upper right", ncol=2)
    return fig


def amplitude_spectrum(signal: np.ndarray, dt_s: float) -> tuple[np.ndarray, np.ndarray]:
    """Frequencies [Hz] and |X(f)| of the Hann-windowed signal (zero-padded 8 times), as for summary.json."""
    n = len(signal)
    padded = 1 << int(np.ceil(np.log2(8 * max(n, 1))))
    window = np.hanning(n)
    spectrum = np.abs(np.fft.rfft((signal - signal.mean()) * window, padded)) * dt_s
    return np.fft.rfftfreq(padded, dt_s), spectrum


def motor_figure(time_s: np.ndarray, acceleration: np.ndarray, defect_times_s: list[float],
                 modes_hz: list[tuple[float, str]], dominant_hz: list[float]):
    """Motor (front wheel) acceleration against time and its spectrum with the vehicle modes marked."""
    fig, axes = new_figure(2, 1, height_per_row=2.8)
    top, bottom = axes[0][0], axes[1][0]
    top.plot(time_s, acceleration, color="#1f77b4")
    mark_instants(top, defect_times_s, DEFECT_LABEL)
    top.set_xlabel("time [s]")
    top.set_ylabel("acceleration [m/s²]")
    legend(top, loc="upper right")
    dt = float(np.median(np.diff(time_s))) if len(time_s) > 1 else 1.0
    f, a = amplitude_spectrum(acceleration, dt)
    keep = (f >= 0.5) & (f <= 1000.0)
    bottom.plot(f[keep], a[keep], color="#1f77b4", label="|A(f)|, Hann window")
    for i, (frequency, label) in enumerate(modes_hz):
        bottom.axvline(frequency, color=["#b3261e", "#6a3d9a", "#8c564b"][i % 3], linestyle="-.", linewidth=1.1,
                       label=f"{label} {frequency:.3g} Hz")
    for i, frequency in enumerate(dominant_hz):
        bottom.axvline(frequency, color=MARKER_COLOUR, linestyle=":", linewidth=0.9,
                       label="dominant (summary.json)" if i == 0 else None)
    bottom.set_xscale("log")
    bottom.set_yscale("log")
    bottom.set_xlabel("frequency [Hz]")
    bottom.set_ylabel("|A(f)| [m/s]")
    legend(bottom, loc="lower left", fontsize=7)
    fig.tight_layout()
    return fig


def receptance_fit_figure(frequency_hz: np.ndarray, measured: np.ndarray, fitted: np.ndarray):
    """Track receptance, measured against fitted: magnitude (log-log) above, phase below."""
    fig, axes = new_figure(2, 1, height_per_row=2.8, sharex=True)
    top, bottom = axes[0][0], axes[1][0]
    top.loglog(frequency_hz, np.abs(measured), "o", markersize=3, color="#7f7f7f", label="measured")
    top.loglog(frequency_hz, np.abs(fitted), color="#b3261e", label="fitted")
    top.set_ylabel("|α| [m/N]")
    legend(top, loc="lower left")
    bottom.semilogx(frequency_hz, np.degrees(np.angle(measured)), "o", markersize=3, color="#7f7f7f",
                    label="measured")
    bottom.semilogx(frequency_hz, np.degrees(np.angle(fitted)), color="#b3261e", label="fitted")
    bottom.set_ylabel("phase [deg]")
    bottom.set_xlabel("frequency [Hz]")
    fig.tight_layout()
    return fig


def ppv_fit_figure(distance_m: np.ndarray, measured: np.ndarray, fitted: np.ndarray,
                   component: list[str] | None = None):
    """Falling-weight PPV against distance, measured against the fitted model, log-log, one curve per
    component (fit.json's "component": z vertical, x radial, v vector sum), with a power law per component.
    """
    fig, axes = new_figure(1, 1, height_per_row=3.8, width=7.5)
    ax = axes[0][0]
    codes = list(component) if component is not None and len(component) == len(distance_m) else ["z"] * len(distance_m)
    names = {"z": "vertical", "x": "radial", "v": "vector sum"}
    for code in dict.fromkeys(codes):
        rows = np.array([c == code for c in codes])
        colour = COMPONENT_COLOURS.get(code, "#000000")
        r_m, meas, fit_v = distance_m[rows], measured[rows], fitted[rows]
        order = np.argsort(r_m)
        label = names.get(code, code)
        ax.loglog(r_m, 1e3 * meas, "o", color=colour, alpha=0.6, label=f"measured, {label}")
        ax.loglog(r_m[order], 1e3 * fit_v[order], "-", color=colour, marker=".", label=f"fitted model, {label}")
        law = power_law_fit(r_m, 1e3 * meas)
        if law is not None:
            r = np.geomspace(r_m.min() * 0.8, r_m.max() * 1.25, 50)
            ax.loglog(r, law[0] * r ** (-law[1]), "--", color=colour, linewidth=0.9,
                      label=f"power law ${law[0]:.3g}\\,r^{{-{law[1]:.3g}}}$ mm/s")
    ax.set_xlabel("distance [m]")
    ax.set_ylabel("PPV [mm/s]")
    legend(ax, loc="upper right", fontsize="small")
    return fig
