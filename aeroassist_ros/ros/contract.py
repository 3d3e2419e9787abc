# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The wire contract of the node graph: node names, topics, types, QoS and vector layouts.

One table (:data:`TOPICS`) says which node publishes what, with which type and QoS; the nodes,
the graph runner, the launch file's recorder arguments, the bag analysis and the documentation
all read it from here. Topic names are relative except ``/clock``, ``/tf`` and ``/tf_static``:
a graph in a namespace gets ``__ns`` and these three remapped into it
(:func:`aeroassist_ros.ros.graph.run.namespace_arguments`). Everything is SI and radians
(REP-103); frames are named in :mod:`.convert`.

QoS
    ``stream``: reliable, volatile, keep-all. Every per-step topic uses it, so a reader that
    falls behind (the recorder) holds the publisher back instead of losing samples: a bag
    holds every message published. ``latched``: reliable, transient-local, keep-last 1, for the
    values published once (profile, path, initial state) that late subscribers must get.
    ``/clock`` is published by the lockstep server with the stream QoS; nodes that use sim
    time subscribe to it best effort, which matches.
    ``view``: the per-step topics offered to outside observers (:data:`VIEWS`): reliable,
    volatile, keep-last :data:`VIEW_DEPTH`, so a slow or stalled subscriber (RViz, ``ros2 topic
    echo``, a bridge) loses its oldest samples instead of holding the run back (for ``/tf``
    also tf2's own QoS). Each is also
    published, with the stream QoS, on its recording copy ``_record/<name>`` (a hidden topic,
    :func:`recording_copy`), which the recorder reads and records under the view's name: the
    bag still holds every message. The lockstep topics (``state/vector``, ``controls``,
    ``/clock``) stay stream topics.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, NamedTuple

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from ..core.dynamics.outputs import HEATING_OUTPUTS
from ..core.dynamics.rigid_body import RIGID_BODY_CONTROLS, RIGID_BODY_STATES

__all__ = ['NODES', 'Topic', 'TOPICS', 'STATE_VECTOR_NAMES', 'control_names',
           'FLIGHT_EXTRA_NAMES', 'SATURATION_LIMITS', 'PLAN_JOINTS', 'PLAN_ID_JOINT',
           'PLAN_REQUIRED', 'PLAN_SCALE', 'plan_to_joints', 'plan_from_joints', 'stream_qos',
           'latched_qos', 'recorded_topics', 'DIAGNOSTICS', 'diagnostics_qos', 'VIEWS',
           'RECORDING_COPY', 'recording_copy', 'view_qos', 'Action', 'ACTIONS']

#: The graph's nodes (ROS node names), in start order; the executable of each is its name.
NODES = ('recorder', 'trajectory_planner', 'inverse_simulation', 'dynamics')


class Topic(NamedTuple):
    """One topic of the graph."""

    name: str
    type_name: str
    qos: str
    publisher: str
    description: str


#: Every topic of the graph (relative names), by name.
TOPICS: dict[str, Topic] = {t.name: t for t in (
    Topic('/clock', 'rosgraph_msgs/msg/Clock', 'stream', 'dynamics',
          'sim time t_k, once per step, right after the state'),
    Topic('state/vector', 'aeroassist_msgs/msg/VehicleState', 'stream', 'dynamics',
          'lockstep request: the 14 rigid-body states (r_be_e m ECEF, v_be_e m/s ECEF axes, '
          'q_be ECEF -> body FRD, omega_bi_b rad/s body FRD, mass kg), impulse_excess N s and '
          'step k (uint64); stamp t_k'),
    Topic('controls', 'aeroassist_msgs/msg/VehicleControls', 'stream', 'inverse_simulation',
          'lockstep reply: thrust N (mean over the step), elevator, aileron, rudder rad, '
          'throttle 1 or pulse_frequency Hz (thrust_mode), held over [t_k, t_k+1); stamp t_k'),
    Topic('state/odometry', 'nav_msgs/msg/Odometry', 'view', 'dynamics',
          'pose of base_link (body FLU) in earth (ECEF), Earth-relative twist in base_link'),
    Topic('state/navsat', 'sensor_msgs/msg/NavSatFix', 'view', 'dynamics',
          'WGS-84 geodetic latitude, longitude (deg) and ellipsoidal height (m) of r_BE_E'),
    Topic('state/flight', 'aeroassist_msgs/msg/FlightOutputs', 'view', 'dynamics',
          'every rigid-body model output (SI, rad) plus heat_rate W/m^2 and wall_temperature K '
          'and their limits, by field name'),
    Topic('guidance/profile', 'trajectory_msgs/msg/JointTrajectory', 'latched',
          'trajectory_planner', 'desired laws sampled: values, rates, time_from_start; '
          'closed loop: each re-plan too, with the joint plan_id, stamp = the sim time from '
          'which it is flown'),
    Topic('guidance/path', 'nav_msgs/msg/Path', 'latched', 'trajectory_planner',
          'planned c.g. path in earth (ECEF), optimal scenarios'),
    Topic('guidance/commands', 'aeroassist_msgs/msg/GuidanceCommands', 'view',
          'inverse_simulation', 'c.g.-level commands, desired outputs by name, Newton figures '
          'and saturation flags; stamp t_k'),
    Topic('initial_state', 'aeroassist_msgs/msg/VehicleState', 'latched', 'inverse_simulation',
          'the trimmed initial state (as state/vector, step 0); stamp 0'),
    Topic('/tf', 'tf2_msgs/msg/TFMessage', 'view', 'dynamics',
          'earth (ECEF) -> base_link (body FLU at the c.g.): translation r_be_e m, rotation '
          'FLU -> ECEF; one transform per step, stamp t_k'),
    Topic('/tf_static', 'tf2_msgs/msg/TFMessage', 'latched', 'dynamics',
          'earth (ECEF) -> local_enu (East-North-Up at the initial sub-vehicle point on the '
          'spherical Earth); once, stamp 0'),
    Topic('status', 'diagnostic_msgs/msg/DiagnosticArray', 'stream', 'every node',
          'one DiagnosticStatus per message, named after the node: level, message, values'),
)}

#: The REP-107 diagnostics topic: every graph node publishes its status there too (absolute,
#: whatever the namespace, status named after the node's fully qualified name), for
#: rqt_robot_monitor and the diagnostic aggregator. Not recorded: ``status`` holds the same.
DIAGNOSTICS = Topic('/diagnostics', 'diagnostic_msgs/msg/DiagnosticArray', 'diagnostics',
                    'every node', 'the status of status, for diagnostic tools (REP-107)')


class Action(NamedTuple):
    """One action of the graph's nodes."""

    name: str
    type_name: str
    server: str
    description: str


#: Every action (relative names), by name: served by ``trajectory_planner`` with ``mode:
#: serve`` (:mod:`aeroassist_ros.ros.plan_action`), not during a graph run.
ACTIONS: dict[str, Action] = {a.name: a for a in (
    Action('plan_plane_change', 'aeroassist_msgs/action/PlanPlaneChange', 'trajectory_planner',
           'plan the minimum-propellant plane change to delta_i_final (rad); feedback once per '
           'IPOPT iteration, cancel stops IPOPT at its next iteration; result: PlanSummary and '
           'the profile (the joints of guidance/profile)'),
)}

#: Names of the 16 values of ``state/vector`` (and ``initial_state``): the rigid-body states,
#: the pulse train's impulse beyond the mean thrust [N s] and the step index k (the fields of
#: ``aeroassist_msgs/VehicleState`` in this order; the names of the JointState of old bags).
STATE_VECTOR_NAMES = (*RIGID_BODY_STATES, 'impulse_excess', 'step')
#: Names ``state/flight`` adds to the rigid-body model's outputs.
FLIGHT_EXTRA_NAMES = HEATING_OUTPUTS
#: Limits the inverse simulation reports as saturated (``saturated/<limit>`` flags).
SATURATION_LIMITS = ('thrust_min', 'thrust_max', 'propellant', 'elevator', 'aileron',
                     'rudder')


#: ``guidance/profile`` of an optimal scenario: joint name -> the planner profile it carries
#: (:data:`aeroassist_ros.core.planner.problems.plane_change.PROFILE_UNITS`), SI, on the
#: plan's time axis (0 at the deorbit impulse). ``time`` repeats ``time_from_start`` exactly (ROS
#: durations are whole nanoseconds), so the nodes rebuild the plan's arrays bit for bit. The
#: joints after ``time`` are published when the plan has them, finite ((L/D)max is NaN in the
#: coasts, so it is not).
PLAN_JOINTS = {'angle_of_attack': 'angle_of_attack_rad', 'bank_angle': 'bank_angle_rad',
               'speed': 'speed_m_s', 'thrust': 'thrust_N', 'altitude': 'altitude_m',
               'latitude': 'latitude_rad', 'longitude': 'longitude_rad',
               'heading': 'heading_rad', 'flight_path_angle': 'flight_path_angle_rad',
               'mass': 'mass_kg', 'inclination_change': 'inclination_change_rad',
               'dynamic_pressure': 'dynamic_pressure_Pa', 'phase': 'phase', 'time': 'time_s',
               'inclination_change_relative': 'inclination_change_relative_rad',
               'heat_rate': 'heat_rate_W_cm2', 'wall_temperature': 'wall_temperature_K',
               'lift_to_drag': 'lift_to_drag', 'mach': 'mach', 'knudsen': 'knudsen'}
#: Joint of a closed-loop re-plan's ``guidance/profile`` (not of the open-loop plan, which is
#: plan 0): the plan id j of the j-th re-plan, at every point; the message's ``header.stamp`` is
#: the sim time from which the plan is flown, and a failed re-plan (the plan flown is kept) has
#: this joint alone (:func:`aeroassist_ros.ros.convert.replan_trajectory`).
PLAN_ID_JOINT = 'plan_id'
#: Joints of :data:`PLAN_JOINTS` every optimal profile has (the window and the problem need them).
PLAN_REQUIRED = tuple(list(PLAN_JOINTS)[:list(PLAN_JOINTS).index('time') + 1])
#: Factor from a plan profile's unit to the SI unit of its joint (W/cm^2 -> W/m^2).
PLAN_SCALE = {'heat_rate': 1e4}


def plan_to_joints(profiles: Mapping[str, Any]) -> dict[str, Any]:
    """Map joint name -> SI values of a plan's profiles (see :data:`PLAN_JOINTS`)."""
    import numpy as np
    out = {}
    for joint, key in PLAN_JOINTS.items():
        if key not in profiles:
            continue
        values = np.asarray(profiles[key], dtype=float) * PLAN_SCALE.get(joint, 1.0)
        if joint in PLAN_REQUIRED or np.all(np.isfinite(values)):
            out[joint] = values
    return out


def plan_from_joints(joints: Mapping[str, Any]) -> dict[str, Any]:
    """Rebuild the plan's profile arrays (plan keys and units) from joint values."""
    import numpy as np
    missing = [joint for joint in PLAN_REQUIRED if joint not in joints]
    if missing:
        raise ValueError(f'guidance/profile lacks the plan profiles {missing} (has '
                         f'{sorted(joints)}): not the profile of an optimal scenario')
    return {key: np.asarray(joints[joint], dtype=float) / PLAN_SCALE.get(joint, 1.0)
            for joint, key in PLAN_JOINTS.items() if joint in joints}


def control_names(thrust_mode: str) -> tuple[str, ...]:
    """Names of ``controls``: the 6-DOF controls then ``throttle`` or ``pulse_frequency``."""
    return (*RIGID_BODY_CONTROLS, 'pulse_frequency' if thrust_mode == 'pulses' else 'throttle')


def stream_qos() -> QoSProfile:
    """Return the QoS of per-step topics: reliable, volatile, keep-all (nothing dropped)."""
    return QoSProfile(history=HistoryPolicy.KEEP_ALL, depth=1,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE)


def latched_qos() -> QoSProfile:
    """Return the QoS of values published once: reliable, transient-local, keep-last 1."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)


#: The per-step topics offered to outside observers (``view`` QoS, see the module docstring).
VIEWS = tuple(name for name, topic in TOPICS.items() if topic.qos == 'view')
#: Depth of the observers' views [messages].
VIEW_DEPTH = 100
#: First name part of the recording copies of the views (hidden: it starts with ``_``).
RECORDING_COPY = '_record'


def recording_copy(name: str) -> str:
    """
    Return the relative name of the recording copy of view ``name`` (``_record/<name>``).

    An absolute view (``/tf``) has its copy in the node's namespace too (``_record/tf``).
    """
    return f'{RECORDING_COPY}/{name.lstrip("/")}'


def view_qos() -> QoSProfile:
    """Return the QoS of the observers' views: reliable, volatile, keep-last (never waits)."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=VIEW_DEPTH,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE)


def diagnostics_qos() -> QoSProfile:
    """
    Return the QoS of ``/diagnostics``: reliable, transient-local, keep-last 10 (never waits).

    Transient-local so that a monitor which matches a node late (discovery is slower than a
    short run) still receives the node's last statuses; volatile subscribers (the diagnostic
    aggregator, rqt_robot_monitor, ``ros2 topic echo``) match it too.
    """
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)


def recorded_topics(namespace: str = '') -> list[str]:
    """Absolute names of every topic of the graph (what the recorder records)."""
    prefix = '/' + namespace.strip('/') if namespace.strip('/') else ''
    return [name if name.startswith('/') else f'{prefix}/{name}' for name in TOPICS]
