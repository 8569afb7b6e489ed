"""The run part of the report: a `railvib simulate` run folder.

Reads run.json, track/ (sleeper forces, vehicle response, summary.json), soil/receivers.csv,
the metrics files of `railvib assess` (metrics.json, spectra.csv, kb_f.csv) and any fit.json of
`railvib calibrate` in the folder or its calibration/ sub-folder, and makes the run's sections:
provenance, summary, figures and tables (report_case makes the assumptions, parameters and limits).

Numbers shown from metrics.json and run.json carry their JSON Pointer (report_html), so a test can
check each against its file. A missing optional file removes what needs it, and the report says
so; nothing is recomputed in its place.
"""

from __future__ import annotations

import datetime
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

import report_run_figures as rf
from report_figures import FigureWriter, plt
from report_case import vehicle_track_values
from report_html import (Section, esc, format_number, html_cell, is_number, json_pointer, note, number_cell,
                         row_start, table, table_with_row_classes, text_cell, verdict_cell)
from report_io import ReportInputError, numeric_column, read_csv_columns, read_json

METRICS = "metrics.json"
RUN = "run.json"
COMPONENTS = rf.COMPONENTS
#: Short column headers of the verdicts of metrics.json, by id.
VERDICT_NAMES = {"din4150_2": "DIN 4150-2", "din4150_3_foundation": "DIN 4150-3 foundation",
                 "din4150_3_top_floor": "DIN 4150-3 top floor", "din4150_3_long_term": "DIN 4150-3 long term",
                 "fta": "FTA", "bs6472_1": "BS 6472-1"}



@dataclass
class RunFolder:
    """What a run folder holds; None for each file that is missing."""

    folder: Path
    run: dict
    metrics: dict | None = None
    receivers: dict | None = None
    track_summary: dict | None = None
    vehicle: dict | None = None
    sleeper_forces: dict | None = None
    sleepers: dict | None = None
    spectra: dict | None = None
    kb_f: dict | None = None
    fits: list[tuple[str, dict]] = field(default_factory=list)
    missing: list[str] = field(default_factory=list)


def load_run_folder(folder: Path, run: dict) -> RunFolder:
    """Reads the files of the run folder, noting each missing one and what it removes from the report."""
    data = RunFolder(folder, run)
    wanted = [("metrics", METRICS, read_json, "the summary, the metric and verdict tables, the band levels and "
               "PPV against distance (run `railvib assess DIR`)"),
              ("receivers", "soil/receivers.csv", read_csv_columns, "the ground velocity figures"),
              ("track_summary", "track/summary.json", read_json, "the defect instants and vehicle modes"),
              ("vehicle", "track/vehicle.csv", read_csv_columns, "the contact force and motor figures"),
              ("sleeper_forces", "track/sleeper_forces.csv", read_csv_columns, "the sleeper force figure"),
              ("sleepers", "track/sleepers.csv", read_csv_columns, "the sleeper force figure"),
              ("spectra", "spectra.csv", read_csv_columns, "the narrow-band spectra"),
              ("kb_f", "kb_f.csv", read_csv_columns, "the KB_F(t) figure")]
    for attribute, relative, reader, what in wanted:
        value = reader(folder / relative)
        setattr(data, attribute, value)
        if value is None:
            data.missing.append(f"{relative} (without it: {what})")
    for relative in ("fit.json", "calibration/fit.json"):
        fit = read_json(folder / relative)
        if fit is not None:
            data.fits.append((relative, fit))
    return data


def defect_times(data: RunFolder) -> list[float]:
    """The instants the wheels pass over the defect within the record [s] (track/summary.json)."""
    if data.track_summary is None:
        return []
    duration = vehicle_track_values(data.run)[0].get("simulation", {}).get("duration_s", math.inf)
    return [t for t in data.track_summary.get("defect_times_s", []) if is_number(t) and 0.0 <= t <= duration]


def metric_receivers(data: RunFolder) -> list[dict]:
    """The receivers of metrics.json (empty without it)."""
    return list(data.metrics.get("receivers", [])) if data.metrics else []


def receiver_names(data: RunFolder) -> list[str]:
    """The receivers of the run: from run.json, else from metrics.json, else from receivers.csv's columns."""
    names = [r.get("name") for r in data.run.get("resolved_case", {}).get("soil", {}).get("receivers", [])]
    if not names:
        names = [r.get("name") for r in metric_receivers(data)]
    if not names and data.receivers:
        names = sorted({c[: -len("_vz_m_per_s")] for c in data.receivers if c.endswith("_vz_m_per_s")})
    return [n for n in names if n]


# --- Provenance --------------------------------------------------------------------------------


def run_date(folder: Path) -> str:
    """When run.json was written (its modification time, UTC)."""
    stamp = (folder / RUN).stat().st_mtime
    return datetime.datetime.fromtimestamp(stamp, datetime.timezone.utc).strftime("%Y-%m-%d %H:%M:%S UTC")


