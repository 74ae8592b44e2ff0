"""Sextant: inertial navigation with numpy in and out.

The functions call Sextant's Rust pipelines (the same runs, defaults and checks as the
``sextant`` command line) with the GIL released. Units are in every name: angles in degrees
where the name says ``_deg``, rates in rad/s, specific force in m/s², magnetic field in µT,
positions in degrees and metres (WGS84). Failures raise :class:`SextantError` with the
pipeline's message (file, line, key).
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Any, Mapping, Optional, Union

import numpy as np

from ._sextant import (
    Ahrs,
    SextantError,
    __version__,
    allan,
    budget_gnss,
    budget_heading,
    budget_ins,
    budget_rf,
    budget_serial,
    calibrate_imu,
    calibrate_mag,
    chi2_quantile,
    heading_budget,
    identify_noise,
    ins_budget,
    read_csv,
    simulate,
    spp,
)
from . import _sextant

__all__ = [
    "Ahrs",
    "NavResult",
    "SextantError",
    "__version__",
    "allan",
    "attitude",
    "budget_gnss",
    "budget_heading",
    "budget_ins",
    "budget_rf",
    "budget_serial",
    "calibrate_imu",
    "calibrate_mag",
    "chi2_quantile",
    "dcm2quat",
    "dcm2ypr",
    "ecef2lla",
    "geoid",
    "heading_budget",
    "identify_noise",
    "igrf",
    "ins",
    "ins_budget",
    "lla2ecef",
    "ned",
    "quat2dcm",
    "quat2ypr",
    "read_csv",
    "simulate",
    "spp",
    "wmm",
    "ypr2dcm",
    "ypr2quat",
]

PathLike = Union[str, os.PathLike]


# ----------------------------------------------------------------------------------------
# Geodesy and world models: numpy broadcasting in Python, the loop in Rust.


def _flat(*args: Any) -> tuple[tuple[int, ...], list[np.ndarray]]:
    arrays = np.broadcast_arrays(*[np.asarray(a, dtype=np.float64) for a in args])
    return arrays[0].shape, [np.ascontiguousarray(a).ravel() for a in arrays]


def _shaped(shape: tuple[int, ...], arrays: Any) -> Any:
    return tuple(np.reshape(a, shape) for a in arrays)


def lla2ecef(lat_deg: Any, lon_deg: Any, alt_m: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """WGS84 geodetic latitude, longitude (degrees) and ellipsoidal height (m) to ECEF
    x, y, z (m). Inputs broadcast like numpy operands."""
    shape, flat = _flat(lat_deg, lon_deg, alt_m)
    return _shaped(shape, _sextant.lla2ecef(*flat))


def ecef2lla(x_m: Any, y_m: Any, z_m: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """ECEF x, y, z (m) to WGS84 latitude, longitude (degrees) and ellipsoidal height (m)."""
    shape, flat = _flat(x_m, y_m, z_m)
    return _shaped(shape, _sextant.ecef2lla(*flat))


def ned(
    lat_deg: Any, lon_deg: Any, alt_m: Any, lat0_deg: float, lon0_deg: float, alt0_m: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """North, east, down (m) of geodetic points in the local tangent plane at the reference
    point (lat0_deg, lon0_deg, alt0_m), like ``pymap3d.geodetic2ned``."""
    shape, flat = _flat(lat_deg, lon_deg, alt_m)
    return _shaped(shape, _sextant.ned(*flat, float(lat0_deg), float(lon0_deg), float(alt0_m)))


def wmm(
    lat_deg: Any,
    lon_deg: Any,
    alt_m: Any,
    year: Any,
    model: str = "wmm2025",
    extrapolate: bool = False,
) -> dict[str, np.ndarray]:
    """Geomagnetic field at points and decimal-year dates: ``x_nt, y_nt, z_nt`` (north, east,
    down, nT), ``h_nt, f_nt`` (horizontal and total intensity, nT), ``declination_deg`` and
    ``inclination_deg``. ``model``: wmm2025, wmm2020, wmmhr2025 or igrf14. A date outside the
    model's validity raises unless ``extrapolate``."""
    shape, flat = _flat(lat_deg, lon_deg, alt_m, year)
    out = _sextant.magnetic(*flat, model=model, extrapolate=extrapolate)
    return {k: np.reshape(v, shape) for k, v in out.items()}


