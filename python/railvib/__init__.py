"""railvib: ground vibration from railway vehicles, as a Python module.

The in-memory pipeline of the railvib program: a case read once and edited by key path, the
vehicle-track, soil and metrics stages, and the whole chain, with results as numpy arrays and
dicts (SI units, the unit in every name). Errors carry the program's messages: InvalidInput (a
ValueError) for bad input, NumericalError (a RuntimeError) when a computation fails.

    import railvib
    case = railvib.Case.default()            # or railvib.Case.load("case.toml")
    case["vehicle.speed_m_per_s"] = 50 / 3.6
    run = railvib.simulate(case)             # soil_method="fe" for the 3D FE soil
    run["metrics"]["receivers"][0]["ppv_m_per_s"]["vector_sum"]
"""

from ._railvib import (  # noqa: F401 (the module's interface)
    Case,
    GreensCache,
    InvalidInput,
    NumericalError,
    __version__,
    assess,
    calibrate_soil,
    calibrate_track,
    git_revision,
    halfspace_frf,
    set_log_level,
    simulate,
    track,
)

__all__ = [
    "Case",
    "GreensCache",
    "InvalidInput",
    "NumericalError",
    "assess",
    "calibrate_soil",
    "calibrate_track",
    "halfspace_frf",
    "set_log_level",
    "simulate",
    "track",
]