def provenance_section(data: RunFolder) -> Section:
    """The run's provenance (run.json) and its stages, and the files the folder lacks."""
    run = data.run
    rows = [[text_cell("program"), text_cell(f"{run.get('program', 'railvib')} {run.get('version', '?')}")],
            [text_cell("git revision"), html_cell(f"<code>{esc(run.get('git_revision', '?'))}</code>")],
            [text_cell("command"), text_cell(run.get("command", "?"))],
            [text_cell("run date (run.json written)"), text_cell(run_date(data.folder))],
            [text_cell("case source"), text_cell(run.get("case_source", "?"))],
            [text_cell("soil method"), text_cell(run.get("soil_method", "?"))],
            [text_cell("wall time [s]"), number_cell(run.get("wall_time_s"), RUN, "/wall_time_s", spec=".4g")],
            [text_cell("threads"), number_cell(run.get("threads"), RUN, "/threads", spec="d")],
            [text_cell("complete"), text_cell("yes" if run.get("complete") else "NO: a stage failed")]]
    stages = [[text_cell(s.get("name", "")), text_cell(s.get("folder", "")), text_cell(s.get("status", "")),
               number_cell(s.get("wall_time_s"), RUN, json_pointer("stages", i, "wall_time_s"), spec=".3g"),
               text_cell(s.get("message", ""))] for i, s in enumerate(run.get("stages", []))]
    body = table(["item", "value"], rows, "Run provenance (run.json)")
    if stages:
        body += table(["stage", "folder", "status", "wall time [s]", "message"], stages, "Stages of the run")
    body += soil_band_tables(run)
    if data.missing:
        body += note("This folder lacks " + "; ".join(data.missing) + ".")
    return Section("run", "Run", body)


def soil_band_tables(run: dict) -> str:
    """The soil method's band: the band used and how it converged (halfspace), or the FE's band and
    its PPV against the converged halfspace on the same case (run.json, band_limit)."""
    band = run.get("band_limit") or {}
    if not band or "band_limit_hz" not in band:
        return ""
    base = "/band_limit"
    rows = [[text_cell("band limit of the soil method [Hz]"),
             number_cell(band.get("band_limit_hz"), RUN, base + "/band_limit_hz", spec=".4g")]]
    out = ""
    convergence = band.get("convergence") or {}
    if convergence.get("automatic"):
        sequence = ", ".join(format_number(f, ".4g") for f in convergence.get("sequence_hz", []))
        rule = convergence.get("rule", {})
        rows += [[text_cell("chosen"), text_cell(
                     "automatically (halfspace.fmax_hz = \"auto\"): " +
                     ("converged" if convergence.get("converged") else
                      "NOT converged below the ceiling of " + format_number(convergence.get("ceiling_hz"), ".4g") +
                      " Hz: " + ", ".join(convergence.get("unconverged_receivers", [])) + " still changed"))],
                 [text_cell("rule"), text_cell(
                     f"a further {rule.get('raise_factor', 1.5)}x raise changes every receiver's PPV by less than "
                     f"{100 * rule.get('ppv_tolerance', 0.01):g} % and every one-third-octave level "
                     f"({'-'.join(rule.get('bands_hz', []))} Hz) by less than {rule.get('level_tolerance_db', 0.2):g} dB")],
                 [text_cell("band limits tried [Hz]"), text_cell(sequence)]]
        last_two = convergence.get("last_two_ppv_m_per_s", {})
        limits = convergence.get("sequence_hz", [])
        if len(limits) >= 2 and last_two:
            head = [f"PPV at {format_number(limits[-2], '.4g')} Hz [mm/s]",
                    f"PPV at {format_number(limits[-1], '.4g')} Hz [mm/s]", "change [%]"]
            ppv_rows = [[text_cell(name),
                         number_cell(pair[0], RUN, f"{base}/convergence/last_two_ppv_m_per_s/{name}/0", 1e3),
                         number_cell(pair[1], RUN, f"{base}/convergence/last_two_ppv_m_per_s/{name}/1", 1e3),
                         number_cell(100.0 * (pair[1] / pair[0] - 1.0) if is_number(pair[0]) and pair[0] else None,
                                     spec=".2f")]
                        for name, pair in last_two.items()]
            out = table(["receiver"] + head, ppv_rows, "The last two band limits of the convergence sequence")
    elif "convergence" in band:
        rows.append([text_cell("chosen"), text_cell("by the case (halfspace.fmax_hz); not checked for convergence")])
    body = table(["item", "value"], rows, "The soil method's band (run.json, band_limit)") + out
    comparison = band.get("fe_against_converged_halfspace") or {}
    if comparison:
        hs = comparison.get("halfspace") or {}
        fe_rows = [[text_cell(name),
                    number_cell(r.get("fe_ppv_m_per_s"), RUN,
                                f"{base}/fe_against_converged_halfspace/receivers/{name}/fe_ppv_m_per_s", 1e3),
                    number_cell(r.get("halfspace_ppv_m_per_s"), RUN,
                                f"{base}/fe_against_converged_halfspace/receivers/{name}/halfspace_ppv_m_per_s", 1e3),
                    number_cell(r.get("fe_to_halfspace_ppv_ratio"), RUN,
                                f"{base}/fe_against_converged_halfspace/receivers/{name}/fe_to_halfspace_ppv_ratio",
                                spec=".3f")]
                   for name, r in (comparison.get("receivers") or {}).items()]
        body += note(f"The 3D FE soil is band-limited to {format_number(comparison.get('fe_band_limit_hz'), '.4g')} Hz "
                     f"(soil_fe.fmax_hz = {format_number(comparison.get('fe_fmax_hz'), '.4g')} Hz); the halfspace on the "
                     f"same case {'converges' if hs.get('converged') else 'does not converge'} at "
                     f"{format_number(hs.get('band_limit_hz'), '.4g')} Hz ({comparison.get('folder', '')}).")
        body += table(["receiver", "FE PPV [mm/s]", "converged halfspace PPV [mm/s]", "FE / halfspace"], fe_rows,
                      "The FE's PPV against the converged halfspace on the same case")
    return body


