"""Case-file sections of a multi-phase mission: ``[[phases]]`` and their events.

A mission is a sequence of phases. Each phase may declare its own vehicle (mass,
aerodynamics, propulsion), guidance, constraints and events; what it does not declare
it takes from the case's top-level sections. An event is a threshold crossing of one
named signal, with an action:

``stop``
    the mission ends normally;
``record``
    the time is noted and the phase goes on;
``fail``
    the mission ends as a failure with ``message``;
``goto``
    the phase ends, the state ``jump`` is applied and phase ``target`` begins; with
    ``spawn``, a child body (a jettisoned stage) starts from the same state with the
    dropped mass and flies phase ``spawn.phase`` (and the phases it goes to) on its own
    to its own end. ``spawn`` is one table or a list of them (a stage and its fairing
    released together); each spawned body may take its own ``jump`` (a de-orbit impulse).
    A ``stop`` event may spawn bodies too (the vehicle ends where it releases its last
    pieces, each then flown on its own).

A jump is a mass change (``drop_mass`` or ``mass``), named states set (``set``) and an
impulsive velocity change (``delta_v`` along ``direction``, ``retrograde`` or
``prograde``: against or along the velocity the state carries), applied by
:func:`spaceflight.simulate.jumps.apply_jump` for every kind of flight with a velocity.

Example::

    [[phases]]
    name = "stage-1"
    [phases.vehicle] ...
    [[phases.events]]
    name = "stage-1 burnout"
    burnout = true
    action = "goto"
    target = "stage-2"
    jump = { drop_mass = "120 kg" }
    spawn = { name = "stage-1", phase = "spent-stage-1" }

and a payload separation after which the spent stage is de-orbited::

    [[phases.events]]
    name = "injection"
    burnout = true
    spawn = [
      { name = "payload", phase = "payload", mass = "450 kg" },
      { name = "stage-3", phase = "spent-stage-3", mass = "650 kg",
        jump = { delta_v = "2.44 km/s", direction = "retrograde" } },
    ]
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Annotated, Any, Literal

from pydantic import Field, field_validator, model_validator

from spaceflight.mission.quantity import (
    Angle,
    CaseModel,
    FieldError,
    Length,
    Mass,
    Pressure,
    Speed,
    Time,
)

PhaseName = Annotated[str, Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9_.-]*$", max_length=64)]

#: names of the events every phase watches on its own; a case event may not take them
RESERVED_EVENT_NAMES: frozenset[str] = frozenset(
    {
        "impact",
        "time_limit",
        "target_reached",
        "target_mach_reached",
        "skip_out",
        "singular_state",
        "zero_speed",
        "aero_table_limit",
        "bank_reversal",
        "propellant_exhausted",
        "mass_exhausted",
        "attitude_diverged",
    }
)

#: event trigger keys -> the signal each watches (SI), and its default direction
TRIGGERS: dict[str, tuple[str, str]] = {
    "altitude": ("altitude", "falling"),
    "speed": ("speed", "falling"),
    "mach": ("mach", "falling"),
    "mass": ("mass", "falling"),
    "phase_time": ("phase_time", "rising"),
    "time": ("time", "rising"),
    "flight_path_angle": ("flight_path_angle", "falling"),
    "dynamic_pressure": ("dynamic_pressure", "rising"),
    "nutation_angle": ("nutation_angle", "falling"),
    "attitude_error": ("attitude_error", "falling"),
}

#: the triggers each kind of flight can watch (``burnout`` and ``apogee`` included)
POINT_MASS_TRIGGERS: frozenset[str] = frozenset(
    {
        "altitude",
        "speed",
        "mach",
        "mass",
        "phase_time",
        "time",
        "flight_path_angle",
        "dynamic_pressure",
        "burnout",
        "apogee",
    }
)
ATTITUDE_TRIGGERS: frozenset[str] = frozenset(
    {"phase_time", "time", "nutation_angle", "attitude_error"}
)


class JumpSpec(CaseModel):
    """State jump applied by a ``goto`` event (or to a spawned body): drop a mass, or set
    the mass, set named states, and change the velocity impulsively.

    ``set`` maps state names to values in the state's SI unit (``set = { pid_integral_x =
    0.0, pid_integral_y = 0.0, pid_integral_z = 0.0 }`` resets a PID's integral); the names are
    checked against the phase's dynamics before the flight starts. ``delta_v`` (a speed
    > 0, ``"2.44 km/s"``) with ``direction`` ``retrograde`` (against the velocity the
    state carries) or ``prograde`` (along it) is an impulsive burn: the position and the
    attitude are unchanged, the velocity changes by ``delta_v`` along the unit velocity
    (:func:`spaceflight.simulate.jumps.apply_jump`); the propellant it would burn is not
    modelled (an impulse, as in the launcher study's de-orbit, seed 004).
    """

    drop_mass: Annotated[Mass, Field(gt=0.0)] | None = None
    mass: Annotated[Mass, Field(gt=0.0)] | None = None
    set: dict[Annotated[str, Field(min_length=1, max_length=64)], float] = Field(
        default_factory=dict
    )
    delta_v: Annotated[Speed, Field(gt=0.0, allow_inf_nan=False)] | None = None
    direction: Literal["retrograde", "prograde"] | None = None

    @model_validator(mode="after")
    def _one(self) -> JumpSpec:
        if self.drop_mass is not None and self.mass is not None:
            raise ValueError("give drop_mass or mass, not both")
        if (self.delta_v is None) != (self.direction is None):
            raise FieldError(
                "direction" if self.direction is None else "delta_v",
                "an impulse needs both delta_v (a speed > 0, e.g. \"2.44 km/s\") and "
                "direction ('retrograde' or 'prograde')",
            )
        return self


class SpawnSpec(CaseModel):
    """A child body started by a ``goto`` or ``stop`` event (a jettisoned stage).

    It starts from the event's state with ``mass`` (default: the jump's ``drop_mass``),
    then its own ``jump`` (a de-orbit impulse, say: :class:`JumpSpec`), and flies
    ``phase`` and the phases that phase goes to, until its own end event.
    """

    name: PhaseName
    phase: PhaseName
    mass: Annotated[Mass, Field(gt=0.0)] | None = None
    jump: JumpSpec | None = None


class PhaseEventSpec(CaseModel):
    """One event of a phase: a trigger, a direction and an action.

    Triggers (exactly one): ``phase_time`` (time since the phase began) and ``time``
    (mission time) in every kind of flight; in point-mass flight ``altitude``, ``speed``,
    ``mach``, ``mass``, ``flight_path_angle``, ``dynamic_pressure`` (a threshold in the
    signal's unit), ``burnout = true`` (the phase's propellant is used up, or its
    engine's burn time ends) or ``apogee = true`` (the flight-path angle falls through
    zero); in attitude flight ``nutation_angle`` (body 3-axis from the reference 3-axis)
    and ``attitude_error`` (the largest magnitude of the 2-1-3 angles a PID acts on).
    ``direction``: ``falling``, ``rising`` or ``either`` (default: rising for times and
    dynamic pressure, falling otherwise).
    """

    name: Annotated[str, Field(min_length=1, max_length=64)]
    altitude: Length | None = None
    speed: Speed | None = None
    mach: float | None = None
    mass: Mass | None = None
    phase_time: Annotated[Time, Field(gt=0.0)] | None = None
    time: Time | None = None
    flight_path_angle: Angle | None = None
    dynamic_pressure: Pressure | None = None
    nutation_angle: Angle | None = None
    attitude_error: Angle | None = None
    burnout: bool = False
    apogee: bool = False
    direction: Literal["falling", "rising", "either"] | None = None
    action: Literal["stop", "record", "fail", "goto"] = "stop"
    target: PhaseName | None = None
    message: str = ""
    jump: JumpSpec | None = None
    spawn: tuple[SpawnSpec, ...] | None = None

    @field_validator("spawn", mode="before")
    @classmethod
    def _spawn_list(cls, value: Any) -> Any:
        """One spawned body's table, or a list of them: always a tuple (or None)."""
        return (value,) if isinstance(value, dict | SpawnSpec) else value

    def spawned(self) -> tuple[SpawnSpec, ...]:
        """The bodies this event spawns (empty: none)."""
        return self.spawn or ()

    def spawn_mass(self, spawn: SpawnSpec) -> float | None:
        """A spawned body's mass [kg]: its ``mass``, else the jump's ``drop_mass``."""
        if spawn.mass is not None:
            return spawn.mass
        return self.jump.drop_mass if self.jump is not None else None

    def spawn_key(self, k: int) -> str:
        """Key of spawned body ``k`` under the event (``spawn`` or ``spawn[k]``)."""
        return "spawn" if len(self.spawned()) == 1 else f"spawn[{k}]"

    def trigger(self) -> tuple[str, float | None]:
        """``(signal or "burnout"/"apogee", threshold in SI or None)``."""
        if self.burnout:
            return "burnout", None
        if self.apogee:
            return "apogee", None
        key = next(k for k in TRIGGERS if getattr(self, k) is not None)
        return TRIGGERS[key][0], float(getattr(self, key))

    def crossing(self) -> int:
        """Engine direction: -1 falling, +1 rising, 0 either."""
        if self.direction is not None:
            return {"falling": -1, "rising": 1, "either": 0}[self.direction]
        signal, _ = self.trigger()
        if signal in ("burnout", "apogee"):
            return -1
        key = next(k for k, (s, _) in TRIGGERS.items() if s == signal)
        return -1 if TRIGGERS[key][1] == "falling" else 1

    @model_validator(mode="after")
    def _consistent(self) -> PhaseEventSpec:
        given = [k for k in TRIGGERS if getattr(self, k) is not None]
        given += [k for k in ("burnout", "apogee") if getattr(self, k)]
        if len(given) != 1:
            raise ValueError(
                f"event {self.name!r}: give exactly one trigger of "
                f"{', '.join([*TRIGGERS, 'burnout', 'apogee'])}; got {given or 'none'}"
            )
        if self.name in RESERVED_EVENT_NAMES:
            raise FieldError(
                "name",
                f"{self.name!r} is the name of an event every phase watches; choose another "
                f"(reserved: {', '.join(sorted(RESERVED_EVENT_NAMES))})",
                self.name,
            )
        if self.action == "fail" and self.direction == "either":
            raise FieldError(
                "direction",
                "a fail limit is crossed one way: give 'falling' or 'rising'",
                self.direction,
            )
        if self.action == "goto" and self.target is None:
            raise ValueError(f"event {self.name!r}: action 'goto' needs a target phase")
        if self.action != "goto" and (self.target or self.jump):
            raise ValueError(
                f"event {self.name!r}: target and jump apply to action 'goto' only"
            )
        if self.action not in ("goto", "stop") and self.spawn:
            raise ValueError(f"event {self.name!r}: spawn applies to actions 'goto' and 'stop'")
        spawned = self.spawned()
        if self.spawn is not None and not spawned:
            raise FieldError("spawn", "give one spawned body or a list of at least one")
        single = len(spawned) == 1 and self.jump is not None and self.jump.drop_mass is not None
        if not single:
            for k, body in enumerate(spawned):
                if body.mass is None:
                    raise FieldError(
                        f"{self.spawn_key(k)}.mass",
                        "required: a spawned body's mass (only a single spawned body of a "
                        "goto with jump.drop_mass takes the dropped mass)",
                    )
        drop = self.jump.drop_mass if self.jump is not None else None
        if len(spawned) > 1 and drop is not None:
            total = sum(float(b.mass or 0.0) for b in spawned)
            if total > drop * (1.0 + 1e-12):
                raise FieldError(
                    "spawn",
                    f"the spawned bodies weigh {total:g} kg together, more than the "
                    f"{drop:g} kg the jump drops",
                )
        return self


