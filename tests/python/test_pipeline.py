"""railvib.simulate and the stages against the program: the same numbers, Green's functions kept
across a speed study, errors as exceptions. The shipped case at a fixed band of 150 Hz (the
chain's plumbing, not its convergence: tests/pipeline check that), about 20 s."""

import csv

import numpy as np
import pytest

import railvib


def read_receivers_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, values = rows[0], np.array(rows[1:], dtype=float)
    return {name: values[:, j] for j, name in enumerate(header)}


def cheap_case():
    case = railvib.Case.default()
    case["halfspace.fmax_hz"] = 150.0
    return case


@pytest.fixture(scope="module")
def greens():
    return railvib.GreensCache()


@pytest.fixture(scope="module")
def shipped_run(greens):
    railvib.set_log_level("error")
    return railvib.simulate(cheap_case(), greens=greens)


def test_simulate_gives_the_programs_receiver_velocities(tmp_path, program, shipped_run):
    (tmp_path / "case.toml").write_text(cheap_case().text)
    code, _, err = program("-q", "simulate", tmp_path / "case.toml", "--out", tmp_path / "run")
    assert code == 0, err
    columns = read_receivers_csv(tmp_path / "run" / "soil" / "receivers.csv")
    soil = shipped_run["soil"]
    np.testing.assert_allclose(soil["time_s"], columns["time_s"], rtol=1e-12, atol=0)
    for name, v in soil["velocity_m_per_s"].items():
        for c, axis in enumerate("xyz"):
            file_values = columns[f"{name}_v{axis}_m_per_s"]
            # 1e-12 of the record's peak: the file holds every double exactly (shortest round trip).
            assert np.max(np.abs(v[c] - file_values)) <= 1e-12 * np.max(np.abs(file_values)), (name, axis)


def test_the_metrics_are_the_programs_and_assess_reproduces_them(shipped_run):
    metrics = shipped_run["metrics"]
    names = [r["name"] for r in metrics["receivers"]]
    assert names == ["R2", "R4", "R8", "R12"]
    soil = shipped_run["soil"]
    again = railvib.assess(cheap_case(), soil["time_s"][1] - soil["time_s"][0],
                           soil["velocity_m_per_s"], soil["time_s"][0])
    for a, b in zip(metrics["receivers"], again["receivers"]):
        assert a["ppv_m_per_s"]["vector_sum"] == pytest.approx(b["ppv_m_per_s"]["vector_sum"], rel=1e-12)
    assert shipped_run["band_limit"]["band_limit_hz"] == 150.0


def test_a_speed_study_reuses_the_greens_functions_and_changes_nothing(shipped_run, greens):
    first = shipped_run
    evaluated = greens.evaluated_bins
    assert greens.reused_bins == 0 and evaluated > 0
    case = cheap_case()
    case["vehicle.speed_m_per_s"] = 40 / 3.6
    second = railvib.simulate(case, greens=greens)
    assert greens.reused_bins == evaluated and greens.evaluated_bins == evaluated
    fresh = railvib.simulate(case)
    for name, v in fresh["soil"]["velocity_m_per_s"].items():
        np.testing.assert_array_equal(second["soil"]["velocity_m_per_s"][name], v)
    # A faster vehicle on the same step: a stronger response near the track (control: the study
    # changed something).
    assert (second["metrics"]["receivers"][0]["ppv_m_per_s"]["vector_sum"]
            != first["metrics"]["receivers"][0]["ppv_m_per_s"]["vector_sum"])


def test_track_returns_the_sleeper_forces():
    run = railvib.track(railvib.Case.default())
    forces = run["sleeper_force_n"]
    assert forces.shape == (run["sleeper_x_m"].size, run["time_s"].size)
    # At rest the sleepers carry the bogie's weight (both rails).
    assert forces[:, 0].sum() == pytest.approx(run["summary"]["static_vehicle_load_n"], rel=1e-6)
    assert forces[:, 0].sum() == pytest.approx(2 * sum(run["summary"]["static_wheel_load_n"]), rel=1e-6)


def test_halfspace_frf_is_the_programs(tmp_path, program):
    code, _, err = program("-q", "halfspace", "--out", tmp_path / "hs")
    assert code == 0, err
    with open(tmp_path / "hs" / "frf.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    frf = railvib.halfspace_frf(railvib.Case.default())
    r2 = [r for r in rows if r["receiver"] == "R2"]
    j = frf["receivers"].index("R2")
    for k in (0, len(r2) // 2, len(r2) - 1):
        file_value = complex(float(r2[k]["uz_re_m_per_n"]), float(r2[k]["uz_im_m_per_n"]))
        assert frf["uz_m_per_n"][k, j] == pytest.approx(file_value, rel=1e-9)  # frf.csv: 10 digits


def test_bad_input_and_numerical_failure_raise_the_programs_exceptions():
    case = railvib.Case.default()
    with pytest.raises(railvib.InvalidInput, match="--soil-method"):
        railvib.simulate(case, soil_method="boundary-elements")
    case["receivers[0].z_m"] = -1.0  # buried: the halfspace gives the surface motion only
    with pytest.raises(railvib.InvalidInput, match="surface motion only"):
        railvib.simulate(case)
    stiff = railvib.Case.default()
    stiff["simulation.max_steps"] = 100
    with pytest.raises(railvib.NumericalError):
        railvib.track(stiff)
