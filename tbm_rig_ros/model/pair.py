"""The back-to-back tapered roller pair: 5-DOF quasi-static equilibrium, preload and stiffness.

Degrees of freedom of the hub (the two cups) relative to the shaft (the two cones), SI::

    q = (x, y, z, tilt_x, tilt_y)     x load direction, y rolling direction, z axial (m);
                                      tilt_x, tilt_y small rotations about the x and y axes (rad)

The generalised forces conjugate to q are (Fx, Fy, Fz, Mx, My) (virtual work, u = q_t + theta x r).

Bearings s = +1 (A) and s = -1 (B) sit at w_s = -s b on the axis (b = half the bearing spacing);
roller j of each at psi_j = psi_0 + 2 pi j / Z (both bearings share psi_0, as dynamics.system).
The hub displacement at bearing s is u_x = x + tilt_y w_s, u_y = y - tilt_x w_s, and the cup
raceway at roller j moves axially by u_z = z + R (tilt_x sin psi_j - tilt_y cos psi_j), R = dm / 2.
The roller's normal approach along the mean contact angle alpha::

    delta_sj = (u_x cos psi + u_y sin psi) cos(alpha) + s u_z sin(alpha) - g,   g = (c / 2) cos(alpha)

is linear in q: delta = G_sj . q - g with G_sj = (cos a cos psi, cos a sin psi, s sin a,
s e sin psi, -s e cos psi), e = b cos(alpha) + R sin(alpha) the moment arm of a contact normal
about the pair centre (back to back: the normals cross the axis outside the pair, at b + R tan a).
c is the diametral radial clearance of the pair (negative = preload). The roller law is
Q = K_n <delta>^(10/9) with K_n = K_r / cos(alpha)^(19/9), K_r the roller's radial constant of
``contact`` (cone and cup contacts in series, textbook Palmgren, NO stiffness factor): at z = 0 and
no tilt this is exactly ``contact.load_distribution``'s radial law. The restoring force of the
pair on the hub is F = sum Q G, its tangent stiffness K = sum k G G^T, k = dQ/d delta.

Preload: with c < 0 every roller is compressed by -g at q = 0; the pair's axial preload is
Z K_n (-g)^(10/9) sin(alpha) (each bearing pushes the other by that force). The assembly sets
the clearance (``assembled_clearance_m``: the catalogue clearance of the adjusted pair, less an
optional axial preload setting s_a, which closes the normal gap by s_a sin(alpha), i.e. the
diametral clearance by 2 s_a tan(alpha)); the press fit then expands the cone raceway by
Delta (Lame, ``press_fit``), which removes Delta of diametral clearance: an axial interference
of Delta / (2 tan alpha) per bearing. Induced axial force: a radially loaded bearing pushes
axially by sum Q sin(alpha) (the catalogue's 0.5 Fr / Y); in the pair the two bearings' induced
forces act on each other and cancel for a load at the pair centre (z = 0), not for an off-centre
load, where the Newton solve finds the axial shift.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy.optimize import brentq

from .catalogue import BearingGeometry
from .contact import LOAD_EXPONENT, ContactParameters, roller_radial_constant
from .errors import ModelInputError, require_in_range
from .provenance import Kind, param

__all__ = ["PairParameters", "PairState", "assembled_clearance_m", "catalogue_induced_axial_force_n",
           "normal_constant", "pair_preload_n", "solve_pair", "tilt_arm_m"]

DOF = 5
MAX_FORCE_N = 1e6
MAX_MOMENT_N_M = 1e4
_NEWTON_ITERATIONS = 60
_TOL_M = 1e-15
_UNSCALED = ContactParameters()
LOADED_FRACTION = 1e-12


@dataclass(frozen=True)
class PairParameters:
    """Parameters of the back-to-back pair beyond one bearing's catalogue geometry."""

    bearing_spacing_m: float = param(
        17e-3, Kind.ASSUMED,
        "centre distance of the two bearings; not published: the cones abut (spacing = cone width "
        "B = 17 mm of Table 1); sets only the tilt stiffness (the cutter load acts at the pair centre)",

        plausible=(0.017, 0.04), why='the cones abut (17 mm) up to a 23 mm spacer between them')
    assembly_axial_preload_m: float = param(
        0.0, Kind.CHOICE,
        "axial preload displacement set at assembly beyond the adjusted clearance (the paper's "
        "'fixed pretension', §2.2 item 3, is not quantified); 0: the pair is set to the adjusted "
        "clearance FitParameters.adjusted_clearance_m and the press fit alone makes the preload")

    def __post_init__(self) -> None:
        require_in_range("bearing_spacing_m", self.bearing_spacing_m, 0.0, 0.5)
        require_in_range("assembly_axial_preload_m", self.assembly_axial_preload_m, -200e-6, 200e-6)