# --- Summary -----------------------------------------------------------------------------------


def verdict_ids(receivers: list[dict]) -> list[str]:
    """The verdict ids of metrics.json in their order of first appearance."""
    ids: list[str] = []
    for r in receivers:
        for v in r.get("verdicts", []):
            if v.get("id") not in ids:
                ids.append(v.get("id"))
    return ids


def largest_ppv_component(receiver: dict) -> str:
    """The component (x, y, z) with the largest PPV."""
    ppv = receiver.get("ppv_m_per_s", {})
    return max(COMPONENTS, key=lambda c: ppv.get(c) if is_number(ppv.get(c)) else -math.inf)


def largest_band_level(receiver: dict) -> tuple[str, int] | None:
    """(component, band index) of the largest one-third-octave level Lv re 1e-9 m/s; None without bands."""
    levels = receiver.get("third_octave", {}).get("Lv_dB_re_1e-9_m_per_s", {})
    best, where = -math.inf, None
    for c in COMPONENTS:
        for b, value in enumerate(levels.get(c, [])):
            if is_number(value) and value > best:
                best, where = value, (c, b)
    return where


def summary_row(index: int, receiver: dict, ids: list[str]) -> list[str]:
    """One receiver's summary: position, PPV, dominant frequency, KB, largest band level, verdicts."""
    key = json_pointer("receivers", index)
    c = largest_ppv_component(receiver)
    band = largest_band_level(receiver)
    bands = receiver.get("third_octave", {})
    cells = [text_cell(receiver.get("name", "")),
             number_cell(receiver.get("y_m"), METRICS, key + "/y_m", spec=".4g"),
             number_cell(receiver.get("ppv_m_per_s", {}).get("vector_sum"), METRICS, key + "/ppv_m_per_s/vector_sum",
                         scale=1e3, spec=".4g"),
             text_cell(f"v{c}"),
             number_cell(receiver.get("f_dom_hz", {}).get(c, {}).get("spectrum_peak"), METRICS,
                         key + f"/f_dom_hz/{c}/spectrum_peak", spec=".4g"),
             number_cell(receiver.get("f_dom_hz", {}).get(c, {}).get("zero_crossing"), METRICS,
                         key + f"/f_dom_hz/{c}/zero_crossing", spec=".4g"),
             number_cell(receiver.get("KB_Fmax", {}).get("max"), METRICS, key + "/KB_Fmax/max", spec=".4g"),
             number_cell(receiver.get("KB_FTr", {}).get("max"), METRICS, key + "/KB_FTr/max", spec=".4g")]
    if band is None:
        cells += [number_cell(None), text_cell("–")]
    else:
        component, b = band
        cells += [number_cell(bands["Lv_dB_re_1e-9_m_per_s"][component][b], METRICS,
                              key + f"/third_octave/Lv_dB_re_1e-9_m_per_s/{component}/{b}", spec=".1f"),
                  text_cell(f"{bands.get('band_nominal_hz', ['?'] * (b + 1))[b]} Hz, v{component}")]
    verdicts = {v.get("id"): v for v in receiver.get("verdicts", [])}
    cells += [verdict_cell(verdicts[i].get("passes")) if i in verdicts else verdict_cell(None) for i in ids]
    return cells


def summary_lead(receivers: list[dict]) -> str:
    """One sentence: how many verdicts pass, and which fail where."""
    failing: dict[str, list[str]] = {}
    for r in receivers:
        for v in r.get("verdicts", []):
            if v.get("passes") is False:
                failing.setdefault(VERDICT_NAMES.get(v.get("id"), v.get("id")), []).append(r.get("name", "?"))
    total = sum(len(r.get("verdicts", [])) for r in receivers)
    if not failing:
        return f'<p class="lead">All {total} verdicts pass at the {len(receivers)} receivers.</p>'
    where = "; ".join(f"{name} at {', '.join(names)}" for name, names in failing.items())
    passed = total - sum(len(names) for names in failing.values())
    return f'<p class="lead">{passed} of {total} verdicts pass. <b>Fail</b>: {esc(where)}.</p>'



