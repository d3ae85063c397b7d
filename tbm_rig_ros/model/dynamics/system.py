"""The cutter bearing's dynamic model: the hub on two tapered roller bearings (6 states).

State vector (``STATE_SIZE`` = 6)::

    0 x   1 y   2 z   3 vx  4 vy  5 vz     hub (outer rings) relative to the fixed shaft (m, m/s)

x is the load direction (rock normal force), y the rolling direction, z axial.

Bearings (A, B back to back, sign s = +1, -1). Roller j, psi_j = psi_0 + 2 pi j / Z + theta_cage(t),
theta_cage = 2 pi f_cage t with the outer ring turning::

    delta_j = (x cos psi_j + y sin psi_j) cos(alpha) + s z sin(alpha) - (c / 2) cos(alpha) + g_j(t)
    g_j     = d_j + w(psi_j) cos(alpha)
    Q_j     = K_n <delta_j>^(10/9),    K_n = K_r / cos(alpha)^(19/9)

alpha is the mean contact angle, c the diametral clearance of the pair (negative = preload:
``stiffness.cold_clearance_m``, the assembled clearance less the press fit's raceway growth, see
``pair``), K_n = ``pair.normal_constant`` (textbook Palmgren; the paper profile's stiffness factor
does not enter the force law). g_j is the bearing's geometric error (``model.periodic``): d_j the
roller's diameter deviation (it turns with the cage), w the cones' waviness at the roller's angle
in space (both cones and both roller sets alike, so z stays 0 by symmetry unless disturbed). This
is ``pair.solve_pair``'s roller law restricted to x, y, z (no tilts: the cutter load acts at the
pair centre). The initial equilibrium and the tangent stiffness there (hence the damping and the
fast solver's follower) come from ``pair.solve_pair``.

Hub: m a = F_ext - F_bearing - C v, C = diag(2 zeta sqrt(k_ii m)) from the tangent stiffness at
the initial equilibrium. The force the hub passes on to the structure is F_t = F_bearing + C v
(``transmitted_force``); the structure (``dynamics.drive``) is driven one way by it (its modes,
tens of kg and more at 18-320 Hz against a 3 kg hub on a kHz contact mode, do not feed back).

The right-hand side ``rhs(t, state, params)`` is numba-compiled; ``params`` is one float array:
the header (indices ``P_*``), the Z roller base angles' cos and sin, the Z roller offsets d_j,
the waviness table (``periodic.WAVINESS_TABLE_SIZE`` values of w over one turn), then the external
force samples Fx[n], Fy[n] on the grid k / fs (linear between samples).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numba import njit

from ..contact import LOAD_EXPONENT
from ..csm import RockTangent, rock_tangent
from ..errors import ModelInputError, require_in_range
from ..excitation import cage_frequency_hz, roller_pass_frequency_hz
from ..pair import PairState, normal_constant, solve_pair
from ..parameters import OperatingPoint, RigParameters
from ..periodic import WAVINESS_TABLE_SIZE, roller_offsets_m, waviness_table_m
from ..provenance import Kind, param, param_factory, param_required
from ..stiffness import cold_clearance_m
from .rock import CutterForces, RockParameters, penetration_for_normal_force

__all__ = ["DynamicsConfig", "STATE_SIZE", "bearing_force", "model_params", "quasi_static_equilibrium",
           "new_carry", "pair_equilibrium", "rhs", "roller_loads_n", "tangent_stiffness", "transmitted_force"]

STATE_SIZE = 6
(P_MASS, P_CX, P_CY, P_CZ, P_KN, P_COS_A, P_SIN_A, P_CLEAR, P_Z, P_CAGE_W, P_CAGE_0, P_FS, P_NSAMP,
 P_ANGLES) = range(14)
HEADER = P_ANGLES
EXPONENT = LOAD_EXPONENT
N_WAVE = WAVINESS_TABLE_SIZE
TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class DynamicsConfig:
    """Operating point and rig of one dynamic simulation.

    ``clearance_m`` overrides the cold mounted clearance of the fit (stiffness.cold_clearance_m),
    e.g. a thermal operating clearance. ``bearing_damping_ratio`` zeta of c = 2 zeta sqrt(k m).
    ``include_rolling_force`` False drops the rolling (y) force (a pure radial load case).
    """

    radial_load_n: float = param_required(Kind.MEASURED_IN_PAPER, "operating point: the paper's 2-8 kN cutter loads")
    speed_rpm: float = param_required(Kind.MEASURED_IN_PAPER, "operating point: the paper's cutter speed")
    interference_um: float = param_required(Kind.MEASURED_IN_PAPER, "operating point: the paper's 25-35 um fits")
    rig: RigParameters = param_factory(RigParameters, Kind.ASSUMED, "the rig's parameters (each field carries its own)")
    rock: RockParameters | None = param(None, Kind.ASSUMED, "None: the rig's rock under its cutter radius")
    clearance_m: float | None = param(None, Kind.ASSUMED, "None: the cold mounted clearance of the pair")
    bearing_damping_ratio: float = param(
        0.02, Kind.ASSUMED, "rolling-bearing contact damping ratio, an estimate inside the 0.01-0.05 that "
        "texts give as typical (docs/physics.md §5); the bearing's linearised exponent is -zeta omega of its "
        "slowest mode, so this input sets it", plausible=(0.01, 0.05),
        why="0.01-0.05: the typical range of rolling-bearing contact damping (docs/physics.md §5)")
    include_rolling_force: bool = param(True, Kind.ASSUMED, "model switch: CSM rolling force included")
    include_chipping: bool = param(True, Kind.ASSUMED, "model switch: chipping fluctuation included")

    def __post_init__(self) -> None:
        OperatingPoint(radial_load_n=self.radial_load_n, speed_rpm=self.speed_rpm,
                       interference_um=self.interference_um)  # range checks
        if not isinstance(self.rig, RigParameters):
            raise ModelInputError(f"rig must be a RigParameters, got {type(self.rig).__name__}")
        if self.rock is not None and not isinstance(self.rock, RockParameters):
            raise ModelInputError(f"rock must be a RockParameters or None, got {type(self.rock).__name__}")
        if self.clearance_m is not None:
            require_in_range("clearance_m", self.clearance_m, -200e-6, 200e-6)
        require_in_range("bearing_damping_ratio", self.bearing_damping_ratio, 0.0, 0.5)

    @property
    def rock_parameters(self) -> RockParameters:
        """The rock; by default the rig's, under its cutter radius (``RigParameters.rock``)."""
        return self.rock if self.rock is not None else self.rig.rock

    @property
    def clearance(self) -> float:
        """Diametral clearance (m): the override, else the cold mounted clearance."""
        if self.clearance_m is not None:
            return float(self.clearance_m)
        return cold_clearance_m(self.rig, self.interference_um)

    @property
    def rotation_hz(self) -> float:
        return self.speed_rpm / 60.0

    @property
    def head_hz(self) -> float:
        """Head revolutions per second: the cutter rolls on a track of the mounting radius."""
        return self.rotation_hz * self.rig.cutter_radius_m / self.rig.mounting_radius_m

    @property
    def cage_hz(self) -> float:
        return cage_frequency_hz(self.rig.geometry, self.rotation_hz)

    @property
    def roller_pass_hz(self) -> float:
        return roller_pass_frequency_hz(self.rig.geometry, self.rotation_hz)

    @property
    def rolling_speed_m_per_s(self) -> float:
        return 2.0 * math.pi * self.rotation_hz * self.rig.cutter_radius_m

    @cached_property
    def cutter_forces(self) -> CutterForces:
        """The CSM forces at this load (a root solve: computed once per config, read every block)."""
        return penetration_for_normal_force(self.rock_parameters, self.radial_load_n)

    @cached_property
    def rock_tangent(self) -> RockTangent:
        """dFn/dp and dFroll/dFn of the CSM state at this load."""
        return rock_tangent(self.rock_parameters, self.radial_load_n)


