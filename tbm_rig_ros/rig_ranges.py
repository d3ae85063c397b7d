"""The rig's operating ranges and its installed fit: one place for the PLC's limits (`plc.limits`)
and the model's operating point (`model.parameters.OperatingPoint`, `model.thermal_curves`).

A leaf: it imports nothing, so both cores read it without reading each other."""

LOAD_MIN_N = 2000.0
LOAD_MAX_N = 8000.0
"""Measured-in-paper: the test loads, 2000-8000 N (Table 2, Figs 5, 10). 0 means unloaded."""
SPEED_MIN_RPM = 10.0
SPEED_MAX_RPM = 40.0
"""Measured-in-paper: the cutter speeds, 10-40 rpm (Table 2, Fig. 12). 0 means stopped."""
INTERFERENCE_MIN_UM = -50.0
INTERFERENCE_MAX_UM = 60.0
"""Assumed: the diametral fits a rig can be built with, from a 50 µm clearance fit to a 60 µm
interference; the paper's fits (0-35 µm, Figs 7, 13) lie well inside."""
INTERFERENCE_INSTALLED_UM = 30.0
"""Chosen: the fit installed when nothing says otherwise, the paper's optimum (Sec. 3.4: at 5000 N
"when the bearing interference is 30 μm, the bearing vibration is small")."""
AMBIENT_MIN_C = -20.0
AMBIENT_MAX_C = 60.0
"""Assumed: the ambient temperatures of the rig's hall the model accepts (an unheated hall in
winter to a hot summer, with margin); the rig's temperatures start there."""