def summary_section(data: RunFolder) -> Section:
    """The summary table, one row per receiver (metrics.json)."""
    receivers = metric_receivers(data)
    if not receivers:
        return Section("summary", "Summary", note("metrics.json is missing or lists no receiver: no summary of "
                                                  "metrics and verdicts. Run `railvib assess DIR`, then the report "
                                                  "again."))
    ids = verdict_ids(receivers)
    headers = ["receiver", "y [m]", "PPV |v| [mm/s]", "PPV max comp.", "f_dom peak [Hz]", "f_dom zero-cr. [Hz]",
               "KB_Fmax", "KB_FTr", "max 1/3-oct Lv [dB re 1e-9 m/s]", "band, comp."]
    headers += [VERDICT_NAMES.get(i, i) for i in ids]
    rows = [summary_row(i, r, ids) for i, r in enumerate(receivers)]
    explanation = ("<p>PPV |v| is the peak of the velocity vector; the dominant frequencies (spectrum peak and "
                   "zero crossing, DIN 4150-3 uses the lower) are those of the component with the largest PPV; "
                   "KB_Fmax and KB_FTr (DIN 4150-2, for the passes per period of the assessment options) are "
                   "the largest over the components; the band level is over the averaging duration. Verdict "
                   "reasons are in the verdict table.</p>")
    return Section("summary", "Summary", summary_lead(receivers) + table(headers, rows) + explanation)


# --- Figures -----------------------------------------------------------------------------------


def receiver_velocity(data: RunFolder, name: str) -> dict[str, np.ndarray]:
    """The velocity components of one receiver in soil/receivers.csv."""
    return {c: data.receivers[f"{name}_v{c}_m_per_s"] for c in COMPONENTS
            if isinstance(data.receivers.get(f"{name}_v{c}_m_per_s"), np.ndarray)}


def ground_velocity_figures(data: RunFolder, figures: FigureWriter) -> Section:
    """The velocity time histories of every receiver."""
    if data.receivers is None:
        return Section("fig-velocity", "Ground velocity", note("soil/receivers.csv is missing: no figure."))
    time = numeric_column(data.receivers, "time_s", data.folder / "soil/receivers.csv")
    times = defect_times(data)
    parts = []
    for name in receiver_names(data):
        velocity = receiver_velocity(data, name)
        if not velocity:
            parts.append(note(f"soil/receivers.csv has no column of receiver {name}."))
            continue
        caption = (f"Ground velocity at receiver {name} (x along the track, y across, z up) [mm/s]; dashed "
                   f"lines: the wheels over the defect"
                   + (f" at {', '.join(f'{t:.4g}' for t in times)} s." if times else " (not in the record)."))
        parts.append(figures.save(rf.ground_velocity_figure(name, time, velocity, times), f"velocity_{name}",
                                  caption))
    return Section("fig-velocity", "Ground velocity", "\n".join(parts))


def spectrum_extent_hz(frequency_hz: np.ndarray, spectra: list[np.ndarray]) -> float:
    """The frequency up to which the spectra hold their content: 1.2 x the last line above 1 % of the peak."""
    peak = max((np.nanmax(s) for s in spectra if s.size), default=0.0)
    if not peak > 0:
        return float(frequency_hz[-1])
    significant = [frequency_hz[np.nonzero(s > 1e-2 * peak)[0][-1]] for s in spectra if np.any(s > 1e-2 * peak)]
    return float(min(frequency_hz[-1], 1.2 * max(significant)))


def spectra_figure_section(data: RunFolder, figures: FigureWriter) -> Section:
    """The 1.25 Hz narrow-band spectra of spectra.csv."""
    if data.spectra is None:
        return Section("fig-spectra", "Spectra", note("spectra.csv is missing: no spectra (run `railvib assess`)."))
    frequency = numeric_column(data.spectra, "frequency_hz", data.folder / "spectra.csv")
    spectra = {}
    for name in receiver_names(data):
        columns = {c: data.spectra[f"{name}_v{c}_rms_m_per_s"] for c in COMPONENTS
                   if isinstance(data.spectra.get(f"{name}_v{c}_rms_m_per_s"), np.ndarray)}
        if columns:
            spectra[name] = columns
    if not spectra:
        return Section("fig-spectra", "Spectra", note("spectra.csv has no receiver columns: no spectra."))
    fmax = spectrum_extent_hz(frequency, [v for columns in spectra.values() for v in columns.values()])
    caption = ("Narrow-band spectra (DIN 45672-2 lines of 1.25 Hz): RMS amplitude of each line over the "
               "averaging duration [mm/s], per receiver and component (spectra.csv).")
    return Section("fig-spectra", "Spectra", figures.save(rf.spectra_figure(frequency, spectra, fmax), "spectra",
                                                          caption))


def verdict(receiver: dict, verdict_id: str) -> dict | None:
    """The verdict of metrics.json with this id, or None."""
    return next((v for v in receiver.get("verdicts", []) if v.get("id") == verdict_id), None)


def third_octave_figures(data: RunFolder, figures: FigureWriter) -> Section:
    """The one-third-octave bar charts of every receiver, with the FTA criterion on the VdB chart."""
    receivers = metric_receivers(data)
    if not receivers:
        return Section("fig-bands", "One-third-octave levels", note("metrics.json is missing: no band levels."))
    parts = []
    for r in receivers:
        bands = r.get("third_octave", {})
        labels = [str(b) for b in bands.get("band_nominal_hz", [])]
        fta = verdict(r, "fta")
        lines = [(fta["limit"], f"FTA criterion {fta['limit']:.0f} VdB (overall level)")] \
            if fta and is_number(fta.get("limit")) else []
        caption = (f"One-third-octave band levels at {r.get('name')} over the averaging duration: Lv in dB re "
                   f"1e-9 m/s (ISO 1683) above, in VdB re 1 µin/s (FTA) below"
                   + (", with the FTA ground-borne vibration criterion of metrics.json, which applies to the "
                      "overall 1 s level." if lines else "."))
        fig = rf.third_octave_figure(r.get("name", ""), labels, bands.get("Lv_dB_re_1e-9_m_per_s", {}),
                                     bands.get("Lv_VdB_re_1e-6_in_per_s", {}), lines)
        parts.append(figures.save(fig, f"third_octave_{r.get('name')}", caption))
    return Section("fig-bands", "One-third-octave levels", "\n".join(parts))