def trigger_key(event: PhaseEventSpec) -> str:
    """The case key of ``event``'s trigger (``"altitude"``, ``"burnout"``, ...)."""
    if event.burnout:
        return "burnout"
    if event.apogee:
        return "apogee"
    return next(k for k in TRIGGERS if getattr(event, k) is not None)


def check_phase_links(
    phases: Sequence[tuple[str, Sequence[PhaseEventSpec]]], triggers: frozenset[str], kind: str
) -> None:
    """What every kind's ``[[phases]]`` must satisfy.

    Phase names are unique; each ``goto`` target and every ``spawn.phase`` names a declared
    phase; event names are unique within a phase; spawned bodies have distinct names;
    every trigger is one ``kind`` can watch.

    Parameters
    ----------
    phases : sequence of (name, events)
        The declared phases, in order.
    triggers : frozenset of str
        The trigger keys the kind supports (:data:`POINT_MASS_TRIGGERS`, ...).
    kind : str
        The case kind, for messages.

    Raises
    ------
    FieldError, ValueError
        Naming the key path (``phases[i].events[j].target``).
    """
    names = [name for name, _ in phases]
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates:
        raise ValueError(f"phase names must be unique; repeated: {duplicates}")
    for i, (_, events) in enumerate(phases):
        for j, ev in enumerate(events):
            links = [("target", ev.target)]
            for k, body in enumerate(ev.spawned()):
                links.append((f"{ev.spawn_key(k)}.phase", body.phase))
            for key, target in links:
                if target is not None and target not in names:
                    raise ValueError(
                        f"phases[{i}].events[{j}].{key}: no phase named {target!r}; "
                        f"phases are {', '.join(names)}"
                    )
            key = trigger_key(ev)
            if key not in triggers:
                raise FieldError(
                    f"phases[{i}].events[{j}].{key}",
                    f"a {kind} phase cannot watch {key!r}; its triggers are "
                    f"{', '.join(sorted(triggers))}",
                    getattr(ev, key),
                )
        event_names = [e.name for e in events]
        repeated = sorted({n for n in event_names if event_names.count(n) > 1})
        if repeated:
            raise ValueError(f"phases[{i}].events: event names repeated: {repeated}")
    spawns = [b.name for _, events in phases for e in events for b in e.spawned()]
    repeated = sorted({n for n in spawns if spawns.count(n) > 1})
    if repeated:
        raise ValueError(f"spawned bodies need distinct names; repeated: {repeated}")