@njit(cache=True)
def _offset(p, j, psi):
    """Geometric error g_j (m) of roller j at angle psi in space: diameter deviation + waviness."""
    nz = int(p[P_Z])
    u = (psi % TWO_PI) * (N_WAVE / TWO_PI)
    return p[P_ANGLES + 2 * nz + j] + _wave_at(p, nz, u) * p[P_COS_A]


@njit(cache=True)
def _wave_at(p, nz, u):
    """The waviness table at fractional index u in [0, N_WAVE) (linear between entries)."""
    k = int(u)
    w = u - k
    base = P_ANGLES + 3 * nz
    k0 = k % N_WAVE
    k1 = (k0 + 1) % N_WAVE
    return p[base + k0] + w * (p[base + k1] - p[base + k0])


@njit(cache=True)
def _roller_angle(p, j, ct, st):
    """cos, sin and angle in space of roller j at the cage angle whose cos, sin are ct, st."""
    nz = int(p[P_Z])
    c0, s0 = p[P_ANGLES + j], p[P_ANGLES + nz + j]
    cp = c0 * ct - s0 * st
    sp = s0 * ct + c0 * st
    return cp, sp


@njit(cache=True)
def bearing_force(t, x, y, z, p):
    """Force of both bearings on the hub (restoring, N) at hub displacement (x, y, z)."""
    kn, ca, sa, cl = p[P_KN], p[P_COS_A], p[P_SIN_A], p[P_CLEAR]
    nz = int(p[P_Z])
    theta = p[P_CAGE_0] + p[P_CAGE_W] * t
    ct, st = math.cos(theta), math.sin(theta)
    zs = z * sa
    fx = 0.0
    fy = 0.0
    fz = 0.0
    u0 = (theta % TWO_PI) * (N_WAVE / TWO_PI)
    du = N_WAVE / nz
    for j in range(nz):
        cp, sp = _roller_angle(p, j, ct, st)
        u = u0 + j * du
        u = u - N_WAVE if u >= N_WAVE else u
        g = p[P_ANGLES + 2 * nz + j] + _wave_at(p, nz, u) * ca
        radial = (x * cp + y * sp) * ca - cl + g
        da = radial + zs
        db = radial - zs
        qa = kn * da * da ** (1.0 / 9.0) if da > 0.0 else 0.0
        if zs == 0.0:   # the pair at its symmetric position (z stays 0 unless disturbed): one power
            qb = qa
        else:
            qb = kn * db * db ** (1.0 / 9.0) if db > 0.0 else 0.0
        qr = (qa + qb) * ca
        fx += qr * cp
        fy += qr * sp
        fz += (qa - qb) * sa
    return fx, fy, fz


