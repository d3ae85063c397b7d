"""Lumped transient thermal network of the cutter: C_k dT_k/dt = sum_j G_kj (T_j - T_k) + q_k.

Nodes: rollers, cone, cup, hub (the paper's "tool body" with the disc ring, where the rig's
temperature probe sits: ``ThermalParameters.probe_node``), shaft, body (the stationary seat),
cage (both cages with their grease fill), plus a fixed ambient. The system is linear with constant
heat input per step, so each step is integrated exactly with the matrix exponential (cached per
step length): stable for any step.

Heat path: rollers -> cone -> shaft -> body -> ambient and rollers -> cup -> hub -> ambient,
with a weak hub -> body bridge through the seal and grease; the cage hangs between the rollers
(pocket contacts) and the two rings (grease in the bearing cavity), so in steady state it sits
between the rollers and the rings (paper: roller > cage > cone > cup). Capacities come from masses
(bearing parts from the geometry, the rest estimated below); conductances are physical estimates,
chosen within their plausible ranges so the slowest time constant is about 8.5 minutes: from cold,
the rollers reached 95 % of their rise in 20.7-21.1 min and the body in about 24.7 min (paper:
rising until 20 min, steady by 24 min). The conductances were placed in their ranges by looking at
that result, so they are chosen-to-match Fig. 9 and the time to steady state is not a prediction.
(That was with the rock heat at the rollers; since it enters at the hub, a slower node, and with issue
26's disc and friction, the physical rollers need 22.9 / 24.8 / 25.7 min at 2 / 5 / 8 kN and the probe
26.3 / 25.3 / 25.0 min: tests/model/test_thermal_paper.py keeps the overshoot visible.)
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm, inv
from scipy.optimize import brentq

from .catalogue import BearingGeometry, Material
from .csm import RIG_CUTTER_RADIUS_M
from .errors import ModelInputError, require_in_range, require_positive
from .provenance import Kind, param

__all__ = ["LinearNetwork", "Node", "ThermalNetwork", "ThermalParameters", "bearing_part_masses_kg",
           "disc_ring_mass_kg"]

BEARINGS_PER_CUTTER = 2
_CACHE_LIMIT = 64


class Node(enum.IntEnum):
    """Index of each thermal node in temperature vectors."""

    ROLLERS = 0
    CONE = 1
    CUP = 2
    HUB = 3
    SHAFT = 4
    BODY = 5
    CAGE = 6


_FIG9 = ("chosen-to-match Fig. 9 / Sec. 3.2: set within its plausible range (see text) so that the slowest "
         "time constant gives the paper's rise until 20 min, steady by 24 min")


def _link(default: float, estimate: str) -> float:
    """A link conductance: a physical estimate, placed in its range by looking at Fig. 9."""
    return param(default, Kind.CHOSEN_TO_MATCH, f"{estimate}; {_FIG9}")


@dataclass(frozen=True)
class ThermalParameters:
    """Masses (kg) not given by the bearing geometry, link conductances (W/K) and the probe's node.

    * ``cage_and_grease_mass_kg`` 0.04: the cage node, two pressed-steel cages (~10 g each) plus the
      grease fill, steel-equivalent.
    * ``hub_bare_mass_kg`` 1.7: the hub alone (OD ~100 mm, 40 mm wide, bored for the 55 mm cups).
      The hub node also carries the disc ring (``disc_ring_mass_kg``): a steel annulus from the hub's
      OD (``disc_ring_bore_radius_m``, 50 mm) to the cutter radius (``RigParameters.cutter_radius_m``,
      one place for the disc's size), ``disc_ring_width_m`` (12 mm) wide: 1.28 kg for the 6.5-inch
      disc, 2.98 kg with the hub.
    * ``shaft_mass_kg`` 0.6: 30 mm shaft, ~110 mm long.
    * ``body_mass_kg`` 1.0: the part of the stationary seat that warms with the cutter (lumped).
    * ``roller_cone`` / ``roller_cup`` 3 W/K: 40 lubricated line contacts plus the grease around them.
    * ``roller_cage`` 2 W/K: 40 roller-pocket contacts through grease films (~2e-3 m2 at
      h ~ 1000 W/m2K).
    * ``cage_cone`` / ``cage_cup`` 0.3 W/K: cage to ring faces through the grease and air of the bearing
      cavity (~4e-3 m2 each at h ~ 75 W/m2K).
    * ``cone_shaft`` 25 W/K: press-fit interface, 3.2e-3 m2 at h ~ 8000 W/m2K.
    * ``cup_hub`` 25 W/K: press-fit cups in the hub, 4.5e-3 m2 at h ~ 5500 W/m2K.
    * ``hub_ambient`` 2.5 W/K: convection (h ~ 20 W/m2K on ~0.06 m2) plus conduction into the rock.
    * ``hub_body`` 0.3 W/K: seal and grease gap.
    * ``shaft_body`` 2 W/K: the shaft ends clamped in the seat (k A / L ~ 1 W/K each side).
    * ``body_ambient`` 3 W/K: bolted to the rig frame plus convection.

    The conductances are physical estimates, but each was placed within its range so that the
    network's time to steady state is the paper's (Fig. 9): they are chosen-to-match, and the time
    to steady state is NOT a prediction.

    ``probe_node``: the node the rig's temperature probe reads. The paper's probe is on the cutter
    "tool body" (刀体), the hub that carries the two cups ("the bearing outer ring transfers heat to
    the tool body", Sec. 4), so it is ``Node.HUB``; ``Node.BODY`` is the stationary seat.
    """

    cage_and_grease_mass_kg: float = param(0.04, Kind.ASSUMED, "two pressed-steel cages plus grease",
                                           plausible=(0.02, 0.08),
                                           why="two pressed-steel cages of a 32006 (~10 g each) plus 10-50 g of grease")
    hub_bare_mass_kg: float = param(1.7, Kind.ASSUMED, "hub alone, OD ~100 mm, 40 mm wide, bored for the 55 mm cups",
                                    plausible=(1.2, 2.5), why="hub OD 90-115 mm and 35-50 mm wide around the cups")
    disc_ring_bore_radius_m: float = param(0.05, Kind.ASSUMED, "the disc ring sits on the hub's OD (~100 mm)",
                                           plausible=(0.045, 0.06), why="the hub's OD, 90-120 mm")
    disc_ring_width_m: float = param(0.012, Kind.ASSUMED, "disc ring width of a small disc, estimated",
                                     plausible=(0.008, 0.02), why="8-20 mm rings of 6.5-10 inch discs")
    shaft_mass_kg: float = param(0.6, Kind.ASSUMED, "30 mm shaft, ~110 mm long", plausible=(0.4, 1.0),
                                 why="a 30 mm shaft 70-180 mm long")
    body_mass_kg: float = param(1.0, Kind.ASSUMED, "warming part of the seat, lumped", plausible=(0.5, 3.0),
                                why="the part of the seat that warms, lumped: 0.5-3 kg")
    roller_cone_w_per_k: float = _link(3.0, "40 lubricated line contacts plus grease")
    roller_cup_w_per_k: float = _link(3.0, "40 lubricated line contacts plus grease")
    cone_shaft_w_per_k: float = _link(25.0, "press-fit interface 3.2e-3 m2 at h ~ 8000 W/m2K")
    cup_hub_w_per_k: float = _link(25.0, "press-fit cups 4.5e-3 m2 at h ~ 5500 W/m2K")
    hub_ambient_w_per_k: float = _link(2.5, "convection h ~ 20 W/m2K on ~0.06 m2 plus the rock")
    hub_body_w_per_k: float = _link(0.3, "seal and grease gap")
    shaft_body_w_per_k: float = _link(2.0, "shaft ends clamped in the seat, k A / L ~ 1 W/K each side")
    body_ambient_w_per_k: float = _link(3.0, "bolted to the rig frame plus convection")
    roller_cage_w_per_k: float = _link(2.0, "40 pocket contacts, ~2e-3 m2 at h ~ 1000 W/m2K")
    cage_cone_w_per_k: float = _link(0.3, "cavity grease and air, ~4e-3 m2 at h ~ 75 W/m2K")
    cage_cup_w_per_k: float = _link(0.3, "cavity grease and air, ~4e-3 m2 at h ~ 75 W/m2K")
    probe_node: Node = param(Node.HUB, Kind.MEASURED_IN_PAPER,
                             "Sec. 4: the probe is on the tool body (刀体), the hub carrying the cups")

    def __post_init__(self) -> None:
        if not isinstance(self.probe_node, Node):
            raise ModelInputError(f"probe_node must be one of {[n.name for n in Node]}, got {self.probe_node!r}")
        require_in_range("cage_and_grease_mass_kg", self.cage_and_grease_mass_kg, 1e-4, 10.0)
        for name in ("hub_bare_mass_kg", "shaft_mass_kg", "body_mass_kg"):
            require_positive(name, getattr(self, name))
        require_in_range("disc_ring_bore_radius_m", self.disc_ring_bore_radius_m, 0.01, 0.3)
        require_in_range("disc_ring_width_m", self.disc_ring_width_m, 1e-3, 0.1)
        for name in (*_LINKS, *_AMBIENT_LINKS):
            require_in_range(name, getattr(self, name), 0.0, 1e4)
        if self.hub_ambient_w_per_k + self.body_ambient_w_per_k <= 0.0:
            raise ModelInputError(
                "hub_ambient_w_per_k + body_ambient_w_per_k must be in (0, 2e4], got 0 (no path to ambient)")
        for node in Node:
            names = [name for name, ends in _LINKS.items() if node in ends]
            if sum(getattr(self, name) for name in names) <= 0.0:
                raise ModelInputError(f"{' + '.join(names)} must be in (0, {len(names) * 1e4:g}], got 0 "
                                      f"(the {node.name.lower()} node would be isolated)")


_LINKS = {
    "roller_cone_w_per_k": (Node.ROLLERS, Node.CONE),
    "roller_cup_w_per_k": (Node.ROLLERS, Node.CUP),
    "cone_shaft_w_per_k": (Node.CONE, Node.SHAFT),
    "cup_hub_w_per_k": (Node.CUP, Node.HUB),
    "hub_body_w_per_k": (Node.HUB, Node.BODY),
    "shaft_body_w_per_k": (Node.SHAFT, Node.BODY),
    "roller_cage_w_per_k": (Node.ROLLERS, Node.CAGE),
    "cage_cone_w_per_k": (Node.CAGE, Node.CONE),
    "cage_cup_w_per_k": (Node.CAGE, Node.CUP),
}
_AMBIENT_LINKS = {"hub_ambient_w_per_k": Node.HUB, "body_ambient_w_per_k": Node.BODY}


def bearing_part_masses_kg(geometry: BearingGeometry, material: Material) -> tuple[float, float, float]:
    """Masses of rollers, cones and cups of BOTH bearings from the geometry (rings as plain tubes)."""
    rho = material.density_kg_per_m3
    big, small = geometry.roller_large_diameter_m, geometry.roller_small_diameter_m
    roller = math.pi * geometry.roller_length_m / 12.0 * (big * big + big * small + small * small)
    di, do = geometry.cone_raceway_diameter_m, geometry.cup_raceway_diameter_m
    cone = math.pi / 4.0 * (di * di - geometry.bore_m ** 2) * geometry.cone_width_m
    cup = math.pi / 4.0 * (geometry.outer_diameter_m ** 2 - do * do) * geometry.cup_width_m
    n = BEARINGS_PER_CUTTER
    return n * geometry.roller_count * roller * rho, n * cone * rho, n * cup * rho


class LinearNetwork:
    """Any linear lumped network C dT/dt = -G T + q + g_amb T_amb, stepped exactly.

    ``conductance_w_per_k`` is the full symmetric matrix G: the link Laplacian plus
    diag(``ambient_conductance_w_per_k``). Nodes are plain indices here; ``ThermalNetwork`` is the
    cutter's instance, indexed by ``Node``.
    """

    def __init__(self, capacity_j_per_k: np.ndarray, conductance_w_per_k: np.ndarray,
                 ambient_conductance_w_per_k: np.ndarray) -> None:
        capacity = np.array(capacity_j_per_k, dtype=float)
        conductance = np.array(conductance_w_per_k, dtype=float)
        ambient = np.array(ambient_conductance_w_per_k, dtype=float)
        n = capacity.size
        if capacity.ndim != 1 or n == 0 or not np.all(np.isfinite(capacity)) or np.any(capacity <= 0.0):
            raise ModelInputError(f"capacity_j_per_k must be a vector of values in (0, inf), "
                                  f"got {capacity_j_per_k!r}")
        if conductance.shape != (n, n) or not np.allclose(conductance, conductance.T, rtol=0, atol=1e-12):
            raise ModelInputError(f"conductance_w_per_k must be a symmetric {n}x{n} matrix, "
                                  f"got {conductance_w_per_k!r}")
        if ambient.shape != (n,) or np.any(ambient < 0.0):
            raise ModelInputError(f"ambient_conductance_w_per_k must be {n} values in [0, inf), "
                                  f"got {ambient_conductance_w_per_k!r}")
        if np.linalg.eigvalsh(conductance).min() <= 1e-12 * max(1.0, float(np.abs(conductance).max())):
            raise ModelInputError("conductance_w_per_k must be positive definite (every node needs a path "
                                  "to ambient)")
        self.capacity_j_per_k = capacity
        self.conductance_w_per_k = conductance
        self.ambient_conductance_w_per_k = ambient
        self._rate = -conductance / capacity[:, None]
        self._resistance = inv(conductance)
        scale = np.sqrt(capacity)
        self._modal_scale = scale
        self._modal_rates, self._modal_vectors = np.linalg.eigh(conductance / scale[:, None] / scale[None, :])
        self._propagators: dict[int, np.ndarray] = {}

    def propagator(self, dt_ns: int) -> np.ndarray:
        """Phi = expm(-C^-1 G dt): T(t + dt) - T_ss = Phi (T(t) - T_ss); cached per step length."""
        phi = self._propagators.get(dt_ns)
        if phi is None:
            phi = expm(self._rate * (dt_ns * 1e-9))
            if len(self._propagators) >= _CACHE_LIMIT:
                self._propagators.clear()
            self._propagators[dt_ns] = phi
        return phi

    def step(self, temperatures_c: np.ndarray, heat_w: np.ndarray, ambient_c: float,
             dt_ns: int) -> np.ndarray:
        """Exact temperatures after ``dt_ns`` with constant heat input and ambient."""
        steady = self.steady_state(heat_w, ambient_c)
        return steady + self.propagator(dt_ns) @ (temperatures_c - steady)

    def steady_state(self, heat_w: np.ndarray, ambient_c: float) -> np.ndarray:
        """Steady temperatures (deg C) for constant heat input and ambient."""
        return self._resistance @ (heat_w + self.ambient_conductance_w_per_k * ambient_c)

    def heat_to_ambient_w(self, temperatures_c: np.ndarray, ambient_c: float) -> float:
        """Heat flowing from the nodes to ambient (W)."""
        return float(np.dot(self.ambient_conductance_w_per_k, temperatures_c - ambient_c))

    def stored_heat_j(self, temperatures_c: np.ndarray, reference_c: np.ndarray | float) -> float:
        """Heat stored relative to ``reference_c``: sum C_k (T_k - T_ref,k) (J)."""
        return float(np.dot(self.capacity_j_per_k, np.asarray(temperatures_c) - reference_c))

    def time_constants_s(self) -> np.ndarray:
        """Time constants of the network's modes, slowest first."""
        return np.sort(1.0 / self._modal_rates)[::-1]

    def response_c(self, times_s: np.ndarray, heat_w: np.ndarray, ambient_c: float,
                   initial_c: np.ndarray) -> np.ndarray:
        """Exact temperatures at ``times_s`` (rows) from ``initial_c`` at t = 0, constant inputs.

        Modal form of the same solution the propagator steps: T(t) = T_ss + S V exp(-L t) V^T S^-1
        (T0 - T_ss) with S = diag(1 / sqrt(C)).
        """
        final = self.steady_state(heat_w, ambient_c)
        modes = self._modal_vectors.T @ (self._modal_scale * (np.asarray(initial_c, dtype=float) - final))
        decay = np.exp(-np.outer(np.asarray(times_s, dtype=float), self._modal_rates)) * modes
        return final + (decay @ self._modal_vectors.T) / self._modal_scale

    def rise_time_s(self, heat_w: np.ndarray, ambient_c: float, initial_c: np.ndarray,
                    node: int, fraction: float = 0.95) -> float:
        """Time for ``node`` to reach ``fraction`` of its rise from ``initial_c`` to steady state."""
        require_in_range("fraction", fraction, 1e-9, 0.999999)
        scale, rates, vectors = self._modal_scale, self._modal_rates, self._modal_vectors
        final = self.steady_state(heat_w, ambient_c)
        weights = vectors[node] * (vectors.T @ (scale * (initial_c - final))) / scale[node]
        total = final[node] - initial_c[node]
        if total == 0.0:
            return 0.0

        def progress(t_s: np.ndarray) -> np.ndarray:
            return 1.0 + (np.exp(-np.outer(t_s, rates)) @ weights) / total

        grid = np.linspace(0.0, 20.0 / rates.min(), 20001)
        k = int(np.flatnonzero(progress(grid) >= fraction)[0])
        return brentq(lambda t: progress(np.array([t]))[0] - fraction, grid[k - 1], grid[k], xtol=1e-6)


def disc_ring_mass_kg(params: ThermalParameters, material: Material, cutter_radius_m: float) -> float:
    """The disc ring: an annulus from ``disc_ring_bore_radius_m`` to the cutter radius, ``disc_ring_width_m`` wide."""
    inner = params.disc_ring_bore_radius_m
    if not cutter_radius_m > inner:
        raise ModelInputError(f"cutter_radius_m must be above ThermalParameters.disc_ring_bore_radius_m "
                              f"({inner:g} m), got {cutter_radius_m!r}")
    return material.density_kg_per_m3 * math.pi * (cutter_radius_m ** 2 - inner ** 2) * params.disc_ring_width_m


class ThermalNetwork(LinearNetwork):
    """The cutter's network (nodes ``Node``): capacities from masses, links from ``ThermalParameters``;
    the hub node carries the disc ring of ``cutter_radius_m`` (pass ``RigParameters.cutter_radius_m``)."""

    def __init__(self, geometry: BearingGeometry, material: Material, params: ThermalParameters,
                 cutter_radius_m: float = RIG_CUTTER_RADIUS_M) -> None:
        rollers, cone, cup = bearing_part_masses_kg(geometry, material)
        masses = np.zeros(len(Node))
        masses[[Node.ROLLERS, Node.CONE, Node.CUP, Node.CAGE]] = rollers, cone, cup, params.cage_and_grease_mass_kg
        hub = params.hub_bare_mass_kg + disc_ring_mass_kg(params, material, cutter_radius_m)
        masses[[Node.HUB, Node.SHAFT, Node.BODY]] = hub, params.shaft_mass_kg, params.body_mass_kg
        ambient = np.zeros(len(Node))
        for name, node in _AMBIENT_LINKS.items():
            ambient[node] += getattr(params, name)
        super().__init__(masses * material.specific_heat_j_per_kg_k, _laplacian(params) + np.diag(ambient), ambient)


def _laplacian(params: ThermalParameters) -> np.ndarray:
    lap = np.zeros((len(Node), len(Node)))
    for name, (a, b) in _LINKS.items():
        g = getattr(params, name)
        lap[a, a] += g
        lap[b, b] += g
        lap[a, b] -= g
        lap[b, a] -= g
    return lap
