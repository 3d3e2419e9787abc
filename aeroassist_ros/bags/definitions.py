# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Message definitions and type hashes of ROS types, found as rosbag2 finds them, without rclpy.

What a bag stores about a type: its full definition (:func:`message_definition`, the text of
rosbag2's ``LocalMessageDefinitionSource``: the type's ``.msg`` file followed by each
dependency's, depth first in sorted order, each introduced by a line of 80 ``=`` and ``MSG:
<pkg>/<Type>``) and its RIHS01 hash (:func:`type_hash`, from ``share/<pkg>/msg/<Type>.json``).
The files are found through the ament index (``AMENT_PREFIX_PATH``, read by
``ament_index_python``); no message package is imported. :func:`stamp_offset` tells from the
definition where a serialized message has the stamp that dates it.
"""

from __future__ import annotations

import json
from pathlib import Path
import re

__all__ = ['DEFINITION_SEPARATOR', 'float64_fields', 'leading_stamp', 'message_constants',
           'message_definition', 'message_fields', 'split_type_name', 'stamp_offset',
           'type_hash']

#: Separator rosbag2 puts before each dependency of a message definition.
DEFINITION_SEPARATOR = '=' * 80 + '\n'

_PRIMITIVES = frozenset({'bool', 'byte', 'char', 'float32', 'float64', 'int8', 'uint8', 'int16',
                         'uint16', 'int32', 'uint32', 'int64', 'uint64', 'string'})
# rosbag2's MSG_FIELD_TYPE_REGEX and IDL_FIELD_TYPE_REGEX (local_message_definition_source.cpp).
_MSG_FIELD_TYPE = re.compile(r'(?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+')
_IDL_INCLUDE = re.compile(r'(?:^|\n)#include\s+(?:"|<)([a-zA-Z0-9_/]+)\.idl(?:"|>)')
_ROS_NAME = r'[a-zA-Z][a-zA-Z0-9_]*'
_TYPE_NAME = re.compile(rf'^({_ROS_NAME})/(?:({_ROS_NAME})/)?({_ROS_NAME})$')
_MAX_DEFINITION_DEPTH = 50
_STAMP_TYPES = frozenset({'std_msgs/Header', 'Header', 'builtin_interfaces/Time'})


def split_type_name(type_name: str) -> tuple[str, str, str]:
    """
    Split ``pkg/msg/Type`` (or ``pkg/Type``) into package, interface folder and type name.

    Raises
    ------
    ValueError
        For a name that is not a ROS type name.

    """
    match = _TYPE_NAME.match(type_name)
    if match is None:
        raise ValueError(f'invalid ROS type name {type_name!r} (expected pkg/msg/Type)')
    package, namespace, name = match.groups()
    return package, namespace or 'msg', name


def _share_dir(package: str) -> Path:
    from ament_index_python.packages import get_package_share_directory
    return Path(get_package_share_directory(package))


def _interface_file(type_name: str, suffix: str) -> Path:
    package, namespace, name = split_type_name(type_name)
    return _share_dir(package) / namespace / f'{name}{suffix}'


def message_definition(type_name: str) -> tuple[str, str]:
    """
    Return ``(encoding, text)`` of a type's full definition, exactly as rosbag2 stores it.

    The ``.msg`` file of the type under ``share/<pkg>/msg/`` (found through the ament index,
    i.e. ``AMENT_PREFIX_PATH``), then for each dependency not yet written, depth first in sorted
    order: a newline, 80 ``=``, ``MSG: <dependency as written>`` and its text. Without a ``.msg``
    file the ``.idl`` files are used (encoding ``ros2idl``); a type that cannot be found gives
    ``('unknown', '')``, as in rosbag2.
    """
    seen: set[str] = set()
    texts: dict[str, str] = {}

    def load(name: str, suffix: str) -> str:
        key = name + suffix
        if key not in texts:
            path = _interface_file(name, suffix)
            try:
                texts[key] = path.read_text(encoding='utf-8')
            except FileNotFoundError:
                raise LookupError(f'{path} not found') from None
        return texts[key]

    def dependencies(name: str, text: str, suffix: str) -> list[str]:
        if suffix == '.idl':
            return sorted(set(_IDL_INCLUDE.findall(text)))
        package = split_type_name(name)[0]
        found = set()
        for field_type in _MSG_FIELD_TYPE.findall(text):
            if field_type in _PRIMITIVES:
                continue
            found.add(field_type if '/' in field_type else f'{package}/{field_type}')
        return sorted(found)

    def append(name: str, suffix: str, depth: int) -> str:
        if depth <= 0:
            raise RecursionError(f'message definition of {type_name} nests too deeply')
        text = load(name, suffix)
        result = text
        for dependency in dependencies(name, text, suffix):
            if dependency in seen:
                continue
            seen.add(dependency)
            label = 'MSG: ' if suffix == '.msg' else 'IDL: '
            result += '\n' + DEFINITION_SEPARATOR + label + dependency + '\n'
            result += append(dependency, suffix, depth - 1)
        return result

    try:
        return 'ros2msg', append(type_name, '.msg', _MAX_DEFINITION_DEPTH)
    except ValueError:  # a type name rosbag2 would not understand either
        return 'unknown', ''
    except LookupError:  # no .msg file (or no package): rosbag2 falls back to .idl
        pass
    seen.clear()
    try:
        return 'ros2idl', (DEFINITION_SEPARATOR + 'IDL: ' + type_name + '\n'
                           + append(type_name, '.idl', _MAX_DEFINITION_DEPTH))
    except (LookupError, ValueError):
        return 'unknown', ''


def type_hash(type_name: str) -> str:
    """RIHS01 type hash of a type from its ``share/<pkg>/msg/<Type>.json`` ('' if unknown)."""
    try:
        data = json.loads(_interface_file(type_name, '.json').read_text(encoding='utf-8'))
    except (OSError, ValueError, LookupError):
        return ''
    for entry in data.get('type_hashes', []):
        if entry.get('type_name') == type_name:
            return str(entry.get('hash_string', ''))
    return ''


def leading_stamp(type_name: str) -> bool:
    """
    Tell whether a type's first field is a ``std_msgs/Header`` or a ``builtin_interfaces/Time``.

    Such messages (Clock, Odometry, NavSatFix, Path, DiagnosticArray, the aeroassist_msgs
    messages ...) start, after the CDR encapsulation header, with int32 seconds and uint32
    nanoseconds.
    """
    return stamp_offset(type_name) == 4


def stamp_offset(type_name: str) -> int | None:
    """
    Offset in a serialized message of the stamp that dates it [bytes], or None if there is none.

    4 (right after the CDR encapsulation header) for a type whose first field is a header or
    a time; 8 for a type whose first field is an unbounded sequence of such messages (e.g.
    ``tf2_msgs/TFMessage``: the first transform's stamp, after the sequence length; a message
    with an empty sequence has none).
    """
    encoding, text = message_definition(type_name)
    if encoding != 'ros2msg':
        return None
    fields = message_fields(text)
    if not fields:
        return None
    kind = fields[0][0]
    if kind in _STAMP_TYPES:
        return 4
    if not kind.endswith('[]'):
        return None
    element = kind[:-2]
    package = split_type_name(type_name)[0]
    element = element if '/' in element else f'{package}/{element}'
    prefix = DEFINITION_SEPARATOR + 'MSG: ' + element + '\n'
    if prefix not in text:
        return None
    inner = message_fields(text.split(prefix, 1)[1])
    return 8 if inner and inner[0][0] in _STAMP_TYPES else None


def message_fields(definition: str) -> tuple[tuple[str, str], ...]:
    """
    ``(type, name)`` of the top-level fields of a ``ros2msg`` definition, in order.

    ``definition`` is the full text rosbag2 stores (the type's own part comes before the first
    separator); constants are left out, an array keeps its brackets in the type
    (``float64[]``), a default value is dropped.
    """
    fields = []
    for raw in definition.split(DEFINITION_SEPARATOR, 1)[0].splitlines():
        line = raw.split('#', 1)[0]
        words = line.split()
        if len(words) >= 2 and '=' not in line:
            fields.append((words[0], words[1]))
    return tuple(fields)


def message_constants(definition: str) -> dict[str, int | float | str]:
    """Name -> value of the constants (``TYPE NAME=VALUE``) of a ``ros2msg`` definition."""
    constants: dict[str, int | float | str] = {}
    for raw in definition.split(DEFINITION_SEPARATOR, 1)[0].splitlines():
        line = raw.split('#', 1)[0].strip()
        if '=' not in line or len(line.split('=', 1)[0].split()) != 2:
            continue
        declaration, value = line.split('=', 1)
        kind, name = declaration.split()
        text = value.strip()
        if kind.startswith(('int', 'uint', 'byte', 'char')):
            constants[name] = int(text, 0)
        elif kind.startswith('float'):
            constants[name] = float(text)
        elif kind == 'bool':
            constants[name] = text.lower() in ('true', '1')
        else:
            constants[name] = text.strip('"\'')
    return constants


def float64_fields(definition: str) -> tuple[str, ...]:
    """
    Names of the top-level scalar ``float64`` fields of a ``ros2msg`` definition, in order.

    ``definition`` is the full text rosbag2 stores (see :func:`message_fields`); constants,
    arrays and fields of other types are left out. A bag's typed vector messages (e.g.
    ``aeroassist_msgs/msg/FlightOutputs``) are read by these names without the message package.
    """
    return tuple(name for kind, name in message_fields(definition) if kind == 'float64')