def normal_constant(geometry: BearingGeometry) -> float:
    """K_n of one roller along the mean contact angle: K_r / cos(alpha_m)^(19/9), textbook Palmgren."""
    return roller_radial_constant(geometry, _UNSCALED) / math.cos(geometry.mean_contact_angle_rad) ** (
        1.0 + LOAD_EXPONENT)


def tilt_arm_m(geometry: BearingGeometry, pair: PairParameters) -> float:
    """e = b cos(alpha) + R sin(alpha): moment arm of a contact normal about the pair centre."""
    a = geometry.mean_contact_angle_rad
    return 0.5 * pair.bearing_spacing_m * math.cos(a) + 0.5 * geometry.pitch_diameter_m * math.sin(a)


def assembled_clearance_m(adjusted_clearance_m: float, geometry: BearingGeometry, pair: PairParameters) -> float:
    """Diametral clearance after the assembly setting: c0 - 2 s_a tan(alpha_m) (before the fit)."""
    return adjusted_clearance_m - 2.0 * pair.assembly_axial_preload_m * math.tan(geometry.mean_contact_angle_rad)


def pair_preload_n(geometry: BearingGeometry, clearance_m: float) -> float:
    """Axial preload of the pair at no external load: Z K_n <-(c/2) cos a>^(10/9) sin a (0 with clearance)."""
    a = geometry.mean_contact_angle_rad
    squeeze = max(-0.5 * clearance_m * math.cos(a), 0.0)
    return geometry.roller_count * normal_constant(geometry) * squeeze ** LOAD_EXPONENT * math.sin(a)


def catalogue_induced_axial_force_n(radial_load_n: float, y_factor: float) -> float:
    """The catalogue's induced axial force of a radially loaded tapered roller bearing: 0.5 Fr / Y."""
    return 0.5 * radial_load_n / y_factor


@dataclass(frozen=True, eq=False)
class PairState:
    """Quasi-static equilibrium of the pair (arrays read-only; bearing A is row 0, B row 1)."""

    displacement: np.ndarray
    """q = (x, y, z, tilt_x, tilt_y) in m and rad."""
    roller_angles_rad: np.ndarray
    normal_loads_n: np.ndarray
    """Roller normal loads Q (2 x Z), along the mean contact angle."""
    stiffness: np.ndarray
    """Tangent stiffness dF/dq of the pair (5 x 5; N/m, N, N m/rad)."""
    bearing_radial_n_per_m: np.ndarray
    """dFx/dx of each bearing alone (2,)."""
    axial_forces_n: np.ndarray
    """Induced axial force sum Q sin(alpha) of each bearing (2,); they balance Fz between them."""
    preload_n: float
    """Axial preload at no external load for the same clearance."""

    @property
    def loaded_rollers(self) -> np.ndarray:
        """Rollers per bearing carrying more than LOADED_FRACTION of the pair's largest roller load
        (a roller exactly at the load-zone edge carries round-off only, it is not counted)."""
        top = float(self.normal_loads_n.max())
        return np.count_nonzero(self.normal_loads_n > LOADED_FRACTION * top, axis=1) if top > 0.0 else np.zeros(2, int)

    def contact_loads_n(self, geometry: BearingGeometry) -> tuple[np.ndarray, np.ndarray]:
        """Cone and cup contact loads (2 x Z) with the radial component shared (contact.py's convention)."""
        radial = self.normal_loads_n * math.cos(geometry.mean_contact_angle_rad)
        return (radial / math.cos(geometry.cone_contact_angle_rad),
                radial / math.cos(geometry.cup_contact_angle_rad))


def _gradients(geometry: BearingGeometry, pair: PairParameters, cage_angle_rad: float) -> np.ndarray:
    """G (2 Z x 5): d delta / d q of every roller, bearing A first."""
    z = geometry.roller_count
    psi = cage_angle_rad + 2.0 * np.pi * np.arange(z) / z
    c, s = np.cos(psi), np.sin(psi)
    a, e = geometry.mean_contact_angle_rad, tilt_arm_m(geometry, pair)
    rows = []
    for sign in (1.0, -1.0):
        rows.append(np.column_stack([c * math.cos(a), s * math.cos(a), np.full(z, sign * math.sin(a)),
                                     sign * e * s, -sign * e * c]))
    return np.vstack(rows)