def igrf(lat_deg: Any, lon_deg: Any, alt_m: Any, year: Any) -> dict[str, np.ndarray]:
    """The IGRF-14 field (1900.0–2030.0), as :func:`wmm` returns it."""
    return wmm(lat_deg, lon_deg, alt_m, year, model="igrf14")


def geoid(lat_deg: Any, lon_deg: Any, interpolation: str = "spline") -> np.ndarray:
    """EGM96 geoid undulation N (m above the WGS84 ellipsoid; mean-sea-level height
    H = h − N). ``interpolation``: "spline" (NGA's 4×4 spline) or "bilinear"."""
    shape, flat = _flat(lat_deg, lon_deg)
    return np.reshape(_sextant.geoid(*flat, interpolation=interpolation), shape)


# ----------------------------------------------------------------------------------------
# Attitude conversions: rows of (..., 3) Euler angles, (..., 4) quaternions, (..., 3, 3) DCMs.


def attitude(kind: str, values: Any) -> dict[str, np.ndarray]:
    """Every representation of each attitude in ``values``: ``kind`` is "ypr_deg" (..., 3:
    3-2-1 yaw, pitch, roll in degrees), "quat" (..., 4: q_nb w, x, y, z), "quat_last"
    (..., 4: x, y, z, w) or "dcm" (..., 3, 3: C_BN, NED → body). Returns ``ypr_deg``,
    ``quat`` (w ≥ 0), ``dcm`` (..., 3, 3), ``principal_axis``, ``principal_angle_deg`` and
    ``gimbal_lock``."""
    a = np.asarray(values, dtype=np.float64)
    width = {"ypr_deg": 3, "quat": 4, "quat_last": 4, "dcm": 9}.get(kind)
    if width is None:
        raise SextantError(f'kind "{kind}": expected "ypr_deg", "quat", "quat_last" or "dcm"')
    lead = a.shape[:-2] if kind == "dcm" else a.shape[:-1]
    out = _sextant.convert_attitude(kind, a.reshape(-1, width))
    shapes = {"ypr_deg": (3,), "quat": (4,), "dcm": (3, 3), "principal_axis": (3,)}
    return {k: np.reshape(v, lead + shapes.get(k, ())) for k, v in out.items()}


def ypr2quat(ypr_deg: Any) -> np.ndarray:
    """3-2-1 Euler angles (yaw, pitch, roll; degrees) to quaternions q_nb (w, x, y, z)."""
    return attitude("ypr_deg", ypr_deg)["quat"]


def ypr2dcm(ypr_deg: Any) -> np.ndarray:
    """3-2-1 Euler angles (degrees) to DCMs C_BN (NED → body), shape (..., 3, 3)."""
    return attitude("ypr_deg", ypr_deg)["dcm"]


def quat2ypr(quat: Any) -> np.ndarray:
    """Quaternions q_nb (w, x, y, z) to 3-2-1 Euler angles (yaw, pitch, roll; degrees)."""
    return attitude("quat", quat)["ypr_deg"]


def quat2dcm(quat: Any) -> np.ndarray:
    """Quaternions q_nb (w, x, y, z) to DCMs C_BN, shape (..., 3, 3)."""
    return attitude("quat", quat)["dcm"]


def dcm2ypr(dcm: Any) -> np.ndarray:
    """DCMs C_BN (..., 3, 3) to 3-2-1 Euler angles (yaw, pitch, roll; degrees)."""
    return attitude("dcm", dcm)["ypr_deg"]


def dcm2quat(dcm: Any) -> np.ndarray:
    """DCMs C_BN (..., 3, 3) to quaternions q_nb (w, x, y, z), w ≥ 0."""
    return attitude("dcm", dcm)["quat"]


# ----------------------------------------------------------------------------------------
# GNSS/INS from paths or arrays.


