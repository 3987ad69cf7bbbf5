"""spaceflight.vehicle layer: aerodynamic tables, heating, propulsion, vehicle data.

Modules
-------
aero
    :class:`~spaceflight.vehicle.aero.AeroTable`: coefficient tables over named axes with
    declared interpolation ("linear" / "smooth") and out-of-range mode ("clamp" / "error").
hermes
    The Hermes stand-in of the re-entry study (seed 001): vehicle constants
    (:data:`~spaceflight.vehicle.hermes.HERMES`) and
    :func:`~spaceflight.vehicle.hermes.hermes_aero_table`; the Shuttle-like tables and
    Betts' analytic Shuttle model.
heating
    Stagnation-point convective heat flux (seed power law, Sutton-Graves, Chapman) and
    the radiative-equilibrium wall temperature.
propulsion
    Rocket thrust with nozzle-exit pressure and throttle.
mass_properties
    Mass properties from components (owned by the attitude work).

Submodules are imported explicitly (``from spaceflight.vehicle.aero import AeroTable``);
nothing is built at import time.
"""