def _loads(kn: float, delta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    d = np.maximum(delta, 0.0)
    r9 = d ** (1.0 / 9.0)
    return kn * d * r9, LOAD_EXPONENT * kn * r9


def _radial_start(kn: float, grad: np.ndarray, gap: float, fx: float, fy: float) -> np.ndarray:
    """1-D solution along the radial load direction (z and tilts 0): a bracketed root."""
    q = np.zeros(DOF)
    load = math.hypot(fx, fy)
    if load == 0.0:
        return q
    ux, uy = fx / load, fy / load
    proj = grad[:, 0] * ux + grad[:, 1] * uy

    def residual(r: float) -> float:
        return float(np.dot(_loads(kn, r * proj - gap)[0], proj)) - load

    low = max(gap / float(proj.max()), 0.0)
    step = (load / kn) ** 0.9 + 1e-9
    high = low + step
    while residual(high) <= 0.0:
        high += step
        step *= 2.0
    r = low if residual(low) >= 0.0 else brentq(residual, low, high, xtol=1e-17, rtol=1e-14, maxiter=200)
    q[0], q[1] = r * ux, r * uy
    return q


def _newton(kn: float, grad: np.ndarray, gap: float, external: np.ndarray, q: np.ndarray) -> np.ndarray:
    scale = np.array([1.0, 1.0, 1.0, 1e-2, 1e-2])   # a tilt of 1e-2 rad ~ 1 m in the step norm
    for _ in range(_NEWTON_ITERATIONS):
        load, k = _loads(kn, grad @ q - gap)
        residual = grad.T @ load - external
        jac = (grad * k[:, None]).T @ grad
        step = np.linalg.lstsq(jac, residual, rcond=1e-12)[0]
        q = q - step
        if np.max(np.abs(step) * scale) < _TOL_M:
            return q
    load = _loads(kn, grad @ q - gap)[0]
    if np.max(np.abs(grad.T @ load - external)) > 1e-6 * (1.0 + np.max(np.abs(external))):
        raise ModelInputError(f"no pair equilibrium for the external load {external.tolist()} (Newton did not converge)")
    return q


def solve_pair(geometry: BearingGeometry, pair: PairParameters, clearance_m: float,
               external: tuple[float, float, float, float, float] = (0.0, 0.0, 0.0, 0.0, 0.0),
               cage_angle_rad: float = 0.0) -> PairState:
    """Equilibrium of the pair under (Fx, Fy, Fz, Mx, My) (N, N m) at the diametral clearance.

    Cached on all arguments; pass already-rounded values for cache hits. With clearance and no
    load the free play is not determined: the hub stays centred (q = 0).
    """
    require_in_range("clearance_m", clearance_m, -1e-3, 1e-3)
    require_in_range("cage_angle_rad", cage_angle_rad, -100.0, 100.0)
    values = tuple(float(v) for v in external)
    if len(values) != DOF:
        raise ModelInputError(f"external must be (Fx, Fy, Fz, Mx, My), got {external!r}")
    for name, value in zip(("Fx", "Fy", "Fz"), values[:3]):
        require_in_range(f"external {name}", value, -MAX_FORCE_N, MAX_FORCE_N)
    for name, value in zip(("Mx", "My"), values[3:]):
        require_in_range(f"external {name}", value, -MAX_MOMENT_N_M, MAX_MOMENT_N_M)
    return _solve_cached(geometry, pair, float(clearance_m), values, float(cage_angle_rad))


def read_only(values: np.ndarray) -> np.ndarray:
    """``values``, made read-only (the arrays of frozen result dataclasses)."""
    values.setflags(write=False)
    return values


@lru_cache(maxsize=4096)
def _solve_cached(geometry: BearingGeometry, pair: PairParameters, clearance_m: float,
                  external: tuple[float, ...], cage_angle_rad: float) -> PairState:
    a = geometry.mean_contact_angle_rad
    kn, gap = normal_constant(geometry), 0.5 * clearance_m * math.cos(a)
    grad = _gradients(geometry, pair, cage_angle_rad)
    ext = np.array(external)
    q = _radial_start(kn, grad, gap, ext[0], ext[1])
    if np.any(ext != 0.0) or gap < 0.0:
        q = _newton(kn, grad, gap, ext, q)
    load, k = _loads(kn, grad @ q - gap)
    z = geometry.roller_count
    stiffness = (grad * k[:, None]).T @ grad
    radial = np.array([np.dot(k[i * z:(i + 1) * z], grad[i * z:(i + 1) * z, 0] ** 2) for i in range(2)])
    loads = load.reshape(2, z)
    return PairState(
        displacement=read_only(q), roller_angles_rad=read_only(cage_angle_rad + 2.0 * np.pi * np.arange(z) / z),
        normal_loads_n=read_only(loads), stiffness=read_only(stiffness), bearing_radial_n_per_m=read_only(radial),
        axial_forces_n=read_only(loads.sum(axis=1) * math.sin(a)), preload_n=pair_preload_n(geometry, clearance_m))
