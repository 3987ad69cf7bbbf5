"""Rotations, quaternions, Euler sequences, DCMs and reference frames.

Conventions used everywhere in ``spaceflight`` (write new code to them)
=====================================================================

Frames (one capital letter each)
    ``I``  inertial, Earth-centred (x towards the reference meridian at the epoch,
           z along the rotation axis); for three-body work the barycentric inertial frame.
    ``E``  Earth-fixed, Earth-centred (rotates with the Earth about z at ``omega_E``).
    ``L``  local horizontal, north-east-down (NED) unless the name says ``enu``.
    ``B``  body.
    ``A``  air-path (aerodynamic, "trajectory") frame: x along the air-relative velocity.
    ``R``  rotating frame of the circular restricted three-body problem (``rlp``).

Variable names
    ``r_I``          position expressed in frame I, [m]
    ``v_E``          velocity relative to frame E (Earth-relative), expressed in E, [m/s]
    ``v_E_L``        Earth-relative velocity expressed in L (when the two differ)
    ``dcm_BI``       direction-cosine matrix taking a vector's I components to its
                     B components: ``x_B = dcm_BI @ x_I`` (a passive rotation)
    ``q_BI``         the quaternion of ``dcm_BI``
    ``omega_BI_B``   angular velocity of B relative to I, expressed in B, [rad/s]

Quaternions are **scalar-last**: ``q = [q1, q2, q3, q4]`` with ``q4 = cos(theta/2)``
and ``[q1, q2, q3] = e sin(theta/2)`` (Wertz 1978, as in the ISEE-3 study's
eqs. 14-17). They are converted at the edges only (for example to Basilisk's MRPs or
to scalar-first formats).

Angles are radians and lengths metres inside the package; degrees and kilometres live
only in case files and output column names.
"""

from spaceflight.frames.dcm import check_dcm, rot1, rot2, rot3
from spaceflight.frames.earth import (
    OMEGA_EARTH_WGS84,
    dcm_EI,
    dcm_LE,
    dcm_LE_enu,
    earth_fixed_to_inertial,
    earth_rotation_angle,
    inertial_to_earth_fixed,
)
from spaceflight.frames.euler import (
    EULER_SEQUENCES,
    EulerSingularityError,
    dcm_to_euler,
    euler_angle_rates,
    euler_rates_matrix,
    euler_rates_matrix_inverse,
    euler_to_dcm,
)
from spaceflight.frames.quaternion import (
    check_unit_quaternion,
    dcm_to_q,
    q_conjugate,
    q_dot,
    q_from_axis_angle,
    q_kinematics_matrix,
    q_multiply,
    q_normalize,
    q_rotate_vector,
    q_to_axis_angle,
    q_to_dcm,
)
from spaceflight.frames.states import CartesianState, OrbitalElements, SphericalState

__all__ = [
    "EULER_SEQUENCES",
    "OMEGA_EARTH_WGS84",
    "CartesianState",
    "EulerSingularityError",
    "OrbitalElements",
    "SphericalState",
    "check_dcm",
    "check_unit_quaternion",
    "dcm_EI",
    "dcm_LE",
    "dcm_LE_enu",
    "dcm_to_euler",
    "dcm_to_q",
    "earth_fixed_to_inertial",
    "earth_rotation_angle",
    "euler_angle_rates",
    "euler_rates_matrix",
    "euler_rates_matrix_inverse",
    "euler_to_dcm",
    "inertial_to_earth_fixed",
    "q_conjugate",
    "q_dot",
    "q_from_axis_angle",
    "q_kinematics_matrix",
    "q_multiply",
    "q_normalize",
    "q_rotate_vector",
    "q_to_axis_angle",
    "q_to_dcm",
    "rot1",
    "rot2",
    "rot3",
]
