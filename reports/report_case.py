"""The case part of the report: the assumptions of a run, its parameters with their sources and
uncertainties, and the known limits.

The parameters are the resolved values of run.json. When the case is the shipped Brussels T2000
case, each value left as shipped gets the source, confidence class and notes of
datasets/brussels_t2000/PROVENANCE.md; a value the case changed says so; a value fitted by
`railvib calibrate` gets the standard deviation of the case's [calibration.*] record. The fixed
known limits are reports/known_limits.md; the run adds what it shows (a wheel pulled by the
linear contact law, a wheel that does not reach the defect).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from report_html import (Section, esc, format_number, html_cell, inline_markdown, is_number, json_pointer,
                         markdown_to_html, number_cell, table, text_cell)
from report_io import calibrated_values, case_value, parse_case_text, read_json, read_provenance

METRICS = "metrics.json"
RUN = "run.json"
#: Unit of a key from its suffix (longest suffix first).
UNIT_SUFFIXES = [("_n_s_per_m", "N·s/m"), ("_n_per_m1p5", "N/m^1.5"), ("_n_per_m", "N/m"),
                 ("_m_per_s2", "m/s²"), ("_m_per_s", "m/s"), ("_kg_per_m3", "kg/m³"), ("_kg_per_m", "kg/m"),
                 ("_kg_m2", "kg·m²"), ("_kg", "kg"), ("_pa", "Pa"), ("_m4", "m⁴"), ("_hz", "Hz"), ("_m", "m"),
                 ("_s", "s"), ("_ratio", "–"), ("_n", "N")]


def vehicle_track_values(run: dict) -> tuple[dict, list[str]]:
    """The resolved vehicle–track blocks of run.json and their JSON Pointer prefix.

    A `railvib simulate` run.json holds them under resolved_case.vehicle_track, a `railvib track`
    one directly under resolved_case.
    """
    resolved = run.get("resolved_case", {}) or {}
    if isinstance(resolved.get("vehicle_track"), dict):
        return resolved["vehicle_track"], ["resolved_case", "vehicle_track"]
    return (resolved, ["resolved_case"]) if "vehicle" in resolved else ({}, [])


def assumptions(run: dict, metrics: dict | None) -> list[str]:
    """The modelling and assessment assumptions of this run, one Markdown line each."""
    resolved = run.get("resolved_case", {})
    vt = vehicle_track_values(run)[0]
    soil = resolved.get("soil", {})
    items = ["Decoupled approach (Kouroussis, Verlinden & Conti 2009): the vehicle and the track are solved first "
             "on a rigid base; the forces of the sleepers on the soil are then the loads of the soil model."]
    contact, defect = vt.get("contact", {}), vt.get("defect", {})
    if contact:
        items.append(f"Wheel–rail contact: the **{contact.get('law', '?')}** law; defect `{defect.get('kind', '?')}` "
                     f"of {format_number(1e3 * defect.get('height_m', math.nan), '.3g')} mm over "
                     f"{format_number(1e3 * defect.get('length_m', math.nan), '.3g')} mm at x = "
                     f"{defect.get('x_m', '?')} m, wheel-radius filtering "
                     f"{'on' if defect.get('wheel_radius_filter') else 'off'}.")
    method = run.get("soil_method", soil.get("method", "?"))
    if method == "halfspace":
        items.append("Soil: the analytical layered halfspace (exact stiffness matrices, wavenumber integration, "
                     "complex-frequency time synthesis); each sleeper force acts on a rectangular footprint; "
                     "material damping as complex moduli μ(1 + 2iβ).")
    elif method == "fe":
        fe = soil.get("fe_summary") or {}
        items.append(f"Soil: the 3D FE model ({fe.get('geometry', '?')}, {fe.get('elements', '?')} elements, "
                     f"time step {format_number(fe.get('time_step_s'), '.3g')} s, border "
                     f"{fe.get('boundary', '?')}), explicit central differences, Rayleigh damping matched to β over "
                     f"{fe.get('rayleigh_band_hz', '?')} Hz.")
    for i, layer in enumerate(soil.get("layers", [])):
        thickness = layer.get("thickness_m")
        name = f"Layer {i + 1} ({thickness} m thick)" if is_number(thickness) else f"Layer {i + 1} (the halfspace)"
        items.append(f"{name}: c_S = "
                     f"{format_number(layer.get('shear_wave_speed_m_per_s'), '.4g')} m/s, c_P = "
                     f"{format_number(layer.get('compression_wave_speed_m_per_s'), '.4g')} m/s, derived from E, ν, ρ "
                     f"(never the paper's quoted speeds).")
    if metrics:
        o = metrics.get("options", {})
        items.append(f"Assessment: DIN 4150-2 area {o.get('area')} by {o.get('period')}"
                     f"{' as urban surface rail (A_u, A_r × 1.5)' if o.get('urban_surface_rail') else ''}, "
                     f"{o.get('passes_per_period')} passes per period ({o.get('passes_in_rest_hours')} in the rest "
                     f"hours); DIN 4150-3 building class {o.get('building_class')}; FTA category "
                     f"{o.get('fta_category')}, {o.get('fta_event_frequency')} events; bands "
                     f"{format_number(o.get('band_min_hz'), 'g')}–{format_number(o.get('band_max_hz'), 'g')} Hz "
                     f"({o.get('band_method')}); Wm running RMS "
                     f"τ = {o.get('running_rms_tau_s')} s; "
                     + ("the record holds the whole event with the ground at rest before and after it."
                        if o.get("quiet_outside_record") else "the record is a measured, continuous one."))
        verdicts = metrics.get("methods", {}).get("verdicts")
        if verdicts:
            items.append(f"Verdicts: {verdicts}.")
    return items


def unit_of(key: str) -> str:
    """The unit of a case key from its suffix; empty when it has none."""
    return next((unit for suffix, unit in UNIT_SUFFIXES if key.endswith(suffix)), "")


@dataclass
class ParameterRow:
    """One parameter of the parameter table."""

    block: str           # as in PROVENANCE.md: "vehicle", "soil.layers[0]", "receivers.R2"
    key: str
    value: object
    pointer: str         # in run.json
    layer_is_last: bool = False


#: The order of the vehicle–track blocks in the parameter table (others follow).
BLOCK_ORDER = ["vehicle", "track", "contact", "defect", "simulation"]


def key_order(case: dict, block: str, keys: list[str]) -> list[str]:
    """`keys` in the order of the case file's block (tomllib keeps it), the others after them."""
    in_case = list(case.get(block, {})) if isinstance(case.get(block), dict) else []
    return sorted(keys, key=lambda k: (in_case.index(k) if k in in_case else len(in_case), k))