def din4150_2_lines(receiver: dict) -> list[tuple[float, str]]:
    """The DIN 4150-2 lines of a receiver's verdict: A_u, and A_r when KB_FTr decided (guide_values)."""
    v = verdict(receiver, "din4150_2")
    if not v:
        return []
    guide = v.get("guide_values", {})
    lines = []
    if is_number(guide.get("A_u")):
        lines.append((guide["A_u"], f"A_u = {guide['A_u']:.3g}"))
    if v.get("quantity") == "KB_FTr" and is_number(guide.get("A_r")):
        lines.append((guide["A_r"], f"A_r = {guide['A_r']:.3g} (for KB_FTr)"))
    return lines


def kb_f_figure_section(data: RunFolder, figures: FigureWriter) -> Section:
    """KB_F(t) of each receiver's governing component with the DIN 4150-2 lines."""
    receivers = metric_receivers(data)
    if data.kb_f is None or not receivers:
        return Section("fig-kb", "KB_F(t)", note("kb_f.csv or metrics.json is missing: no KB_F(t) figure."))
    time = numeric_column(data.kb_f, "time_s", data.folder / "kb_f.csv")
    series = {}
    for r in receivers:
        c = r.get("KB_governing_component", "z")
        column = data.kb_f.get(f"{r.get('name')}_kb_f_{c}")
        if isinstance(column, np.ndarray):
            series[r.get("name")] = (c, column)
    lines = sorted({line for r in receivers for line in din4150_2_lines(r)})
    options = data.metrics.get("options", {})
    caption = (f"KB_F(t) (DIN 4150-2, τ = 0.125 s) of the governing component at each receiver, with the "
               f"guide values of the verdicts (area {options.get('area', '?')}, {options.get('period', '?')}"
               f"{', urban surface rail ×1.5' if options.get('urban_surface_rail') else ''}); A_u applies to "
               f"KB_Fmax, A_r to KB_FTr over the assessment period. Dashed: the wheels over the defect.")
    fig = rf.kb_f_figure(time, series, lines, defect_times(data))
    return Section("fig-kb", "KB_F(t)", figures.save(fig, "kb_f", caption))


def lateral_distance(data: RunFolder, receiver: dict) -> float:
    """|y| of a receiver: its position in run.json (the case), else the one in metrics.json."""
    for r in data.run.get("resolved_case", {}).get("soil", {}).get("receivers", []):
        if r.get("name") == receiver.get("name") and is_number(r.get("y_m")):
            return abs(r["y_m"])
    return abs(receiver["y_m"]) if is_number(receiver.get("y_m")) else math.nan


def ppv_distance_section(data: RunFolder, figures: FigureWriter) -> Section:
    """PPV against distance from the track (log-log) with a fitted power law."""
    receivers = metric_receivers(data)
    if len(receivers) < 2:
        return Section("fig-ppv", "PPV against distance",
                       note("PPV against distance needs metrics.json with at least two receivers."))
    distance = np.array([lateral_distance(data, r) for r in receivers], dtype=float)
    ppv = {c: np.array([r.get("ppv_m_per_s", {}).get(c) or math.nan for r in receivers], dtype=float)
           for c in (*COMPONENTS, "vector_sum")}
    fig, fit = rf.ppv_distance_figure(distance, ppv)
    fit_text = (f" The dashed line is the least-squares power law PPV = {fit[0]:.3g} r^−{fit[1]:.3g} mm/s (r in m) "
                f"fitted to the vector sums in log–log." if fit else "")
    caption = ("Peak particle velocity against the distance |y| from the track centre line, vector sum and "
               f"components (metrics.json).{fit_text}")
    return Section("fig-ppv", "PPV against distance", figures.save(fig, "ppv_distance", caption))


def judged_frequency(receiver: dict, component: str) -> float:
    """The dominant frequency DIN 4150-3 judges a component at: the lower of spectrum peak and zero crossing."""
    f = receiver.get("f_dom_hz", {}).get(component, {})
    values = [x for x in (f.get("spectrum_peak"), f.get("zero_crossing")) if is_number(x)]
    return min(values) if values else math.nan


