"""railvib.Case: reading, key paths, and errors with the program's messages (fast)."""

import math
import re

import pytest

import railvib
from conftest import SHIPPED_CASE


def test_the_default_case_is_the_shipped_one():
    a, b = railvib.Case.default(), railvib.Case.load(str(SHIPPED_CASE))
    assert a.text == b.text
    assert a["vehicle.speed_m_per_s"] == pytest.approx(30 / 3.6, rel=1e-4)
    assert [r["name"] for r in a.receivers] == ["R2", "R4", "R8", "R12"]


def test_a_value_is_set_and_read_back_by_its_key_path():
    case = railvib.Case.default()
    case["vehicle.speed_m_per_s"] = 12.5
    case.set("soil.layers[1].youngs_modulus_pa", 3.5e8)
    assert case["vehicle.speed_m_per_s"] == 12.5
    assert case.get("soil.layers[1].youngs_modulus_pa") == 3.5e8
    # The edit keeps the rest of the text: comments stay.
    assert "#" in case.text
    case["contact.law"] = "linear"
    assert case["contact.law"] == "linear"
    layers = case["soil.layers"]
    assert isinstance(layers, list) and len(layers) >= 2
    assert math.isfinite(layers[0]["thickness_m"])


def test_a_copy_is_independent():
    a = railvib.Case.default()
    b = a.copy()
    b["vehicle.speed_m_per_s"] = 5.0
    assert a["vehicle.speed_m_per_s"] != 5.0


def test_a_missing_key_raises_invalid_input():
    with pytest.raises(railvib.InvalidInput, match="no key 'vehicle.no_such_key'"):
        railvib.Case.default()["vehicle.no_such_key"]


def test_an_out_of_range_value_raises_the_programs_message_and_leaves_the_case(tmp_path, program):
    good = tmp_path / "case.toml"
    good.write_text(SHIPPED_CASE.read_text())
    case = railvib.Case.load(str(good))
    with pytest.raises(railvib.InvalidInput) as raised:
        case["track.railpad_stiffness_n_per_m"] = -1
    assert isinstance(raised.value, ValueError)
    assert case["track.railpad_stiffness_n_per_m"] > 0  # unchanged
    # The same value in a file, checked by the program: the same message, naming the file.
    bad = tmp_path / "bad.toml"
    bad.write_text(re.sub(r"(?m)^(railpad_stiffness_n_per_m\s*=\s*)[-+0-9.eE_]+", r"\g<1>-1",
                          good.read_text(), count=1))
    code, _, err = program("check", bad)
    assert code == 2
    message = err.strip().removeprefix("railvib: error: ")
    assert message == str(raised.value).replace(str(good), str(bad))


def test_a_malformed_case_file_raises_invalid_input(tmp_path):
    bad = tmp_path / "broken.toml"
    bad.write_text("[vehicle\nspeed_m_per_s = 1\n")
    with pytest.raises(railvib.InvalidInput, match="broken.toml"):
        railvib.Case.load(str(bad))


def test_hostile_values_raise_invalid_input_with_the_key():
    case = railvib.Case.default()
    for key, value, words in [
        ("soil.layers[abc].damping_ratio", 0.01, "must be an index"),
        ("vehicle.speed_m_per_s", 10**400, "beyond 64 bits"),
        ("track.sleeper_count", 2**70, "beyond 64 bits"),
        ("contact.law", [{"a": 1}], "not a number, a string or a bool"),
        ("contact.law", None, "give a number, a string, a bool or a list"),
    ]:
        with pytest.raises(railvib.InvalidInput, match=re.escape(words)):
            case[key] = value
    # An exact number: what is set is what is read back.
    case["vehicle.speed_m_per_s"] = 50 / 3.6
    assert case["vehicle.speed_m_per_s"] == 50 / 3.6
    with pytest.raises(railvib.InvalidInput, match="set_log_level"):
        railvib.set_log_level("loud")
    with pytest.raises(railvib.InvalidInput, match="Case.load"):
        railvib.Case.load("")


def test_assess_and_halfspace_frf_refuse_what_they_cannot_use():
    import numpy as np

    case = railvib.Case.default()
    with pytest.raises(railvib.InvalidInput, match="at least two samples"):
        railvib.assess(case, 1e-3, {"R2": np.zeros((3, 1))})
    with pytest.raises(railvib.InvalidInput, match="shape"):
        railvib.assess(case, 1e-3, {"R2": np.zeros((2, 100))})
    with pytest.raises(railvib.InvalidInput, match="same samples"):
        railvib.assess(case, 1e-3, {"R2": np.zeros((3, 100)), "R4": np.zeros((3, 90))})
    with pytest.raises(railvib.InvalidInput, match="dt_s"):
        railvib.assess(case, float("nan"), {"R2": np.zeros((3, 100))})
    with pytest.raises(railvib.InvalidInput, match="not among"):
        railvib.assess(case, 1e-3, {"R99": np.zeros((3, 100))})
    for fmax in (float("nan"), -5.0, 0.0, 1e30):
        with pytest.raises(railvib.InvalidInput, match="fmax_hz"):
            railvib.halfspace_frf(case, fmax_hz=fmax)
