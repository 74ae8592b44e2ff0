"""Type stubs of the ``sextant`` package (units are in every name; see the docstrings)."""

import os
from typing import Any, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

PathLike = Union[str, os.PathLike]
ArrayLike = npt.ArrayLike
F64 = npt.NDArray[np.float64]

class SextantError(ValueError):
    """A run failed or was given bad input; the message names the file, line or key."""

class Ahrs:
    """AHRS: multiplicative error-state Kalman filter on the sensor → NED quaternion with
    gyro-bias states, shaped like ``vqf.VQF``.

    ``dt``: sample period, s. ``frame``: "ned" or "enu" for the output quaternion.
    ``use_mag``: False runs 6-axis. ``config``: an AHRS TOML (``sextant ahrs --config``).
    ``**params``: any ``sextant::fusion::ahrs::Params`` field by name, SI units in the name
    (``gyr_noise_rad_s_sqrt_hz``, ``acc_lp_tau_s``, ``declination_rad``, ``hard_iron_ut``,
    ``soft_iron`` …); see :attr:`params`.
    """

    def __init__(
        self,
        dt: float,
        *,
        frame: str = "ned",
        use_mag: bool = True,
        config: Optional[PathLike] = None,
        **params: Any,
    ) -> None: ...
    def update(
        self, gyr: ArrayLike, acc: Optional[ArrayLike] = None, mag: Optional[ArrayLike] = None
    ) -> None:
        """One sample: gyro (3, rad/s), accelerometer (3, m/s²), magnetometer (3, µT)."""
    def update_batch(
        self,
        gyr: ArrayLike,
        acc: ArrayLike,
        mag: Optional[ArrayLike] = None,
        *,
        euler: bool = True,
    ) -> dict[str, np.ndarray]:
        """(N, 3) arrays through the filter, continuing its state. Keys: ``quat`` (N, 4;
        w, x, y, z), ``ypr_deg`` (N, 3; 3-2-1 yaw, pitch, roll in NED, degrees; only with
        ``euler``), ``bias``
        and ``bias_sigma`` (N, 3; rad/s), and bool (N,) flags ``rest``, ``acc_rejected``,
        ``mag_disturbed``, ``skipped``, ``time_jump``."""
    def offline(
        self,
        gyr: ArrayLike,
        acc: ArrayLike,
        mag: Optional[ArrayLike] = None,
        *,
        euler: bool = True,
    ) -> dict[str, np.ndarray]:
        """The forward-backward smoother over (N, 3) arrays with this filter's parameters;
        the same keys as :meth:`update_batch`."""
    def reset(self) -> None:
        """Restarts the filter, parameters kept."""
    @property
    def dt(self) -> float: ...
    @property
    def quat(self) -> F64:
        """Current quaternion (w, x, y, z), sensor → NED (or ENU)."""
    @property
    def ypr_deg(self) -> F64:
        """Current 3-2-1 yaw, pitch, roll in NED, degrees."""
    @property
    def bias(self) -> F64:
        """Current gyro-bias estimate, rad/s."""
    @property
    def bias_sigma(self) -> F64:
        """1σ of the gyro bias, rad/s."""
    @property
    def status(self) -> dict[str, bool]:
        """Flags of the last update."""
    @property
    def params(self) -> dict[str, Any]:
        """Every parameter by name (SI units in the names)."""

class NavResult(dict):
    """``{column: array}`` of the navigation solution with the run summary in ``report``."""

    report: dict
    def __init__(self, columns: Mapping[str, np.ndarray], report: dict) -> None: ...

def allan(
    x: ArrayLike,
    rate: float,
    kind: str = "oadev",
    taus: Union[str, int, ArrayLike, None] = None,
    confidence: float = 0.683,
) -> dict[str, np.ndarray]:
    """Overlapping Allan ("oadev"), modified Allan ("mdev") or overlapping Hadamard ("ohdev")
    deviation of a rate record sampled at ``rate`` Hz. ``taus``: "octave", k points per
    decade (default 10), or τ values in s. Keys: ``tau_s``, ``dev``, ``dev_lo``, ``dev_hi``
    (input unit), ``n`` (summands), ``edf``."""