def parameter_rows(run: dict, case: dict) -> list[ParameterRow]:
    """The resolved values of run.json: vehicle–track blocks, soil layers, receivers, in case-file order."""
    resolved = run.get("resolved_case", {})
    values, prefix = vehicle_track_values(run)
    blocks = {b: v for b, v in values.items() if isinstance(v, dict)}
    rows = []
    for block in sorted(blocks, key=lambda b: (BLOCK_ORDER.index(b) if b in BLOCK_ORDER else len(BLOCK_ORDER), b)):
        rows += [ParameterRow(block, k, blocks[block][k], json_pointer(*prefix, block, k))
                 for k in key_order(case, block, list(blocks[block]))]
    layers = resolved.get("soil", {}).get("layers", [])
    for i, layer in enumerate(layers):
        rows += [ParameterRow(f"soil.layers[{i}]", k, v, json_pointer("resolved_case", "soil", "layers", i, k),
                              i == len(layers) - 1) for k, v in layer.items()]
    for i, receiver in enumerate(resolved.get("soil", {}).get("receivers", [])):
        rows += [ParameterRow(f"receivers.{receiver.get('name')}", k, v,
                              json_pointer("resolved_case", "soil", "receivers", i, k))
                 for k, v in receiver.items() if k != "name"]
    return rows


def same_value(a: object, b: object) -> bool:
    """Two case values are the same (numbers to 1e-12 relative)."""
    if is_number(a) and is_number(b):
        return math.isclose(float(a), float(b), rel_tol=1e-12, abs_tol=0.0)
    return a == b