def din4150_3_section(data: RunFolder, figures: FigureWriter) -> Section:
    """PPV of each component against its dominant frequency over the DIN 4150-3 foundation guideline."""
    receivers = metric_receivers(data)
    curves = [verdict(r, "din4150_3_foundation") for r in receivers]
    curve = next((v["limit_curve"] for v in curves if v and "limit_curve" in v), None)
    if curve is None:
        return Section("fig-din4150-3", "DIN 4150-3 foundation guideline",
                       note("metrics.json has no DIN 4150-3 foundation verdict with its guideline: no figure."))
    points = {r.get("name", "?"): {c: (judged_frequency(r, c), r.get("ppv_m_per_s", {}).get(c)) for c in COMPONENTS}
              for r in receivers}
    building_class = data.metrics.get("options", {}).get("building_class", "?")
    fig = rf.din4150_3_figure(points, curve)
    caption = (f"PPV of each component against its dominant frequency (metrics.json; the lower of the "
               f"spectrum peak and the zero-crossing frequency, as the verdict uses) and the DIN 4150-3 short-term foundation guideline of building class {building_class}. "
               f"The receivers are in the free field: the points indicate, not measure, the foundation "
               f"values of a building there.")
    return Section("fig-din4150-3", "DIN 4150-3 foundation guideline", figures.save(fig, "din4150_3", caption))


def sleepers_near_defect(data: RunFolder, count: int = 5) -> list[int]:
    """The indices of the `count` sleepers nearest the defect (track/sleepers.csv), in order along x."""
    x = numeric_column(data.sleepers, "x_m", data.folder / "track/sleepers.csv")
    index = numeric_column(data.sleepers, "index", data.folder / "track/sleepers.csv").astype(int)
    defect_x = vehicle_track_values(data.run)[0].get("defect", {}).get("x_m", 0.0)
    nearest = np.argsort(np.abs(x - defect_x))[:count]
    return [int(index[k]) for k in sorted(nearest, key=lambda k: x[k])]


def vehicle_track_figures(data: RunFolder, figures: FigureWriter) -> Section:
    """Sleeper forces near the defect, contact forces, and the motor acceleration with its spectrum."""
    parts = []
    times = defect_times(data)
    if data.sleeper_forces is not None and data.sleepers is not None:
        time = numeric_column(data.sleeper_forces, "time_s", data.folder / "track/sleeper_forces.csv")
        x = dict(zip(data.sleepers["index"].astype(int), data.sleepers["x_m"]))
        forces = {f"sleeper {k} (x = {x[k]:+.2f} m)": data.sleeper_forces[f"s{k:03d}_n"]
                  for k in sleepers_near_defect(data) if f"s{k:03d}_n" in data.sleeper_forces}
        caption = ("Forces of the five sleepers nearest the defect on the soil [kN, downward positive; whole "
                   "sleepers, static vehicle load included] (track/sleeper_forces.csv).")
        parts.append(figures.save(rf.sleeper_force_figure(time, forces, times), "sleeper_forces", caption))
    else:
        parts.append(note("track/sleeper_forces.csv or track/sleepers.csv is missing: no sleeper force figure."))
    if data.vehicle is not None:
        parts.extend(vehicle_figures(data, figures, times))
    else:
        parts.append(note("track/vehicle.csv is missing: no contact force or motor figure."))
    return Section("fig-track", "Vehicle and track", "\n".join(parts))


def vehicle_figures(data: RunFolder, figures: FigureWriter, times: list[float]) -> list[str]:
    """The contact force figure and the motor acceleration figure (track/vehicle.csv, summary.json)."""
    path = data.folder / "track/vehicle.csv"
    time = numeric_column(data.vehicle, "time_s", path)
    summary = data.track_summary or {}
    static = dict(zip(("front", "rear"), summary.get("static_wheel_load_n", [])))
    forces = {w: numeric_column(data.vehicle, f"{w}_contact_force_n", path) for w in ("front", "rear")}
    law = summary.get("contact_law", "?")
    caption = (f"Wheel–rail contact forces [kN] ({law} contact law) with the static wheel loads; a force below "
               f"zero means the wheel would have left the rail.")
    parts = [figures.save(rf.contact_force_figure(time, forces, static, times), "contact_forces", caption)]
    modes = summary.get("vehicle_modes_hz", [])
    marked = [(modes[0], "bounce")] if len(modes) > 0 else []
    marked += [(modes[2], "pitch")] if len(modes) > 2 else []
    dominant = [f for f in summary.get("motor_acceleration_dominant_frequencies_hz", []) if is_number(f)]
    acceleration = numeric_column(data.vehicle, "front_wheel_az_m_per_s2", path)
    caption = ("Acceleration of the motor, rigidly fixed to the front wheel (track/vehicle.csv), against time and "
               "its amplitude spectrum (Hann window, computed for this figure), with the vehicle's bounce and "
               "pitch frequencies (wheels held; track/summary.json) and the dominant frequencies of summary.json. "
               f"Frequency resolution {format_number(summary.get('motor_acceleration_frequency_resolution_hz'), '.3g')}"
               " Hz.")
    parts.append(figures.save(rf.motor_figure(time, acceleration, times, marked, dominant), "motor", caption))
    return parts


def complex_curve(curves: dict, which: str) -> np.ndarray:
    """The complex receptance <which>_re_m_per_n + i <which>_im_m_per_n of a fit.json's curves [m/N]."""
    return np.array(curves[f"{which}_re_m_per_n"], float) + 1j * np.array(curves[f"{which}_im_m_per_n"], float)