def identify_noise(
    x: ArrayLike, rate: float, taus: Union[str, int, ArrayLike, None] = None
) -> dict[str, Any]:
    """IEEE 952 noise terms from the overlapping Allan deviation: ``quantization``,
    ``white``, ``bias_instability``, ``rate_random_walk``, ``rate_ramp`` (SI; None where no
    run of the slope was found), and ``gyro_datasheet`` / ``accel_datasheet`` in datasheet
    units."""

def chi2_quantile(p: float, dof: float) -> float:
    """x with P(X ≤ x) = p for a χ² distribution of ``dof`` degrees of freedom."""

def calibrate_mag(
    mag: Union[PathLike, ArrayLike], *, two_d: bool = False, field_norm: Optional[float] = None
) -> dict[str, Any]:
    """Hard/soft-iron fit m_c = S (m − h) of (N, 3) samples or a sensor CSV: ``hard_iron``
    (input unit), ``soft_iron`` (3×3), quality metrics and ``toml``."""

def calibrate_imu(
    path: PathLike,
    *,
    misalignment: bool = True,
    g_sensitivity: bool = False,
    gravity_m_s2: Optional[float] = None,
) -> dict[str, Any]:
    """Multi-position tumble calibration (eq. 3.1) of a sensor CSV: accelerometer bias
    (m/s²), scale and misalignment, gyro bias (rad/s) and scale/misalignment, and ``toml``."""

def spp(
    obs: PathLike,
    nav: Sequence[PathLike],
    *,
    elevation_mask_deg: Optional[float] = None,
    constellations: Optional[str] = None,
    raim: Optional[bool] = None,
    smooth_window: Optional[int] = None,
) -> dict[str, Any]:
    """Single-point positioning of a RINEX observation file with broadcast navigation files:
    the columns of ``sextant spp``'s CSV per epoch (NaN without a fix), ``notes`` and
    ``failures``."""

def simulate(
    scenario: Optional[PathLike] = None,
    seed: Optional[int] = None,
    *,
    out_dir: Optional[PathLike] = None,
    motion_def: Optional[PathLike] = None,
    imu_grade: Optional[str] = None,
    imu_rate_hz: Optional[float] = None,
    gnss_rate_hz: Optional[float] = None,
) -> dict[str, dict[str, np.ndarray]]:
    """One seeded run of a scenario TOML: ``{"imu": {...}, "gnss": {...}, "truth": {...}}``
    (every CSV the simulator writes, as columns)."""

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
    """GNSS/INS from paths or column mappings; a :class:`NavResult` (or a pandas DataFrame
    with ``as_frame``)."""

def ins_budget(
    imu: str,
    times_s: Optional[Sequence[float]] = None,
    *,
    bias: str = "in-run",
    random_walk: str = "stochastic",
    turn_rate_deg_s: float = 0.0,
    accel_m_s2: float = 0.0,
    init_att_deg: float = 0.0,
    init_vel_m_s: float = 0.0,
    init_pos_m: float = 0.0,
) -> dict[str, Any]:
    """Free-inertial error budget (eq. 3.2–3.17) of a Table 3.2 grade or a datasheet TOML:
    per channel the RSS, the linear sum and each term (attitude °, velocity m/s, position m)."""

def heading_budget(
    *,
    baseline_m: Optional[float] = None,
    rel_pos_err_m: Optional[float] = None,
    baseline_err_m: float = 0.0,
    gyro_bias_deg_hr: Optional[float] = None,
    lat_deg: Optional[float] = None,
    arw_deg_per_sqrt_hr: Optional[float] = None,
    averaging_s: Optional[float] = None,
    tilt_err_deg: Optional[float] = None,
    inclination_deg: Optional[float] = None,
) -> dict[str, Optional[float]]:
    """1-σ heading error (degrees) of a GNSS compass (eq. 1.5), gyrocompassing and a tilted
    magnetic compass, for each method whose inputs are given."""

def budget_ins(
    imu: str,
    times_s: Optional[Sequence[float]] = None,
    *,
    bias: str = "in-run",
    random_walk: str = "stochastic",
    turn_rate_deg_s: float = 0.0,
    accel_m_s2: float = 0.0,
    init_att_deg: float = 0.0,
    init_vel_m_s: float = 0.0,
    init_pos_m: float = 0.0,
) -> dict[str, Any]:
    """The INS budget as ``sextant budget ins --json`` prints it (arguments of :func:`ins_budget`)."""