def provenance_of(row: ParameterRow, provenance: dict, case: dict, shipped: dict):
    """The PROVENANCE.md entry of a parameter when it applies (the case is the shipped one, value unchanged)."""
    candidates = [(row.block, row.key)]
    if row.layer_is_last:
        candidates.append(("soil.layers[-1]", row.key))
    for where in candidates:
        entry = provenance.get(where)
        if entry is not None:
            mine = case_value(case, row.block, row.key)
            theirs = case_value(shipped, where[0], row.key)
            return entry if same_value(mine, theirs) else "changed"
    return None


def parameter_value_cell(row: ParameterRow) -> str:
    """A parameter's value: numbers tied to run.json (integers in full), booleans as in TOML."""
    if isinstance(row.value, bool):
        return text_cell("true" if row.value else "false")
    if isinstance(row.value, int):
        return number_cell(row.value, RUN, row.pointer, spec="d")
    if is_number(row.value):
        return number_cell(row.value, RUN, row.pointer, spec=".6g")
    return text_cell(row.value)


def parameters_section(run: dict, source_root: Path) -> Section:
    """The resolved parameters with their source, confidence, notes and calibrated standard deviations."""
    case = parse_case_text(run.get("case_text", ""))
    shipped_path = source_root / "datasets/brussels_t2000/case.toml"
    shipped = parse_case_text(shipped_path.read_text(encoding="utf-8")) if shipped_path.is_file() else {}
    is_shipped = bool(shipped) and case.get("title") == shipped.get("title")
    provenance = read_provenance(source_root / "datasets/brussels_t2000/PROVENANCE.md") if is_shipped else {}
    calibrated = {(v.block, v.key): v for v in calibrated_values(case)}
    rows = []
    for row in parameter_rows(run, case):
        value_cell = parameter_value_cell(row)
        entry = provenance_of(row, provenance, case, shipped)
        cal = calibrated.get((row.block, row.key))
        if cal is not None:
            source, confidence, notes = f"calibrated ([calibration.{cal.record}])", "fitted", \
                f"initial {format_number(cal.initial, '.5g')}"
        elif entry == "changed":
            source, confidence, notes = "this case", "–", "changed from the shipped T2000 case"
        elif entry is not None:
            source, confidence, notes = entry.source, entry.confidence, entry.notes
        elif row.key.endswith("wave_speed_m_per_s"):
            source, confidence, notes = "derived", "derived", "from E, ν, ρ of the layer"
        else:
            source, confidence, notes = ("this case" if not is_shipped else "–"), "–", ""
        sd = cal.standard_deviation if cal is not None else None
        rows.append([text_cell(row.block), html_cell(f"<code>{esc(row.key)}</code>"), value_cell,
                     text_cell(unit_of(row.key)), number_cell(sd, spec=".3g"), text_cell(source),
                     text_cell(confidence), text_cell(notes)])
    lead = ("<p>Every value the run used (run.json, resolved case). "
            + ("The case is the shipped Brussels T2000 case: sources, confidence classes and notes are those of "
               "datasets/brussels_t2000/PROVENANCE.md for every value left as shipped." if is_shipped else
               "The case is not the shipped T2000 case: no provenance is given beyond the case file.")
            + (" σ is the standard deviation of a calibrated value ([calibration.*] record of the case)."
               if calibrated else "") + "</p>")
    return Section("parameters", "Parameters", lead + table(
        ["block", "key", "value", "unit", "σ", "source", "confidence", "notes"], rows))


def known_limits_section(source_root: Path, extra: list[str] | None = None) -> Section:
    """The fixed known limits (reports/known_limits.md) and any that this run adds."""
    path = source_root / "reports/known_limits.md"
    text = path.read_text(encoding="utf-8") if path.is_file() else ""
    lines = text.splitlines()
    body = markdown_to_html("\n".join(lines[1:] if lines and lines[0].startswith("# ") else lines))
    if extra:
        body += "<h3>In this run</h3><ul>" + "".join(f"<li>{esc(e)}</li>" for e in extra) + "</ul>"
    return Section("limits", "Known limits", body)