@njit(cache=True)
def _force_base(p):
    return P_ANGLES + 3 * int(p[P_Z]) + N_WAVE


@njit(cache=True)
def external_force(t, p):
    """Fx, Fy (N) linear between the samples k / fs; held beyond the last."""
    n = int(p[P_NSAMP])
    base = _force_base(p)
    u = t * p[P_FS]
    k = int(math.floor(u))
    if k < 0:
        return p[base], p[base + n]
    if k >= n - 1:
        return p[base + n - 1], p[base + 2 * n - 1]
    w = u - k
    fx = p[base + k] + w * (p[base + k + 1] - p[base + k])
    fy = p[base + n + k] + w * (p[base + n + k + 1] - p[base + n + k])
    return fx, fy


@njit(cache=True)
def rhs(t, s, p):
    """d(state)/dt of the hub on its bearings."""
    fbx, fby, fbz = bearing_force(t, s[0], s[1], s[2], p)
    fex, fey = external_force(t, p)
    inv_m = 1.0 / p[P_MASS]
    out = np.empty(STATE_SIZE)
    out[0] = s[3]
    out[1] = s[4]
    out[2] = s[5]
    out[3] = (fex - fbx - p[P_CX] * s[3]) * inv_m
    out[4] = (fey - fby - p[P_CY] * s[4]) * inv_m
    out[5] = -(fbz + p[P_CZ] * s[5]) * inv_m
    return out


@njit(cache=True)
def transmitted_force(t, states, p):
    """Force the hub passes to the shaft, F_bearing + C v (N), x and y, at the recorded states."""
    n = t.size
    tx = np.empty(n)
    ty = np.empty(n)
    for i in range(n):
        s = states[i]
        fbx, fby, _ = bearing_force(t[i], s[0], s[1], s[2], p)
        tx[i] = fbx + p[P_CX] * s[3]
        ty[i] = fby + p[P_CY] * s[4]
    return tx, ty


@njit(cache=True)
def _offsets_at(p, theta, out):
    """g_j of every roller at the cage angle ``theta``, into ``out``."""
    for j in range(out.size):
        out[j] = _offset(p, j, theta + TWO_PI * j / out.size)


