# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Python message classes of ROS type names (``pkg/msg/Type`` -> the generated class).

The one place a node turns a type name of the wire contract (:mod:`.contract`) or of the ROS
graph into the class rclpy needs for a publisher or a subscription. What a bag stores about a
type (definition, hash) needs no message package: :mod:`aeroassist_ros.bags.definitions`.
"""

from __future__ import annotations

import importlib

from ..bags.definitions import split_type_name

__all__ = ['message_class']


def message_class(type_name: str) -> type:
    """Import the Python message class of ``pkg/msg/Type``."""
    package, namespace, name = split_type_name(type_name)
    module = importlib.import_module(f'{package}.{namespace}')
    return getattr(module, name)
