"""6-DoF flight of a variable-mass rigid body (launcher study, seed 004, eqs. 9-13).

:class:`RigidBody6DoF` is a :class:`~spaceflight.dynamics.base.ControlledDynamics` over
the state of seed eq. 13, in one of two forms:

``earth_fixed``
    ``x_E, y_E, z_E`` (centre of mass in E), ``q1 .. q4`` (scalar-last ``q_BE``),
    ``vx_E, vy_E, vz_E`` (Earth-relative velocity in E), ``omega_x .. z``
    (``omega_BI_B``, inertial rates in B) and ``mass``;
``inertial``
    ``x_I .. z_I``, ``q_BI``, ``vx_I .. vz_I`` (inertial velocity in I), the same rates and
    mass; I and E share their z axis, E at angle ``era0 + Omega t`` (``frames.earth``).

Controls (:data:`CONTROLS`): nozzle deflections ``tvc_pitch``, ``tvc_yaw`` [rad],
``throttle``, the reaction-control torque ``control_torque_x .. z`` [N m] (B) and the
roll-fin deflection ``fin_deflection`` [rad] (seed eq. 17's delta).

Forces and moments are sums of named terms (:data:`FORCE_TERMS`, :data:`MOMENT_TERMS`)
from :mod:`spaceflight.dynamics.rigid_body_terms`; the mass properties (centre of mass,
full inertia tensor and their rates with mass) come from a
:class:`~spaceflight.vehicle.variable_mass.Configuration`, or are constant parameters.

The translational equation is :math:`m\\dot{\\mathbf v}_{cm} = \\sum\\mathbf F`: the
Coriolis force of the internal flow and of the centre of mass moving in B
(:math:`2\\dot m\\,\\boldsymbol\\omega\\times\\boldsymbol\\ell`, Cornelisse et al. 1979,
Ch. 11) is neglected: for the seed's launcher (190 kg/s, 0.1 rad/s, 10 m) it is below
1e-3 of the thrust.

References
----------
.. [1] Stevens, B. L. & Lewis, F. L., *Aircraft Control and Simulation*, 2nd ed., Wiley,
   2003, Sec. 1.8 (flat- and round-Earth equations, ECEF form).
.. [2] Cornelisse, J. W., Schöyer, H. F. R. & Wakker, K. F., *Rocket Propulsion and
   Spaceflight Dynamics*, Pitman, 1979, Ch. 11 (variable-mass equations of motion).
.. [3] Launcher study (seed 004), eqs. 9-13.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal

import casadi as ca

from spaceflight.dynamics.attitude import QUATERNION, inertia_parameters, inertia_tensor
from spaceflight.dynamics.base import ControlledDynamics, Named
from spaceflight.dynamics.layout import Layout, Variable
from spaceflight.dynamics.point_mass_model import Atmosphere, Propulsion
from spaceflight.dynamics.rigid_body_eom import (
    inertial_to_earth,
    rigid_body_derivative,
)
from spaceflight.dynamics.rigid_body_terms import (
    AeroModel6,
    aero_angles,
    inertia_rate_moment,
    jet_damping_moment,
    moment_about_cm,
    thrust_direction,
    total_angle_of_attack,
)
from spaceflight.environment.earth_model import EarthModel
from spaceflight.frames.euler import dcm_to_euler_expression
from spaceflight.frames.quaternion import q_to_dcm
from spaceflight.vehicle.variable_mass import Configuration

__all__ = ["CONTROLS", "FORCE_TERMS", "MOMENT_TERMS", "PARAMETERS", "RigidBody6DoF", "state_layout"]

Formulation = Literal["earth_fixed", "inertial"]
_DEG = 180.0 / math.pi

CONTROLS = Layout(
    [
        Variable("tvc_pitch", "rad", math.radians(1.0), -math.pi / 2, math.pi / 2, 0.0),
        Variable("tvc_yaw", "rad", math.radians(1.0), -math.pi / 2, math.pi / 2, 0.0),
        Variable("throttle", "1", 1.0, 0.0, 1.0, 1.0),
        *(Variable(f"control_torque_{a}", "N*m", 1e3) for a in "xyz"),
        Variable("fin_deflection", "rad", math.radians(1.0), nominal=0.0),
    ]
)

#: named force terms (body axes before summation)
FORCE_TERMS = ("thrust", "aerodynamics")
#: named moment terms about the centre of mass (body axes)
MOMENT_TERMS = ("thrust", "aerodynamics", "control", "jet_damping", "inertia_rate")

PARAMETERS = Layout(
    [
        Variable("gravity_scale", "1", 0.1, 0.0, math.inf, 1.0),
        Variable("density_scale", "1", 0.1, 0.0, math.inf, 1.0),
        Variable("thrust_scale", "1", 0.1, 0.0, math.inf, 1.0),
        Variable("ignition_time", "s", 10.0, nominal=0.0),
        *(Variable(f"nozzle_{a}", "m", 1.0) for a in "xyz"),
        Variable("era0", "rad", 1.0, nominal=0.0),
        Variable("launch_latitude", "rad", 1.0, -math.pi / 2, math.pi / 2, 0.0),
        Variable("launch_longitude", "rad", 1.0, nominal=0.0),
        Variable("launch_azimuth", "rad", 1.0, nominal=0.0),
        Variable("quaternion_norm_gain", "1/s", 0.1, 0.0, 10.0, 0.1),
    ]
)

#: constant mass properties when no configuration is given: inertia and CM in B
CONSTANT_MASS_PARAMETERS = inertia_parameters() + Layout(
    Variable(f"cm_{a}", "m", 1.0) for a in "xyz"
)


def state_layout(formulation: Formulation) -> Layout:
    """The state of seed eq. 13 in the ``earth_fixed`` (E) or ``inertial`` (I) form."""
    frame = "E" if formulation == "earth_fixed" else "I"
    return (
        Layout(Variable(f"{a}_{frame}", "m", 1e5) for a in "xyz")
        + QUATERNION
        + Layout(Variable(f"v{a}_{frame}", "m/s", 1e3) for a in "xyz")
        + Layout(Variable(f"omega_{a}", "rad/s", 0.1) for a in "xyz")
        + Layout([Variable("mass", "kg", 1e4, 0.0, math.inf, 1.0)])
    )


def _vector(values: Named, template: str) -> Any:
    return ca.vertcat(*(values[template.format(a)] for a in "xyz"))


@dataclass(frozen=True, eq=False)
class RigidBody6DoF(ControlledDynamics):
    """A variable-mass rigid body flying over a selectable Earth (module docstring).

    Parameters
    ----------
    earth : EarthModel
        Shape, rotation and gravity (flat / round / round rotating / WGS-84).
    formulation : {"earth_fixed", "inertial"}
    mass_properties : Configuration, optional
        Centre of mass and inertia as functions of the mass; constant parameters
        (:data:`CONSTANT_MASS_PARAMETERS`) when omitted.
    propulsion : Propulsion, optional
        ``expressions(throttle, ambient_pressure, time=..., altitude=...)`` -> (thrust
        [N], mass flow [kg/s]) with time from ``ignition_time``; the thrust acts at the
        nozzle ``nozzle_x .. z`` along :func:`thrust_direction`, which is also the
        exhaust exit of the jet-damping term.
    atmosphere : Atmosphere, optional
        Co-rotating atmosphere; without one there is no air (vacuum).
    aerodynamics : AeroModel6, optional
        :class:`~spaceflight.dynamics.rigid_body_terms.AxisymmetricAero` or
        :class:`~spaceflight.dynamics.rigid_body_terms.BodyAxisAero` (needs an atmosphere).
    """

    earth: EarthModel
    formulation: Formulation = "earth_fixed"
    mass_properties: Configuration | None = None
    propulsion: Propulsion | None = None
    atmosphere: Atmosphere | None = None
    aerodynamics: AeroModel6 | None = None
    name: str = "rigid_body_6dof"

    def __post_init__(self) -> None:
        if self.formulation not in ("earth_fixed", "inertial"):
            raise ValueError(
                f"formulation must be 'earth_fixed' or 'inertial', got {self.formulation!r}"
            )
        if self.aerodynamics is not None and self.atmosphere is None:
            raise ValueError("aerodynamics need an atmosphere")
        if self.formulation == "inertial" and self.earth.shape == "flat":
            raise ValueError("the inertial form needs a round or WGS-84 Earth")

    @property
    def state(self) -> Layout:
        """:func:`state_layout` of the formulation."""
        return state_layout(self.formulation)

    @property
    def control(self) -> Layout:
        """:data:`CONTROLS`."""
        return CONTROLS

    @property
    def parameters(self) -> Layout:
        """:data:`PARAMETERS` (and the constant mass properties without a configuration)."""
        return PARAMETERS + (CONSTANT_MASS_PARAMETERS if self.mass_properties is None else Layout())

    # ------------------------------------------------------------------ signals
    def _mass_properties(self, mass: Any, p: Named) -> tuple[Any, Any, Any, Any]:
        if self.mass_properties is None:
            zero3 = ca.SX.zeros(3, 1)
            return _vector(p, "cm_{}"), inertia_tensor(p), zero3, ca.SX.zeros(3, 3)
        r_cm, inertia, dr, dj = self.mass_properties.function()(mass)
        return r_cm, inertia, dr, dj

    def signals(self, t: Any, x: Named, p: Named) -> Named:
        """Kinematics, flight conditions, mass properties and attitude angles.

        Keys include ``r_E``, ``v_E`` (Earth-relative, E), ``dcm_BE``, ``omega_BI_B``,
        ``latitude``, ``longitude``, ``altitude`` (geodetic on WGS-84), ``density``,
        ``pressure``, ``mach``, ``dynamic_pressure``, ``airspeed``, ``angle_of_attack``,
        ``sideslip``, ``r_cm_B``, ``inertia_B``, ``pitch``, ``yaw``, ``roll`` (the 2-3-1
        angles of B relative to the launch frame P, seed eq. 24) [rad], ``dcm_BP``,
        ``nozzle_B``, ``available_thrust`` (full throttle) [N] and, with aerodynamics,
        ``aero_<coefficient>`` and ``reference_area``.
        """
        frame = "E" if self.formulation == "earth_fixed" else "I"
        r = _vector(x, "{}_" + frame)
        v = _vector(x, "v{}_" + frame)
        q = ca.vertcat(x["q1"], x["q2"], x["q3"], x["q4"])
        dcm_BX = q_to_dcm(q) / ca.dot(q, q)
        omega = _vector(x, "omega_{}")
        if self.formulation == "earth_fixed":
            r_E, v_E, dcm_BE, dcm_EI = r, v, dcm_BX, None
        else:
            r_E, v_E, dcm_EI = inertial_to_earth(r, v, t, p["era0"], self.earth.omega)
            dcm_BE = dcm_BX @ dcm_EI.T
        latitude, longitude, altitude = self.earth.geodetic(r_E)
        s: Named = {"time": t, **x, "q": q, "dcm_BX": dcm_BX, "dcm_BE": dcm_BE, "dcm_EI": dcm_EI}
        s |= {"r": r, "v": v, "r_E": r_E, "v_E": v_E, "omega_BI_B": omega}
        s |= {"latitude": latitude, "longitude": longitude, "altitude": altitude}
        v_air_B = dcm_BE @ v_E  # co-rotating atmosphere, no wind
        airspeed, alpha, beta = aero_angles(v_air_B)
        total = total_angle_of_attack(v_air_B)
        if self.atmosphere is not None:
            air = self.atmosphere.expressions(altitude)
            density = air["density"] * p["density_scale"]
            pressure, sound = air["pressure"], air["speed_of_sound"]
            temperature = air["temperature"]
        else:  # no air: zero, as the vacuum atmosphere reports it
            density, pressure, sound, temperature = 0.0, 0.0, 1.0, 0.0
        s |= {"density": density, "pressure": pressure, "speed_of_sound": sound}
        s["temperature"] = temperature
        s |= {"airspeed": airspeed, "angle_of_attack": alpha, "sideslip": beta, "v_air_B": v_air_B}
        mach = airspeed / sound if self.atmosphere is not None else 0.0 * airspeed
        s |= {"total_angle_of_attack": total, "mach": mach}
        s["dynamic_pressure"] = 0.5 * density * airspeed * airspeed
        r_cm, inertia, dr_dm, dj_dm = self._mass_properties(x["mass"], p)
        s |= {
            "r_cm_B": r_cm,
            "inertia_B": inertia,
            "d_r_cm_d_mass": dr_dm,
            "d_inertia_d_mass": dj_dm,
        }
        dcm_PE = self.earth.dcm_PE(p["launch_latitude"], p["launch_longitude"], p["launch_azimuth"])
        dcm_BP = dcm_BE @ dcm_PE.T
        angles, margin = dcm_to_euler_expression(dcm_BP, "2-3-1")
        s |= {"dcm_BP": dcm_BP, "pitch": angles[0], "yaw": angles[1], "roll": angles[2]}
        s |= {"euler_231_margin": margin, "nozzle_B": _vector(p, "nozzle_{}")}
        if self.aerodynamics is not None:  # for gain schedules: coefficients and S_ref
            s |= {f"aero_{n}": v for n, v in self.aerodynamics.coefficients_at(s).items()}
            s["reference_area"] = self.aerodynamics.reference_area
        s["available_thrust"] = self._propulsion(s, {"throttle": 1.0}, p)[0]
        return s

    # ------------------------------------------------------------------ failures
    def failure_margins(self, signals: Named) -> list[tuple[str, str, Any]]:
        """Named conditions the flight must keep, each an expression positive while kept.

        ``(name, message, margin)`` triples, watched by the simulator as failure events
        (:func:`spaceflight.simulate.rigid_body_events.rigid_body_events`):

        ``propellant_exhausted``
            the burning stage's propellant mass :math:`m - m_{dry}` [kg] (with the
            configuration's mass properties), with a margin of 1e-6 of the loaded
            propellant: a motor that burns longer than its propellant lasts would
            otherwise drive the centre of mass and the inertia tensor through a negative
            propellant mass;
        ``mass_exhausted``
            the mass itself [kg] (constant mass properties);
        ``aero_table_limit``
            with an aerodynamic table declared ``out_of_range = "error"``, one margin per
            table edge (Mach, total angle of attack), as for the point mass.
        """
        s = signals
        out: list[tuple[str, str, Any]] = []
        config = self.mass_properties
        if config is not None and config.propellant is not None:
            loaded = config.propellant.full_mass
            out.append((
                "propellant_exhausted",
                f"the propellant of {config.name!r} ran out ({loaded:g} kg loaded) while "
                "the motor still burns: its burn time times mass flow exceeds the "
                "propellant mass",
                s["mass"] - config.dry_mass + 1e-6 * loaded,
            ))  # fmt: skip
        elif config is None:
            out.append(("mass_exhausted", "the mass reached zero", s["mass"]))
        aero = self.aerodynamics
        if aero is not None and aero.out_of_range == "error":
            for name, margin in zip(aero.limit_names(), aero.limit_expressions(s), strict=True):
                message = f"aerodynamic table extrapolation beyond its declared limit ({name})"
                # the edge itself is inside (Mach 0 on the pad): 1e-9 of slack
                out.append(("aero_table_limit", message, margin + 1e-9))
        return out

    # ------------------------------------------------------------------ derivative
    def _propulsion(self, s: Named, u: Named, p: Named) -> tuple[Any, Any]:
        if self.propulsion is None:
            return ca.SX(0), ca.SX(0)
        thrust, flow = self.propulsion.expressions(
            u["throttle"], s["pressure"], time=s["time"] - p["ignition_time"],
            altitude=s["altitude"],
        )  # fmt: skip
        return p["thrust_scale"] * thrust, p["thrust_scale"] * flow

    def terms(self, s: Named, u: Named, p: Named) -> tuple[Named, Named, Any, Named]:
        """Named forces and moments in B, the mass flow [kg/s] and the aero coefficients."""
        thrust, flow = self._propulsion(s, u, p)
        nozzle = s["nozzle_B"]
        r_cm, omega = s["r_cm_B"], s["omega_BI_B"]
        f_thrust = thrust * thrust_direction(u["tvc_pitch"], u["tvc_yaw"])
        forces: Named = {"thrust": f_thrust}
        moments: Named = {"thrust": moment_about_cm(nozzle, r_cm, f_thrust)}
        coefficients: Named = {}
        if self.aerodynamics is not None:
            flight = dict(s) | {"omega_B": omega, "fin_deflection": u["fin_deflection"]}
            f_aero, m_aero, coefficients = self.aerodynamics.forces_and_moments(flight, r_cm)
        else:
            f_aero, m_aero = ca.SX.zeros(3, 1), ca.SX.zeros(3, 1)
        forces["aerodynamics"], moments["aerodynamics"] = f_aero, m_aero
        moments["control"] = _vector(u, "control_torque_{}")
        moments["jet_damping"] = jet_damping_moment(flow, nozzle, r_cm, omega)
        moments["inertia_rate"] = inertia_rate_moment(-flow * s["d_inertia_d_mass"], omega)
        return forces, moments, flow, coefficients

    def derivative(self, signals: Named, u: Named, p: Named) -> tuple[Named, Named]:
        """Seed eqs. 9-12 (corrected) and the trajectory columns."""
        s = signals
        forces, moments, flow, coefficients = self.terms(s, u, p)
        force_B = sum((forces[k] for k in FORCE_TERMS), ca.SX.zeros(3, 1))
        moment_B = sum((moments[k] for k in MOMENT_TERMS), ca.SX.zeros(3, 1))
        xdot = rigid_body_derivative(self.earth, self.formulation, s, force_B, moment_B, flow, p)
        outputs = self._outputs(s, u, forces, flow, coefficients)
        return xdot, outputs

    def _outputs(self, s: Named, u: Named, forces: Named, flow: Any, c: Named) -> Named:
        frame = "E" if self.formulation == "earth_fixed" else "I"
        v_E = s["v_E"]
        up = self.earth.dcm_LE(s["r_E"])[2, :].T * -1.0
        v_up = ca.dot(v_E, up)
        out: Named = {
            "time_s": s["time"],
            "altitude_m": s["altitude"],
            "latitude_deg": s["latitude"] * _DEG,
            "longitude_deg": s["longitude"] * _DEG,
            "velocity_mps": ca.norm_2(v_E),
            "mach": s["mach"],
            "flight_path_angle_deg": ca.atan2(v_up, ca.norm_2(v_E - v_up * up)) * _DEG,
            "dynamic_pressure_Pa": s["dynamic_pressure"],
            "angle_of_attack_deg": s["angle_of_attack"] * _DEG,
            "sideslip_deg": s["sideslip"] * _DEG,
            "total_angle_of_attack_deg": s["total_angle_of_attack"] * _DEG,
            "mass_kg": s["mass"],
            "thrust_N": ca.norm_2(forces["thrust"]),
            "mass_flow_kg_s": flow,
            "density_kg_m3": s["density"],
            "temperature_K": s["temperature"],
            "pitch_deg": s["pitch"] * _DEG,
            "yaw_deg": s["yaw"] * _DEG,
            "roll_deg": s["roll"] * _DEG,
            "tvc_pitch_deg": u["tvc_pitch"] * _DEG,
            "tvc_yaw_deg": u["tvc_yaw"] * _DEG,
            "axial_force_N": -forces["aerodynamics"][0],
            "x_cm_m": s["r_cm_B"][0],
        }
        out |= {f"q{k}": s[f"q{k}"] for k in range(1, 5)}
        out |= {f"omega_{a}_radps": s[f"omega_{a}"] for a in "xyz"}
        out |= {f"control_torque_{a}_Nm": u[f"control_torque_{a}"] for a in "xyz"}
        out |= {f"{a}_{frame}_m": s[f"{a}_{frame}"] for a in "xyz"}
        return out | {(f"{n}_m" if n == "x_cp" else n): v for n, v in c.items()}