@njit(cache=True)
def quasi_static_equilibrium(t, fx, fy, x0, y0, p, tol_m, offsets):
    """(x, y, Kxx, Kxy, Kyy): the hub position with bearing force = (fx, fy) at z = 0, Newton from
    (x0, y0), and the tangent stiffness there (of the last iterate); NaN if it fails.
    A Newton step shorter than ``tol_m`` is the last: the roller law's quadratic convergence then
    leaves an error of about step^2 / (9 delta), below 1e-13 m for a 1 nm step at delta >= 1 um.
    ``offsets``: scratch array of Z values (the rollers' geometric errors at this instant)."""
    kn, ca, cl = p[P_KN], p[P_COS_A], p[P_CLEAR]
    nz = int(p[P_Z])
    theta = p[P_CAGE_0] + p[P_CAGE_W] * t
    ct, st = math.cos(theta), math.sin(theta)
    _offsets_at(p, theta, offsets)
    x, y = x0, y0
    for _ in range(60):
        rx, ry = -fx, -fy
        jxx = 0.0
        jxy = 0.0
        jyy = 0.0
        for j in range(nz):
            cp, sp = _roller_angle(p, j, ct, st)
            d = (x * cp + y * sp) * ca - cl + offsets[j]
            if d > 0.0:
                r9 = d ** (1.0 / 9.0)
                q = 2.0 * kn * d * r9 * ca
                k = 2.0 * EXPONENT * kn * r9 * ca * ca
                rx += q * cp
                ry += q * sp
                jxx += k * cp * cp
                jxy += k * cp * sp
                jyy += k * sp * sp
        det = jxx * jyy - jxy * jxy
        if det <= 1e-12 * (jxx + jyy) ** 2:  # no or one roller loaded (inside the clearance)
            step = _along_load(fx, fy, x, y, rx, ry, jxx, jxy, jyy, ct, st, p, offsets)
            if math.isnan(step):
                return math.nan, math.nan, 0.0, 0.0, 0.0
            norm = math.hypot(fx, fy)
            x += step * fx / norm
            y += step * fy / norm
            # one roller carries the load: a residual across it of ≤ 1e-4 of the load is accepted
            if abs(step) < tol_m and math.hypot(rx, ry) <= 1e-4 * norm + 1e-9:
                return x, y, jxx, jxy, jyy
            continue
        dx = (jyy * rx - jxy * ry) / det
        dy = (jxx * ry - jxy * rx) / det
        x -= dx
        y -= dy
        if abs(dx) + abs(dy) < tol_m:
            return x, y, jxx, jxy, jyy
    return math.nan, math.nan, 0.0, 0.0, 0.0


@njit(cache=True)
def _along_load(fx, fy, x, y, rx, ry, jxx, jxy, jyy, ct, st, p, offsets):
    """Step along the load direction u when fewer than two rollers carry load: a 1-D Newton
    step with the stiffness along u if one roller is loaded, else the move that closes the gap
    of the roller best aligned with u. NaN if the load is zero or no roller faces it."""
    norm = math.hypot(fx, fy)
    if norm == 0.0:
        return math.nan
    ux, uy = fx / norm, fy / norm
    ku = jxx * ux * ux + 2.0 * jxy * ux * uy + jyy * uy * uy
    if ku > 0.0:
        return -(rx * ux + ry * uy) / ku
    nz = int(p[P_Z])
    ca, cl = p[P_COS_A], p[P_CLEAR]
    best, gap = 0.0, 0.0
    for j in range(nz):
        cp, sp = _roller_angle(p, j, ct, st)
        c = cp * ux + sp * uy
        if c > best:
            best, gap = c, cl - offsets[j] - (x * cp + y * sp) * ca
    if best <= 0.0:
        return math.nan
    return max(gap, 0.0) / (best * ca) * (1.0 + 1e-9) + 1e-12