def run_limits(folder: Path, run: dict) -> list[str]:
    """Limits this run shows: contact lost or pulled, wheels not reaching the defect, a band-limited soil response."""
    summary = read_json(folder / "track/summary.json") or {}
    out = []
    for wheel, low in zip(summary.get("wheels", ["front", "rear"]), summary.get("min_contact_force_n", [])):
        if is_number(low) and low < 0:
            out.append(f"The {summary.get('contact_law', '?')} contact law pulled the {wheel} wheel with "
                       f"{-low / 1e3:.3g} kN: in reality it would have left the rail.")
    lost = summary.get("contact_lost", [])
    for wheel, was_lost in zip(summary.get("wheels", ["front", "rear"]), lost if isinstance(lost, list) else []):
        if was_lost is True and summary.get("contact_law") == "hertz":
            out.append(f"The {wheel} wheel lost contact with the rail during the run.")
    duration = vehicle_track_values(run)[0].get("simulation", {}).get("duration_s", math.inf)
    for wheel, t in zip(summary.get("wheels", ["front", "rear"]), summary.get("defect_times_s", [])):
        if is_number(t) and not 0.0 <= t <= duration:
            out.append(f"The {wheel} wheel does not reach the defect within the {duration} s record.")
    band = run.get("band_limit") or {}
    if band.get("band_limited") is True:
        shares = band.get("rolloff_energy_share", {})
        worst = max(shares.items(), key=lambda item: item[1].get("share", 0.0), default=None)
        low, high = band.get("rolloff_hz", [math.nan, math.nan])
        if worst is not None:
            out.append(f"The soil response is band-limited: {100 * worst[1]['share']:.0f} % of {worst[0]} "
                       f"v{worst[1].get('component', '?')}'s energy lies in the roll-off {low:.0f}–{high:.0f} Hz of "
                       f"the soil method's band limit (threshold {100 * band.get('threshold_share', 0.05):.0f} %). "
                       f"Peak values (PPV, f_dom) depend on the band limit and are lower than converged ones; "
                       f"the one-third-octave levels below {low:.0f} Hz are not affected (run.json, band_limit).")
    convergence = band.get("convergence") or {}
    if convergence.get("automatic") and convergence.get("converged") is False:
        out.append(f"The halfspace band did not converge below its ceiling of {convergence.get('ceiling_hz')} Hz: "
                   f"{', '.join(convergence.get('unconverged_receivers', []))} still changed on the last raise; their "
                   f"peak values are those at the ceiling (run.json, band_limit.convergence).")
    comparison = band.get("fe_against_converged_halfspace") or {}
    ratios = [r.get("fe_to_halfspace_ppv_ratio") for r in (comparison.get("receivers") or {}).values()]
    ratios = [x for x in ratios if is_number(x)]
    if ratios:
        out.append(f"The 3D FE soil cannot converge this case on one machine: it is band-limited to "
                   f"{comparison.get('fe_band_limit_hz')} Hz, and its PPV is {min(ratios):.2f}–{max(ratios):.2f} times "
                   f"the converged halfspace's on the same case (run.json, band_limit.fe_against_converged_halfspace).")
    return out


def standards_table(metrics: dict | None) -> str:
    """The standards and editions the metrics apply, and how each quantity is formed (metrics.json)."""
    if not metrics:
        return ""
    rows = [[text_cell(key.replace("_", " ")), text_cell(value)] for key, value in metrics.get("standards", {}).items()]
    rows += [[text_cell(f"method: {key.replace('_', ' ')}"), text_cell(value)]
             for key, value in metrics.get("methods", {}).items()]
    return table(["what", "standard, edition or method"], rows, "Standards and methods of the metrics (metrics.json)")


def closing_sections(folder: Path, run: dict, source_root: Path) -> list[Section]:
    """Assumptions (with the standards of the metrics), parameters and known limits."""
    metrics = read_json(folder / METRICS)
    items = "".join(f"<li>{inline_markdown(i)}</li>" for i in assumptions(run, metrics))
    return [Section("assumptions", "Assumptions", f"<ul>{items}</ul>" + standards_table(metrics)),
            parameters_section(run, source_root), known_limits_section(source_root, run_limits(folder, run))]