def calibration_figures(data: RunFolder, figures: FigureWriter) -> Section | None:
    """The fits of `railvib calibrate` found in the folder: receptance or PPV, and the fitted parameters."""
    if not data.fits:
        return None
    parts = []
    for relative, fit in data.fits:
        curves = fit.get("curves", {})
        if fit.get("kind") == "track" and "frequency_hz" in curves:
            f = np.array(curves["frequency_hz"], dtype=float)
            measured = complex_curve(curves, "measured")
            fitted = complex_curve(curves, "fitted")
            caption = (f"Track receptance at the {fit.get('position', '?')}: measured ({fit.get('measurement', '?')}) "
                       f"against fitted, magnitude and phase ({relative}).")
            parts.append(figures.save(rf.receptance_fit_figure(f, measured, fitted), "receptance_fit", caption))
        elif fit.get("kind") == "soil" and "distance_m" in curves:
            caption = (f"Falling-weight PPV against distance: measured ({fit.get('measurement', '?')}) against the "
                       f"fitted layered-halfspace model, per component, with a power law fitted to each measured "
                       f"component ({relative}).")
            fig = rf.ppv_fit_figure(np.array(curves["distance_m"], float),
                                    np.array(curves["measured_ppv_m_per_s"], float),
                                    np.array(curves["fitted_ppv_m_per_s"], float), curves.get("component"))
            parts.append(figures.save(fig, "ppv_fit", caption))
        else:
            parts.append(note(f"{relative}: no curves of a track or soil fit to draw."))
        parts.append(fit_parameter_table(relative, fit))
    return Section("fig-calibration", "Calibration", "\n".join(parts))


def fit_parameter_table(relative: str, fit: dict) -> str:
    """The fitted parameters of a fit.json: initial, fitted, standard deviation, identifiable."""
    rows = []
    for i, p in enumerate(fit.get("parameters", [])):
        key = json_pointer("parameters", i)
        sd, value = p.get("standard_deviation"), p.get("fitted")
        relative_sd = f"{100 * sd / abs(value):.3g} %" if is_number(sd) and is_number(value) and value else "–"
        rows.append([text_cell(p.get("name", "")),
                     number_cell(p.get("initial"), relative, key + "/initial", spec=".5g"),
                     number_cell(value, relative, key + "/fitted", spec=".5g"),
                     number_cell(sd, relative, key + "/standard_deviation", spec=".3g"), text_cell(relative_sd),
                     text_cell("yes" if p.get("identifiable") else "NO")])
    yes_no = {True: "yes", False: "no"}
    caption = (f"Fitted parameters ({relative}); converged: {yes_no.get(fit.get('converged'), '?')}; poor fit: "
               f"{yes_no.get(fit.get('poor_fit'), '?')}{': ' + fit['poor_fit_reason'] if fit.get('poor_fit') else ''}")
    return table(["parameter", "initial", "fitted", "σ", "σ / fitted", "identifiable"], rows, caption)


def guarded(builder, data: RunFolder, figures: FigureWriter, anchor: str, title: str) -> Section | None:
    """The subsection `builder` makes; a note in its place when a file it reads lacks what it needs."""
    try:
        return builder(data, figures)
    except (ReportInputError, KeyError, ValueError) as error:
        plt.close("all")
        return Section(anchor, title, note(f"Not drawn: {error}."))


def figures_section(data: RunFolder, figures: FigureWriter) -> Section:
    """All the figures of the run, one subsection per topic."""
    builders = [(ground_velocity_figures, "fig-velocity", "Ground velocity"),
                (spectra_figure_section, "fig-spectra", "Spectra"),
                (third_octave_figures, "fig-bands", "One-third-octave levels"),
                (kb_f_figure_section, "fig-kb", "KB_F(t)"),
                (ppv_distance_section, "fig-ppv", "PPV against distance"),
                (din4150_3_section, "fig-din4150-3", "DIN 4150-3 foundation guideline"),
                (vehicle_track_figures, "fig-track", "Vehicle and track"),
                (calibration_figures, "fig-calibration", "Calibration")]
    subsections = [guarded(builder, data, figures, anchor, title) for builder, anchor, title in builders]
    return Section("figures", "Figures", "", [s for s in subsections if s is not None])


# --- Tables ------------------------------------------------------------------------------------

#: Rows of the per-receiver metric table: label, key in metrics.json, scale, format, with a "max"/"vector_sum" column.
METRIC_ROWS = [("PPV [mm/s]", "ppv_m_per_s", 1e3, ".4g", "vector_sum"),
               ("f_dom, spectrum peak [Hz]", "f_dom_hz/{c}/spectrum_peak", 1.0, ".4g", None),
               ("f_dom, zero crossing [Hz]", "f_dom_hz/{c}/zero_crossing", 1.0, ".4g", None),
               ("RMS over the averaging duration [mm/s]", "rms_m_per_s", 1e3, ".4g", None),
               ("Lv [dB re 1e-9 m/s]", "Lv_dB_re_1e-9_m_per_s", 1.0, ".1f", None),
               ("Lv,Fmax [dB re 1e-9 m/s]", "Lv_Fmax_dB_re_1e-9_m_per_s", 1.0, ".1f", None),
               ("Lv,Fmax [dB re 5e-8 m/s]", "Lv_Fmax_dB_re_5e-8_m_per_s", 1.0, ".1f", None),
               ("largest 1 s level [VdB re 1 µin/s]", "Lv_1s_max_VdB_re_1e-6_in_per_s", 1.0, ".1f", "max"),
               ("KB_Fmax [-]", "KB_Fmax", 1.0, ".4g", "max"),
               ("KB_FTm [-]", "KB_FTm", 1.0, ".4g", "max"),
               ("KB_FTr [-]", "KB_FTr", 1.0, ".4g", "max"),
               ("MTVV, Wm [m/s²]", "MTVV_Wm_m_per_s2", 1.0, ".4g", None),
               ("RMS, Wm [m/s²]", "rms_Wm_m_per_s2", 1.0, ".4g", None),
               ("VDV of the event [m/s^1.75]", "VDV_m_per_s1.75", 1.0, ".4g", None),
               ("VDV of the period [m/s^1.75]", "VDV_period_m_per_s1.75", 1.0, ".4g", None),
               ("eVDV of the event [m/s^1.75]", "eVDV_m_per_s1.75", 1.0, ".4g", None),
               ("crest factor, Wd/Wb [-]", "crest_factor", 1.0, ".4g", None)]