QUASI_STATIC_STRIDE = 4
"""The track solves the roller law at the samples whose global index k is a multiple of 4 (and at
the first two samples of a run). A sample k between two solves takes the last solved sample a's
position plus its tangent compliance times the force change, plus the part of the motion the force
does not explain (the cage turning over waviness, scatter and varying compliance), extrapolated
linearly from the last two solves. Only past samples enter, so blocks of any size give the same
track. The neglected terms are second order in the force change over 3 samples (the crushing
noise) and in the cage's motion: at 5 kN, 20 rpm the track is within 4e-11 m of a solve at every
sample (median 2e-12 m; tests/model/dynamics), against hub displacements of ~5 um."""
CARRY_SIZE = 11
(C_VALID, C_XA, C_YA, C_FXA, C_FYA, C_KXX, C_KXY, C_KYY, C_DX, C_DY, C_KA) = range(CARRY_SIZE)


def new_carry() -> np.ndarray:
    """The track's state between blocks: nothing solved yet."""
    return np.zeros(CARRY_SIZE)


@njit(cache=True)
def _from_last_solve(c, k, fx, fy):
    """Position at global sample k from the last solve (see QUASI_STATIC_STRIDE)."""
    dfx, dfy = fx - c[C_FXA], fy - c[C_FYA]
    det = c[C_KXX] * c[C_KYY] - c[C_KXY] * c[C_KXY]
    w = (k - c[C_KA]) / QUASI_STATIC_STRIDE
    x = c[C_XA] + w * c[C_DX]
    y = c[C_YA] + w * c[C_DY]
    if det > 0.0:
        x += (c[C_KYY] * dfx - c[C_KXY] * dfy) / det
        y += (c[C_KXX] * dfy - c[C_KXY] * dfx) / det
    return x, y


@njit(cache=True)
def _store_solve(c, k, x, y, fx, fy, kxx, kxy, kyy):
    """Record a solve at global sample k: the new drift per stride is the motion since the last
    solve that its tangent does not explain."""
    if c[C_VALID] > 0.0 and k > c[C_KA]:
        px, py = _from_last_solve(c, k, fx, fy)
        span = QUASI_STATIC_STRIDE / (k - c[C_KA])
        c[C_DX] += (x - px) * span
        c[C_DY] += (y - py) * span
    else:
        c[C_DX] = 0.0
        c[C_DY] = 0.0
    c[C_VALID] = min(c[C_VALID] + 1.0, 2.0)   # solves so far (2: the drift is known)
    c[C_KA], c[C_XA], c[C_YA], c[C_FXA], c[C_FYA] = k, x, y, fx, fy
    c[C_KXX], c[C_KXY], c[C_KYY] = kxx, kxy, kyy


@njit(cache=True)
def quasi_static_track(t, fx, fy, x0, y0, p, tol_m, first_sample, carry):
    """Quasi-static (x, y) at every sample of a block starting at global sample ``first_sample``:
    the roller law solved at every QUASI_STATIC_STRIDE-th sample (Newton, warm-started from the
    extrapolation), the others from the last solve. ``carry`` (``new_carry()``) holds the state
    between blocks; (x0, y0) is the warm start when nothing was solved yet. NaN from a failure on
    (the carry is then reset)."""
    n = t.size
    xs = np.full(n, math.nan)
    ys = np.full(n, math.nan)
    offsets = np.empty(int(p[P_Z]))
    for i in range(n):
        k = first_sample + i
        if carry[C_VALID] > 1.0 and k % QUASI_STATIC_STRIDE != 0:
            xs[i], ys[i] = _from_last_solve(carry, k, fx[i], fy[i])
            continue
        x, y = (x0, y0) if carry[C_VALID] == 0.0 else _from_last_solve(carry, k, fx[i], fy[i])
        x, y, kxx, kxy, kyy = quasi_static_equilibrium(t[i], fx[i], fy[i], x, y, p, tol_m, offsets)
        if math.isnan(x):
            carry[:] = 0.0
            break
        _store_solve(carry, k, x, y, fx[i], fy[i], kxx, kxy, kyy)
        xs[i], ys[i] = x, y
    return xs, ys


def tangent_stiffness(p: np.ndarray, t: float, x: float, y: float, z: float = 0.0) -> np.ndarray:
    """3x3 tangent stiffness dF_bearing/d(x, y, z) (N/m) by central differences."""
    h = 1e-10
    k = np.zeros((3, 3))
    base = np.array([x, y, z])
    for i in range(3):
        step = np.zeros(3)
        step[i] = h
        k[:, i] = (_force_at(p, t, base + step) - _force_at(p, t, base - step)) / (2.0 * h)
    return k