class NavResult(dict):
    """The navigation solution as ``{column: array}`` (the columns of ``sextant ins``'s CSV,
    units in the names) with the run's summary in :attr:`report`."""

    report: dict

    def __init__(self, columns: Mapping[str, np.ndarray], report: dict):
        super().__init__(columns)
        self.report = report


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float, np.integer, np.floating)):
        return repr(float(v)) if isinstance(v, (float, np.floating)) else str(int(v))
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, (list, tuple, np.ndarray)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise SextantError(f"config value {v!r}: expected a number, string, bool or list")


def _toml(config: Mapping[str, Any], prefix: str = "") -> str:
    """A config dict as TOML: scalars and lists as keys, nested dicts as tables."""
    lines = [f"{k} = {_toml_value(v)}" for k, v in config.items() if not isinstance(v, Mapping)]
    for k, v in config.items():
        if isinstance(v, Mapping):
            name = f"{prefix}{k}"
            lines.append(f"\n[{name}]")
            lines.append(_toml(v, prefix=name + "."))
    return "\n".join(lines) + "\n"


def _write_csv(path: Path, columns: Mapping[str, Any]) -> None:
    names = list(columns.keys())
    data = np.column_stack([np.asarray(columns[n], dtype=np.float64) for n in names])
    np.savetxt(path, data, delimiter=",", header=",".join(names), comments="", fmt="%.17g")


def _is_path(x: Any) -> bool:
    return isinstance(x, (str, os.PathLike))


def ins(
    imu: Any,
    gnss: Any = None,
    *,
    profile: Optional[str] = None,
    config: Any = None,
    smooth: bool = True,
    truth: Any = None,
    source: Optional[str] = None,
    output: Optional[PathLike] = None,
    rate_hz: Optional[float] = None,
    allow_partial: bool = False,
    as_frame: bool = False,
) -> Any:
    """GNSS/INS (the error-state EKF and, with ``smooth``, the RTS smoother), self-aligned.

    ``imu``: a sensor CSV path, a gnss-ins-sim folder, a KF-GINS YAML, or a mapping (dict or
    DataFrame) of sensor-CSV columns (``t_s``, ``gyr_x_rad_s`` … ``acc_z_m_s2``, optional
    ``mag_*_ut``). ``gnss``: a GNSS CSV or RTKLIB ``.pos`` path, or a mapping of GNSS-CSV
    columns. ``profile``: car, pedestrian, uav, boat or static. ``config``: an INS TOML path
    or a dict of its keys. ``truth``: a truth CSV path or mapping (the report then has error
    tables), or "gnss-ins-sim" for a folder's own reference. ``source``: "files",
    "gnss-ins-sim" or "kf-gins" (default: from ``imu``).

    Returns a :class:`NavResult` (``{column: array}`` with ``.report``), or a pandas
    DataFrame with the report in ``.attrs["report"]`` when ``as_frame``.
    """
    with tempfile.TemporaryDirectory(prefix="sextant-") as tmp:
        tmp_path = Path(tmp)

        def as_file(x: Any, name: str) -> Optional[str]:
            if x is None or _is_path(x):
                return None if x is None else os.fspath(x)
            p = tmp_path / name
            _write_csv(p, x)
            return str(p)

        imu_path = as_file(imu, "imu.csv")
        if source is None:
            if Path(imu_path).is_dir():
                source = "gnss-ins-sim"
            elif imu_path.endswith((".yaml", ".yml")):
                source = "kf-gins"
            else:
                source = "files"
        config_path = None
        if isinstance(config, Mapping):
            config_path = tmp_path / "config.toml"
            config_path.write_text(_toml(config))
        elif config is not None:
            config_path = os.fspath(config)
        truth_path = truth if isinstance(truth, str) and truth == "gnss-ins-sim" else as_file(truth, "truth.csv")
        columns, report = _sextant.run_ins(
            imu_path,
            as_file(gnss, "gnss.csv"),
            source=source,
            profile=profile,
            config=None if config_path is None else os.fspath(config_path),
            smooth=smooth,
            truth=truth_path,
            output=None if output is None else os.fspath(output),
            rate_hz=rate_hz,
            allow_partial=allow_partial,
        )
    if as_frame:
        import pandas as pd

        frame = pd.DataFrame(columns)
        frame.attrs["report"] = report
        return frame
    return NavResult(columns, report)
