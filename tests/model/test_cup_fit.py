"""The cup pressed into the hub (Lame), checked against the general thick-cylinder solution coded here."""

from __future__ import annotations

import pytest
from scipy.optimize import brentq

from tbm_rig_ros.model import FitParameters, ModelInputError
from tbm_rig_ros.model.catalogue import BEARING_32006X, BEARING_STEEL
from tbm_rig_ros.model.fits.iso492 import housing_fit
from tbm_rig_ros.model.press_fit import lame_cup_fit
from tbm_rig_ros.model.provenance import provenance_of

E, NU = 208e9, 0.3                       # bearing steel (textbook), hub and cup alike
D_O = 0.0425 + 0.5 * (6.24e-3 + 5.44e-3) * 0.97236992039767   # dm + Dwm cos(13.5 deg): the cup raceway
D, D_H = 0.055, 0.1


def _radial_displacement_m(r: float, a: float, b: float, p_in: float, p_out: float) -> float:
    """u(r) of a thick cylinder a <= r <= b under inner / outer pressure (plane stress, Timoshenko)."""
    k = (p_in * a * a - p_out * b * b) / (b * b - a * a)
    m = (p_in - p_out) * a * a * b * b / (b * b - a * a)
    sigma_r, sigma_t = k - m / (r * r), k + m / (r * r)
    return r * (sigma_t - NU * sigma_r) / E


def _hoop_stress_pa(r: float, a: float, b: float, p_out: float) -> float:
    return -p_out * b * b / (b * b - a * a) * (1.0 + a * a / (r * r))


def _reference(interference_m: float) -> tuple[float, float]:
    """(pressure, diametral contraction of the cup raceway) from the compatibility at r = D / 2."""
    def gap(p: float) -> float:
        hub = _radial_displacement_m(D / 2, D / 2, D_H / 2, p, 0.0)
        cup = _radial_displacement_m(D / 2, D_O / 2, D / 2, 0.0, p)
        return 2.0 * (hub - cup) - interference_m
    p = brentq(gap, 0.0, 1e9, xtol=1e-6)
    return p, -2.0 * _radial_displacement_m(D_O / 2, D_O / 2, D / 2, 0.0, p)


def test_the_cup_raceway_diameter_is_the_catalogue_geometrys() -> None:
    assert BEARING_32006X.cup_raceway_diameter_m == pytest.approx(D_O, rel=1e-12)


@pytest.mark.parametrize("interference_um", [5.0, 20.0, 39.0])
def test_pressure_and_contraction_match_the_general_thick_cylinder_solution(interference_um: float) -> None:
    fit = lame_cup_fit(interference_um * 1e-6, BEARING_32006X, BEARING_STEEL, BEARING_STEEL, D_H)
    pressure, contraction = _reference(interference_um * 1e-6)
    assert fit.pressure_pa == pytest.approx(pressure, rel=1e-9)
    assert fit.raceway_contraction_m == pytest.approx(contraction, rel=1e-9)
    assert fit.raceway_hoop_stress_pa == pytest.approx(_hoop_stress_pa(D_O / 2, D_O / 2, D / 2, pressure), rel=1e-9)
    assert fit.raceway_hoop_stress_pa < 0.0      # compressive


def test_a_hand_computed_fit() -> None:
    """20 um, Dh = 100 mm, Do = 48.18 mm (Do^2 = 2.3212e-3 m^2): hub bracket (1e-2 + 3.025e-3) /
    (1e-2 - 3.025e-3) + 0.3 = 2.1674; cup (3.025e-3 + 2.3212e-3) / (3.025e-3 - 2.3212e-3) - 0.3 = 7.2962;
    p = 20e-6 * 208e9 / (0.055 * 9.4636) = 7.992 MPa; contraction 2 p D^2 Do / (E (D^2 - Do^2)) = 15.91 um
    (the 3.4 mm cup wall takes 80 % of the fit)."""
    fit = lame_cup_fit(20e-6, BEARING_32006X, BEARING_STEEL, BEARING_STEEL, D_H)
    assert fit.pressure_pa == pytest.approx(7.992e6, rel=2e-3)
    assert fit.raceway_contraction_m == pytest.approx(15.91e-6, rel=2e-3)


def test_no_interference_no_pressure_and_a_clearance_fit_is_loose() -> None:
    for um in (0.0, -5.0):
        fit = lame_cup_fit(um * 1e-6, BEARING_32006X, BEARING_STEEL, BEARING_STEEL, D_H)
        assert (fit.pressure_pa, fit.raceway_contraction_m, fit.raceway_hoop_stress_pa) == (0.0, 0.0, -0.0)


def test_a_hub_no_bigger_than_the_cup_and_a_yielding_fit_are_refused() -> None:
    with pytest.raises(ModelInputError, match="hub_outer_diameter_m must be in"):
        lame_cup_fit(1e-5, BEARING_32006X, BEARING_STEEL, BEARING_STEEL, 0.055)
    with pytest.raises(ModelInputError, match="cup interference must be in .* below yield"):
        lame_cup_fit(2e-3, BEARING_32006X, BEARING_STEEL, BEARING_STEEL, D_H)


def test_the_plausible_cup_interference_is_an_n7_hub_bore_on_a_normal_cup() -> None:
    """ISO 286 N7 at 55 mm (-9 / -39 um) against the ISO 492 Normal cup (0 / -16 um): -7 to 39 um."""
    fit = housing_fit(55.0, "N7", "normal")
    assert (fit.min_interference_um, fit.max_interference_um) == (-7.0, 39.0)
    prov = provenance_of(FitParameters, "cup_interference_um")
    assert prov is not None and prov.plausible == (0.0, fit.max_interference_um)
