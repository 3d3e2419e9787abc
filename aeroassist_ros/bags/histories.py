# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Histories of a node-graph run from its bag: the dictionary of core.histories.

The same keys as a core-only run, so the summary, the figures and the comparisons are computed
the same way for both. Mapping from the topics of the graph (docs/ros.md):

``t``
    Stamps of the ``state/vector`` messages of the steps taken: those answered on ``controls``
    and followed by the next state (k = 0 .. n-1).
``state/x``, ``final_state``, ``final_time``
    The 14 rigid-body states of ``state/vector`` at those steps; the state that follows the
    last of them (for a finished run the state at the end, t_n) and its time. An
    ``aeroassist_msgs/msg/VehicleState`` (its first 14 float64 fields, in the core's order)
    or, in bags recorded before the interface package, a ``sensor_msgs/msg/JointState``.
``state/<name>``, ``derived/heat_rate``, ``derived/wall_temperature``
    ``state/flight`` at the same stamps: an ``aeroassist_msgs/msg/FlightOutputs`` (its float64
    fields by name, read from the definition stored in the bag; the run-constant limits
    ``heat_rate_limit`` and ``wall_temperature_limit`` are not histories) or, in bags recorded
    before the interface package, a ``sensor_msgs/msg/JointState`` (``name`` and ``position``).
``control/<name>``
    ``controls``: ``thrust``, ``elevator``, ``aileron``, ``rudder`` and ``throttle`` or
    ``pulse_frequency`` (an ``aeroassist_msgs/msg/VehicleControls``: the one its
    ``thrust_mode`` uses, the constants read from the stored definition; or a JointState).
``command/<name>``, ``desired/<output>``, ``derived/cost``, ``derived/newton_iterations``
    ``guidance/commands``: an ``aeroassist_msgs/msg/GuidanceCommands`` (its float64 commands
    as ``command/<field>``, ``desired[i]`` as ``desired/<desired_names[i]>``, ``cost``,
    ``newton_iterations``; the ``saturated_<limit>`` flags counted) or a JointState (names
    ``command/*``, ``desired/*``, ``cost``, ``newton_iterations``, ``saturated/*``).
``achieved/<output>``
    ``state/<output>`` for each desired output (the roll-rate law: ``state/roll_rate``).

Nothing here imports ROS: the bag is decoded from the definitions stored in it
(:class:`~aeroassist_ros.bags.reader.BagReader`).
"""

from __future__ import annotations

import dataclasses
import os
from typing import Any

import numpy as np

from .definitions import float64_fields, message_constants, message_fields
from .reader import BagReader
from .status import NodeStatus, statuses_of_diagnostic_array
from ..core.dynamics.rigid_body import RIGID_BODY_STATES

__all__ = ['ACHIEVED_OUTPUT', 'GraphBag', 'NodeStatus', 'histories_from_bag', 'read_graph_bag']

#: Imposed output -> the model output that achieves it.
ACHIEVED_OUTPUT = {'speed': 'speed', 'altitude': 'altitude', 'latitude': 'latitude',
                   'inclination_change': 'inclination_change',
                   'angle_of_attack': 'angle_of_attack', 'sideslip': 'sideslip',
                   'bank_angle': 'bank_angle', 'roll_rate_law': 'roll_rate'}
_NS_PER_S = 1_000_000_000


@dataclasses.dataclass
class GraphBag:
    """What a graph run's bag says: histories, saturations, node statuses, message counts."""

    #: The histories dictionary (see the module docstring).
    histories: dict[str, np.ndarray]
    #: Limit -> number of steps it was hit (from the ``saturated/<limit>`` flags).
    saturation: dict[str, int]
    #: Node name -> its last status.
    statuses: dict[str, NodeStatus]
    #: Topic -> number of messages in the bag.
    counts: dict[str, int]
    #: True when the bag file was closed properly (summary and footer written).
    complete: bool
    #: ``guidance/profile``: joint name -> values, and ``time_from_start`` [s] (empty if none).
    profile: dict[str, np.ndarray] = dataclasses.field(default_factory=dict)
    #: The closed loop's re-plans on ``guidance/profile`` (messages with a ``plan_id`` joint),
    #: in order: each as :attr:`profile`, plus ``valid_from_ns`` (the header stamp).
    replans: list[dict[str, np.ndarray]] = dataclasses.field(default_factory=list)


#: Fields of typed vector messages that are run constants, not histories.
_CONSTANT_FIELDS = frozenset({'heat_rate_limit', 'wall_temperature_limit'})
#: ``GuidanceCommands`` float64 fields that are not commands: name -> history name.
_COMMAND_FIGURES = {'cost': 'cost', 'residual': 'residual'}
#: Prefix of the limit flags of ``GuidanceCommands``.
_SATURATED = 'saturated_'


class _Vectors:
    """
    Named-vector messages of one topic: their names, stamps [ns] and values (rows).

    A message is a ``sensor_msgs/JointState`` (names in ``name``, values in ``position``) or a
    typed message whose float64 fields are the values (``fields``: their names, from the
    definition stored in the bag).
    """

    def __init__(self, topic: str) -> None:
        self.topic = topic
        self.names: list[str] | None = None
        self.stamps: list[int] = []
        self.rows: list[Any] = []
        self.fields: tuple[str, ...] = ()
        #: The stored definition of the topic's type ('' if none).
        self.definition = ''
        self._mode: int | None = None
        self._laws: list[str] = []
        self._commands: list[str] = []
        self._flags: list[str] = []

    def typed(self, definition: str) -> None:
        """Read typed messages by the fields of ``definition`` (the schema stored in the bag)."""
        self.definition = definition
        self.fields = float64_fields(definition)

    def add(self, msg: Any) -> None:
        if not hasattr(msg, 'name') and self.fields:
            if hasattr(msg, 'desired_names'):
                self._add_commands(msg)
            elif hasattr(msg, 'thrust_mode'):
                self._add_controls(msg)
            else:
                self._add_typed(msg)
            return
        names = list(msg.name)
        if self.names is None:
            self.names = names
        elif names != self.names:
            raise ValueError(f'{self.topic}: the names changed during the run: {self.names} '
                             f'then {names}')
        self.stamps.append(int(msg.header.stamp.sec) * _NS_PER_S + int(msg.header.stamp.nanosec))
        self.rows.append(msg.position)

    def _add_typed(self, msg: Any) -> None:
        if self.names is None:
            self.names = [name for name in self.fields if name not in _CONSTANT_FIELDS]
        self.stamps.append(int(msg.header.stamp.sec) * _NS_PER_S + int(msg.header.stamp.nanosec))
        self.rows.append([getattr(msg, name) for name in self.names])

    def _add_controls(self, msg: Any) -> None:
        """``VehicleControls``: the float64 fields but the thrust command its mode leaves out."""
        if self.names is None:
            pulses = message_constants(self.definition).get('THRUST_PULSES')
            unused = 'throttle' if msg.thrust_mode == pulses else 'pulse_frequency'
            self.names = [name for name in self.fields if name != unused]
            self._mode = msg.thrust_mode
        elif msg.thrust_mode != self._mode:
            raise ValueError(f'{self.topic}: thrust_mode changed during the run: {self._mode} '
                             f'then {msg.thrust_mode}')
        self._add_typed(msg)

    def _add_commands(self, msg: Any) -> None:
        """``GuidanceCommands``: commands, desired values by law name, figures, limit flags."""
        laws = list(msg.desired_names)
        if self.names is None:
            self._laws = laws
            self._commands = [name for name in self.fields if name not in _COMMAND_FIGURES]
            self._flags = [name for kind, name in message_fields(self.definition)
                           if kind == 'bool' and name.startswith(_SATURATED)]
            self.names = ([f'command/{name}' for name in self._commands]
                          + [f'desired/{law}' for law in laws] + ['cost', 'newton_iterations']
                          + [f'saturated/{name[len(_SATURATED):]}' for name in self._flags])
        elif laws != self._laws:
            raise ValueError(f'{self.topic}: the laws changed during the run: {self._laws} '
                             f'then {laws}')
        self.stamps.append(int(msg.header.stamp.sec) * _NS_PER_S + int(msg.header.stamp.nanosec))
        self.rows.append([*(getattr(msg, name) for name in self._commands), *msg.desired,
                          msg.cost, float(msg.newton_iterations),
                          *(float(bool(getattr(msg, name))) for name in self._flags)])

    def by_stamp(self) -> dict[int, int]:
        return {stamp: i for i, stamp in enumerate(self.stamps)}

    def at(self, stamps: list[int]) -> np.ndarray:
        """Rows at the given stamps, shape (len(stamps), names); ValueError if one is missing."""
        index = self.by_stamp()
        missing = [s for s in stamps if s not in index]
        if missing:
            raise ValueError(f'{self.topic}: no message at t = {missing[0] / 1e9:.9g} s '
                             f'({len(missing)} step(s) missing)')
        if not stamps:
            return np.zeros((0, len(self.names or [])))
        return np.array([self.rows[index[s]] for s in stamps], dtype=float)

    def column(self, data: np.ndarray, name: str) -> np.ndarray:
        assert self.names is not None
        return data[:, self.names.index(name)].copy()


def read_graph_bag(bag: str | os.PathLike[str], namespace: str = '') -> GraphBag:
    """
    Read a graph run's bag (directory or ``.mcap``) into histories and figures.

    Parameters
    ----------
    bag
        The bag written by the recorder of the run.
    namespace
        The namespace the graph ran in (empty: none).

    Raises
    ------
    ValueError
        When the bag lacks the graph's topics or a step misses one of its messages.

    """
    prefix = '/' + namespace.strip('/') if namespace.strip('/') else ''
    names = ('state/vector', 'state/flight', 'controls', 'guidance/commands', 'status',
             'guidance/profile')
    topics = {name: f'{prefix}/{name}' for name in names}
    vectors = {name: _Vectors(name) for name in topics
               if name not in ('status', 'guidance/profile')}
    statuses: dict[str, NodeStatus] = {}
    profile: dict[str, np.ndarray] = {}
    replans: list[dict[str, np.ndarray]] = []
    with BagReader(bag) as reader:
        counts = {name: info.message_count for name, info in reader.topics.items()}
        complete = reader.complete
        wanted = [t for t in topics.values() if t in counts]
        for name, full in topics.items():
            if name in vectors and full in counts:
                vectors[name].typed(reader.topics[full].definition)
        by_topic = {full: name for name, full in topics.items()}
        # File order: the steps are ordered by their stamps below, the statuses by their
        # publication times.
        for message in reader.messages(wanted, in_order=False):
            name = by_topic[message.topic]
            if name == 'status':
                _add_status(statuses, message.message, message.publish_time_ns)
            elif name == 'guidance/profile':
                joints = _profile(message.message)
                if 'plan_id' in joints:
                    stamp = message.message.header.stamp
                    joints['valid_from_ns'] = np.array(int(stamp.sec) * _NS_PER_S
                                                       + int(stamp.nanosec))
                    replans.append(joints)
                else:
                    profile = joints
            else:
                vectors[name].add(message.message)
    state = vectors['state/vector']
    if state.names is None:
        raise ValueError(f'{bag}: no {topics["state/vector"]} message: not a graph run')
    if (state.names[:14] != list(RIGID_BODY_STATES) if not state.fields
            else len(state.names) < len(RIGID_BODY_STATES)):
        raise ValueError(f'{topics["state/vector"]}: unexpected names {state.names}')
    order = sorted(range(len(state.stamps)), key=state.stamps.__getitem__)
    stamps = [state.stamps[i] for i in order]
    answered = vectors['controls'].by_stamp()
    if not complete:
        # A bag cut short (a killed recorder, a full disk) may end inside a step: the steps
        # read are those with every message of theirs in the file.
        for name in ('state/flight', 'guidance/commands'):
            if vectors[name].names is not None:
                present = vectors[name].by_stamp()
                answered = {t: i for t, i in answered.items() if t in present}
    steps = 0
    while steps < len(stamps) - 1 and stamps[steps] in answered:
        steps += 1
    if steps == 0:
        raise ValueError(f'{bag}: no step was completed (a state answered on '
                         f'{topics["controls"]} and followed by the next state)')
    x_all = state.at(stamps[:steps + 1])
    # A run ended by a non-finite state (a fault on the wire) ends with the last finite one.
    while steps > 0 and not np.all(np.isfinite(x_all[steps, :14])):
        steps -= 1
    x_all = x_all[:steps + 1]
    if steps == 0:
        raise ValueError(f'{bag}: no step was completed (the first state after the initial '
                         'one is not finite)')
    taken = stamps[:steps]
    flight, controls = vectors['state/flight'], vectors['controls']
    commands = vectors['guidance/commands']
    out: dict[str, np.ndarray] = {'t': np.array(taken, dtype=float) / _NS_PER_S}
    flight_rows = flight.at(taken)
    for name in flight.names or []:
        column = flight.column(flight_rows, name)
        if name in ('heat_rate', 'wall_temperature'):
            out[f'derived/{name}'] = column
        else:
            out[f'state/{name}'] = column
    out['state/x'] = x_all[:steps, :14]
    control_rows = controls.at(taken)
    for name in controls.names or []:
        out[f'control/{name}'] = controls.column(control_rows, name)
    saturation: dict[str, int] = {}
    if commands.names is not None:
        command_rows = commands.at(taken)
        for name in commands.names:
            values = commands.column(command_rows, name)
            if name.startswith(('command/', 'desired/')):
                out[name] = values
            elif name in ('cost', 'newton_iterations'):
                out[f'derived/{name}'] = values
            elif name.startswith('saturated/') and values.size and np.any(values):
                saturation[name[len('saturated/'):]] = int(np.sum(values != 0.0))
    for key in [k for k in out if k.startswith('desired/')]:
        output = key[len('desired/'):]
        achieved = out.get(f'state/{ACHIEVED_OUTPUT.get(output, output)}')
        if achieved is not None:
            out[f'achieved/{output}'] = achieved
    out['final_state'] = x_all[steps, :14].copy()
    out['final_time'] = np.array(stamps[steps] / _NS_PER_S)
    return GraphBag(out, saturation, statuses, counts, complete, profile, replans)


def _profile(msg: Any) -> dict[str, np.ndarray]:
    """Joint name -> values of a decoded JointTrajectory, and ``time_from_start`` [s]."""
    names = list(msg.joint_names)
    values = np.array([list(p.positions) for p in msg.points], dtype=float).reshape(
        len(msg.points), len(names))
    out = {name: values[:, i].copy() for i, name in enumerate(names)}
    out['time_from_start'] = np.array([int(p.time_from_start.sec)
                                       + int(p.time_from_start.nanosec) * 1e-9
                                       for p in msg.points])
    return out


def _add_status(statuses: dict[str, NodeStatus], msg: Any, sent_ns: int) -> None:
    """Keep the latest status of each node (by publication time: equal stamps are common)."""
    for status in statuses_of_diagnostic_array(msg, sent_ns):
        if status.name in statuses and statuses[status.name].sent_ns > sent_ns:
            continue
        statuses[status.name] = status


def histories_from_bag(bag: str | os.PathLike[str], namespace: str = '') -> dict[str, np.ndarray]:
    """Read the histories dictionary of a graph run's bag (see :func:`read_graph_bag`)."""
    return read_graph_bag(bag, namespace).histories