def budget_heading(
    *,
    baseline_m: Optional[float] = None,
    rel_pos_err_m: Optional[float] = None,
    baseline_err_m: float = 0.0,
    gyro_bias_deg_hr: Optional[float] = None,
    lat_deg: Optional[float] = None,
    arw_deg_per_sqrt_hr: Optional[float] = None,
    averaging_s: Optional[float] = None,
    tilt_err_deg: Optional[float] = None,
    inclination_deg: Optional[float] = None,
) -> dict[str, Any]:
    """The heading budget as ``sextant budget heading --json`` prints it; raises without any
    method's inputs."""

def budget_gnss(
    *,
    sbas: bool = False,
    dgnss: bool = False,
    dual_frequency: bool = False,
    pdop: Optional[float] = None,
    sky: Optional[Sequence[tuple[float, float]]] = None,
    lat_deg: Optional[float] = None,
    lon_deg: Optional[float] = None,
    alt_m: float = 0.0,
    time_s: float = 0.0,
    mask_deg: float = 5.0,
) -> dict[str, Any]:
    """The pseudorange budget (Table 3.3), DOP and position error as ``sextant budget gnss
    --json`` prints them; the sky is a given ``pdop``, (azimuth, elevation) pairs in degrees,
    or the nominal GPS constellation at ``lat_deg``, ``lon_deg``."""

def budget_serial(
    messages: str,
    *,
    baud: float = 115200.0,
    framing: str = "8N1",
    max_util_pct: float = 100.0,
    bandwidth_hz: Optional[float] = None,
) -> dict[str, Any]:
    """The UART link (Table 4.1) as ``sextant budget serial --json`` prints it; ``messages``
    is ``NAME@HZ,…``."""

def budget_rf(
    lna_gain_db: float,
    *,
    cables: Sequence[str] = (),
    connectors: Sequence[str] = (),
    splitter_outputs: int = 1,
    freq_mhz: float = 1575.42,
    min_net_gain_db: float = 0.0,
) -> dict[str, Any]:
    """The GNSS antenna chain (section 4.5.2) as ``sextant budget rf --json`` prints it."""

def read_csv(path: PathLike) -> dict[str, F64]:
    """Every column of a numeric CSV with a header, as float64 arrays."""

def lla2ecef(lat_deg: ArrayLike, lon_deg: ArrayLike, alt_m: ArrayLike) -> tuple[F64, F64, F64]:
    """WGS84 geodetic (degrees, m) → ECEF x, y, z (m)."""

def ecef2lla(x_m: ArrayLike, y_m: ArrayLike, z_m: ArrayLike) -> tuple[F64, F64, F64]:
    """ECEF (m) → WGS84 latitude, longitude (degrees), height (m)."""

def ned(
    lat_deg: ArrayLike,
    lon_deg: ArrayLike,
    alt_m: ArrayLike,
    lat0_deg: float,
    lon0_deg: float,
    alt0_m: float,
) -> tuple[F64, F64, F64]:
    """North, east, down (m) about a reference point."""

def wmm(
    lat_deg: ArrayLike,
    lon_deg: ArrayLike,
    alt_m: ArrayLike,
    year: ArrayLike,
    model: str = "wmm2025",
    extrapolate: bool = False,
) -> dict[str, F64]:
    """Magnetic field (nT) with declination and inclination (degrees)."""

def igrf(lat_deg: ArrayLike, lon_deg: ArrayLike, alt_m: ArrayLike, year: ArrayLike) -> dict[str, F64]:
    """IGRF-14 field, as :func:`wmm`."""

def geoid(lat_deg: ArrayLike, lon_deg: ArrayLike, interpolation: str = "spline") -> F64:
    """EGM96 undulation N, m."""

def attitude(kind: str, values: ArrayLike) -> dict[str, np.ndarray]:
    """Every attitude representation of each row (kind: ypr_deg, quat, quat_last, dcm)."""

def ypr2quat(ypr_deg: ArrayLike) -> F64: ...
def ypr2dcm(ypr_deg: ArrayLike) -> F64: ...
def quat2ypr(quat: ArrayLike) -> F64: ...
def quat2dcm(quat: ArrayLike) -> F64: ...
def dcm2ypr(dcm: ArrayLike) -> F64: ...
def dcm2quat(dcm: ArrayLike) -> F64: ...