def pointer_value(document: dict, pointer: str) -> object:
    """The value at a JSON Pointer of a document, or None."""
    value: object = document
    for part in pointer.strip("/").split("/"):
        part = part.replace("~1", "/").replace("~0", "~")
        if isinstance(value, dict):
            value = value.get(part)
        elif isinstance(value, list) and part.isdigit() and int(part) < len(value):
            value = value[int(part)]
        else:
            return None
    return value


def metric_pointer(index: int, path: str, component: str) -> str:
    """The JSON Pointer of a receiver's metric for one component ("{c}" in the path, or appended)."""
    keys = path.replace("{c}", component) if "{c}" in path else f"{path}/{component}"
    return json_pointer("receivers", index) + "/" + "/".join(json_pointer(k)[1:] for k in keys.split("/"))


def receiver_metric_table(data: RunFolder, index: int, receiver: dict) -> str:
    """One receiver's metrics per component (x, y, z) and their vector sum or maximum."""
    rows = []
    for label, path, scale, spec, total in METRIC_ROWS:
        cells = [text_cell(label)]
        for c in COMPONENTS:
            key = metric_pointer(index, path, c)
            cells.append(number_cell(pointer_value(data.metrics, key), METRICS, key, scale, spec))
        if total:
            key = metric_pointer(index, path, total)
            cells.append(number_cell(pointer_value(data.metrics, key), METRICS, key, scale, spec))
        else:
            cells.append(text_cell("", "num"))
        rows.append(cells)
    weighting = receiver.get("VDV_weighting", {})
    rows.append([text_cell("VDV weighting")] + [text_cell(weighting.get(c, "–")) for c in COMPONENTS]
                + [text_cell("")])
    caption = (f"{receiver.get('name')} at x = {receiver.get('x_m')} m, y = {receiver.get('y_m')} m, z = "
               f"{receiver.get('z_m')} m; record {format_number(receiver.get('duration_s'), '.4g')} s, averaging "
               f"duration {format_number(receiver.get('averaging_duration_s'), '.4g')} s; KB governing component "
               f"{receiver.get('KB_governing_component', '?')}")
    return table(["quantity", "x (along)", "y (across)", "z (vertical)", "vector sum / max"], rows, caption)


def verdict_table(data: RunFolder) -> str:
    """Every verdict of every receiver: standard, quantity, value, limit, unit, verdict, reason."""
    rows = []
    for i, r in enumerate(metric_receivers(data)):
        for j, v in enumerate(r.get("verdicts", [])):
            key = json_pointer("receivers", i, "verdicts", j)
            scale, unit = (1e3, "mm/s") if v.get("unit") == "m/s" else (1.0, v.get("unit", ""))
            rows.append([row_start(v.get("passes")), text_cell(r.get("name")),
                         text_cell(v.get("standard", "")), text_cell(v.get("quantity", "")),
                         number_cell(v.get("value"), METRICS, key + "/value", scale, ".4g"),
                         number_cell(v.get("limit"), METRICS, key + "/limit", scale, ".4g"), text_cell(unit),
                         verdict_cell(v.get("passes")), text_cell(v.get("reason", ""))])
    return table_with_row_classes(["receiver", "standard", "quantity", "value", "limit", "unit", "verdict", "reason"],
                                  rows)


def tables_section(data: RunFolder) -> Section:
    """The metric tables per receiver and the verdict table."""
    receivers = metric_receivers(data)
    if not receivers:
        return Section("tables", "Metrics and verdicts", note("metrics.json is missing: no metric or verdict table."))
    metric_parts = [receiver_metric_table(data, i, r) for i, r in enumerate(receivers)]
    subsections = [Section("tables-metrics", "Metrics per receiver and component", "\n".join(metric_parts)),
                   Section("tables-verdicts", "Verdicts", verdict_table(data))]
    return Section("tables", "Metrics and verdicts", "", subsections)


def run_sections(folder: Path, run: dict, figures: FigureWriter) -> list[Section]:
    """The run's sections before any validation: provenance, summary, figures and tables."""
    data = load_run_folder(folder, run)
    return [provenance_section(data), summary_section(data), figures_section(data, figures), tables_section(data)]
