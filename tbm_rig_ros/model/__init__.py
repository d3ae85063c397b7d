"""Physical model of the TBM disc-cutter bearing test rig (two 32006X bearings, back to back).

Everything is SI inside (m, N, Pa, s, K, W, rad); units appear in names only at the edges
(``radial_load_n``, ``interference_um``, ``temperature_c``, ``time_ns``). Pure numpy/scipy: this
package never imports rclpy, mcap or matplotlib.

==================  ============================================================================
module              responsibility
==================  ============================================================================
``errors``          ``ModelInputError`` and the range checks that raise it
``catalogue``       ``BearingGeometry`` (``BEARING_32006X``) and ``Material`` (``BEARING_STEEL``)
``press_fit``       Lame press fits (cone on shaft, cup in hub): pressure, hoop stress, raceway change
``assembly``        ``Assembly``: the order of assembly (a named option); c0 from a measured endplay
``mounting``        the mounted clearance per assembly (rig and stiffness share it); c0 from a rolling torque
``assembly_comparison``  heat, stiffness and vibration under each order of assembly
``contact``         Palmgren line contact and the discrete radial load distribution / stiffness
``heat``            heat sources: bearing friction, rock rolling work, seal drag; node placement
``thermal``         lumped transient thermal network, exact matrix-exponential steps, steady state
``excitation``      dynamic force: rock chipping, crushing noise, varying compliance (VC)
``vibration``       structural modes, exact FOH discretisation, the rig structure's filter
``structure``       the rig's modal model (``RigStructure``), read from ``data/rig_structure.yaml``
``periodic``        the load path's geometric errors: ring runout, rock path, waviness, roller scatter
``csm``             the CSM rock forces and their slopes (the rock contact's stiffness)
``light_vibration`` the lighter vibration model (chipping and path errors on the structure, no roller law)
``parameters``      ``OperatingPoint``, ``RigParameters``: the bottom, imported by the rest
``rig_vibration``   ``RigVibration``: a step's vibration from its quasi-static state (light or dynamics model)
``rig``             ``RigModel.step`` and ``predict_steady``: the interface of the simulator node
``stiffness``       stiffness curves versus load and interference (the paper's Figs 5-7)
``thermal_curves``  steady and transient temperatures, thermal displacements (Figs 9-11)
``thermal_displacement``  thermal growth of shaft and cone and the fit change
``paper_profile``   the paper profile's fitted constants and their provenance (fitted by ``paper.profile_fit``)
``profiles``        ``Profile`` (physical / paper), ``profile_parameters`` and their provenance
``fingerprint``     what made a bag: the package version, the simulator's model hash
``fits``            ISO 286 limits and fits, ISO 492 bearing tolerances, required interference
==================  ============================================================================
"""

from .contact import ContactParameters
from .catalogue import BEARING_32006X, BEARING_STEEL, BearingGeometry, Material
from .contact import LoadDistribution, load_distribution
from .errors import ModelInputError
from .excitation import ExcitationParameters
from .press_fit import FitParameters, FitResult, ShaftFinish, lame_fit
from .heat import HeatParameters
from .parameters import OperatingPoint, RigParameters
from .rig import (BearingSnapshot, RigModel, StateBlock, SteadyPrediction, StepResult,
                  predict_steady)
from .rig_vibration import RigVibration
from .thermal import Node, ThermalNetwork, ThermalParameters
from .vibration import ModeFilter, StructuralMode
from .profiles import Profile, profile_parameters

__all__ = [
    "ContactParameters", "Profile", "profile_parameters", "BEARING_32006X", "BEARING_STEEL", "BearingGeometry", "BearingSnapshot", "ExcitationParameters",
    "FitParameters", "FitResult", "HeatParameters", "LoadDistribution", "Material", "ModeFilter",
    "ModelInputError", "Node", "OperatingPoint", "RigModel", "RigParameters", "RigVibration", "ShaftFinish",
    "StateBlock", "SteadyPrediction", "StepResult", "StructuralMode", "ThermalNetwork", "ThermalParameters",
    "lame_fit", "load_distribution", "predict_steady",
]