def _force_at(p: np.ndarray, t: float, s: np.ndarray) -> np.ndarray:
    """``bearing_force`` at the hub displacement ``s`` = (x, y, z), as an array."""
    return np.array(bearing_force(t, s[0], s[1], s[2], p))


def roller_loads_n(p: np.ndarray, t: float, x: float, y: float, z: float = 0.0) -> np.ndarray:
    """Normal roller loads Q_j (N) of bearings A and B (shape 2 x Z) at a hub displacement."""
    nz = int(p[P_Z])
    theta = p[P_CAGE_0] + p[P_CAGE_W] * t
    psi = np.arctan2(p[P_ANGLES + nz:P_ANGLES + 2 * nz], p[P_ANGLES:P_ANGLES + nz]) + theta
    offsets = np.array([_offset(p, j, float(a)) for j, a in enumerate(psi)])
    radial = (x * np.cos(psi) + y * np.sin(psi)) * p[P_COS_A] - p[P_CLEAR] + offsets
    delta = np.array([radial + z * p[P_SIN_A], radial - z * p[P_SIN_A]])
    return p[P_KN] * np.maximum(delta, 0.0) ** EXPONENT


def model_params(config: DynamicsConfig, fx_n: np.ndarray, fy_n: np.ndarray, sample_rate_hz: float,
                 bearing_errors: bool = True) -> tuple[np.ndarray, tuple[float, float]]:
    """Parameter array and the initial quasi-static (x, y); damping from the tangent stiffness there.
    ``bearing_errors`` False: no waviness and no roller scatter (the nominal bearing)."""
    rig, g = config.rig, config.rig.geometry
    alpha = g.mean_contact_angle_rad
    z = g.roller_count
    base = 2.0 * np.pi * np.arange(z) / z
    p = np.zeros(HEADER + 3 * z + N_WAVE + 2 * fx_n.size)
    p[P_MASS] = rig.excitation.hub_mass_kg
    if p[P_MASS] <= 0.0:
        raise ModelInputError(f"rig.excitation.hub_mass_kg must be > 0 for the dynamic model, got {p[P_MASS]!r}")
    p[P_KN] = normal_constant(g)
    p[P_COS_A], p[P_SIN_A] = math.cos(alpha), math.sin(alpha)
    p[P_CLEAR] = 0.5 * config.clearance * math.cos(alpha)
    p[P_Z] = z
    p[P_CAGE_W] = 2.0 * math.pi * config.cage_hz
    p[P_FS], p[P_NSAMP] = sample_rate_hz, fx_n.size
    p[P_ANGLES:P_ANGLES + z] = np.cos(base)
    p[P_ANGLES + z:P_ANGLES + 2 * z] = np.sin(base)
    if bearing_errors:
        p[P_ANGLES + 2 * z:P_ANGLES + 3 * z] = roller_offsets_m(rig.periodic, z)
        p[P_ANGLES + 3 * z:P_ANGLES + 3 * z + N_WAVE] = waviness_table_m(rig.periodic, z)
    forces = P_ANGLES + 3 * z + N_WAVE
    p[forces:forces + fx_n.size] = fx_n
    p[forces + fx_n.size:] = fy_n
    state = pair_equilibrium(config, float(fx_n[0]), float(fy_n[0]))
    xy = (float(state.displacement[0]), float(state.displacement[1]))
    k = state.stiffness
    zeta, m = config.bearing_damping_ratio, p[P_MASS]
    p[P_CX], p[P_CY], p[P_CZ] = (2.0 * zeta * math.sqrt(max(k[i, i], 0.0) * m) for i in range(3))
    if bearing_errors:   # the pair's equilibrium is the nominal bearing's: move it onto this one's
        x, y, _, _, _ = quasi_static_equilibrium(0.0, float(fx_n[0]), float(fy_n[0]), xy[0], xy[1], p, 1e-15,
                                                 np.empty(z))
        xy = (x, y) if math.isfinite(x) else xy
    return p, xy


def pair_equilibrium(config: DynamicsConfig, fx: float, fy: float) -> PairState:
    """The 5-DOF pair's quasi-static equilibrium at t = 0 (cage angle 0) under (fx, fy) at the pair centre."""
    return solve_pair(config.rig.geometry, config.rig.pair, config.clearance, (fx, fy, 0.0, 0.0, 0.0), 0.0)
