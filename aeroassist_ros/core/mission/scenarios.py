# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Scenarios: the named runs in ``config/scenarios/*.yaml`` and how they are loaded.

A scenario file is one YAML mapping with a ``kind`` (``inverse``: a declared inverse problem,
the paper's cases 1-3; ``optimal``: the optimal plane change, planned then inverse-simulated),
a one-line ``description``, the ``vehicle`` (a name in ``config/vehicles/`` or a path) and the
section of its kind. Any value can be overridden with ``KEY=VALUE`` (dotted keys, YAML
values): keys under ``vehicle_overrides.`` go to the vehicle file (``--set
vehicle_overrides.propulsion.pulse_width_s=0.05``), the others to the scenario.
"""

from __future__ import annotations

import dataclasses
import difflib
from pathlib import Path
from typing import Any

from .truth import TruthModel
from ..config.params import Config, ConfigError, load_yaml, param
from ..config.resources import config_dir
from ..inverse.config import InverseConfig
from ..models.atmosphere import AtmosphereConfig, build_atmosphere
from ..models.interfaces import AtmosphereModel
from ..models.vehicle import load_vehicle, Vehicle

__all__ = ['InverseScenario', 'PaperValues', 'Scenario', 'ScenarioHeader', 'list_scenarios',
           'load_scenario', 'scenario_class', 'scenario_path', 'SCENARIO_KINDS']


@dataclasses.dataclass(frozen=True)
class PaperValues(Config):
    """What the paper reports for the scenario (for the report; NaN-free: -1 = not reported)."""

    propellant_fraction: float = param(-1.0, unit='1', minimum=-1.0, maximum=1.0,
                                       description='m_p / m_i reported by the paper')
    propulsive_fraction: float = param(
        -1.0, unit='1', minimum=-1.0, maximum=1.0,
        description='m_p / m_i of the all-propulsive plane change reported by the paper')
    figure: str = param('', unit='', description='Figure of the paper showing the results')
    note: str = param('', unit='', description='What else the paper reports, in words')

    def as_summary(self) -> dict[str, Any]:
        """Return the values for ``summary.json``: None where the paper reports nothing."""
        return {'propellant_fraction': self.propellant_fraction
                if self.propellant_fraction >= 0 else None,
                'propulsive_fraction': self.propulsive_fraction
                if self.propulsive_fraction >= 0 else None,
                'figure': self.figure, 'note': self.note}


@dataclasses.dataclass(frozen=True)
class ScenarioHeader(Config):
    """
    What every scenario file has: description, vehicle, atmosphere, truth and the paper's values.

    ``vehicle`` and ``atmosphere`` are the model of the world the planner and the inverse
    simulation use (and the 6-DOF flies, unless ``truth`` says how the world differs:
    :mod:`aeroassist_ros.core.mission.truth`).
    """

    description: str = param('', unit='', description='One line shown by `aeroassist scenarios`')
    vehicle: str = param('reference_spacecraft', unit='',
                         description='Vehicle: name in config/vehicles or a YAML path')
    atmosphere: AtmosphereConfig = dataclasses.field(default_factory=AtmosphereConfig)
    truth: TruthModel = dataclasses.field(default_factory=TruthModel)
    paper: PaperValues = dataclasses.field(default_factory=PaperValues)


@dataclasses.dataclass(frozen=True)
class InverseScenario(ScenarioHeader):
    """A declared inverse problem for one vehicle (the paper's cases 1 to 3)."""

    KIND = 'inverse scenario'

    kind: str = param('inverse', unit='', choices=('inverse',), description='Scenario kind')
    inverse: InverseConfig = dataclasses.field(default_factory=InverseConfig)


#: Scenario kind -> configuration class, or ``module:Class`` imported on first use.
SCENARIO_KINDS: dict[str, Any] = {
    'inverse': InverseScenario,
    'optimal': 'aeroassist_ros.core.mission.optimal:OptimalScenario'}


def scenario_class(kind: str) -> type[Config]:
    """Return the configuration class of a scenario kind (imports the planner's on first use)."""
    entry = SCENARIO_KINDS[kind]
    if isinstance(entry, str):
        import importlib
        module, _, name = entry.partition(':')
        entry = SCENARIO_KINDS[kind] = getattr(importlib.import_module(module), name)
    return entry


@dataclasses.dataclass(frozen=True)
class Scenario:
    """A loaded scenario: its name, validated configuration, vehicle and atmosphere."""

    name: str
    config: Any
    vehicle: Vehicle
    path: Path
    #: The atmosphere the run flies (``config.atmosphere``, built once at load).
    atmosphere: AtmosphereModel
    #: The dotted-key changes over the scenario file it was loaded with (``vehicle_overrides.*``
    #: keys went to the vehicle file), in the order given.
    changes: dict[str, Any] = dataclasses.field(default_factory=dict)

    @property
    def kind(self) -> str:
        """Return the scenario kind: ``inverse`` or ``optimal``."""
        return str(self.config.kind)


def scenario_path(name: str) -> Path:
    """Path of scenario ``name`` (``config/scenarios/<name>.yaml``) or of a YAML path."""
    candidate = Path(name)
    if candidate.suffix in ('.yaml', '.yml'):
        if not candidate.is_file():
            raise ConfigError(f'scenario file {candidate} not found')
        return candidate
    path = config_dir() / 'scenarios' / f'{name}.yaml'
    if not path.is_file():
        known = [n for n, _ in list_scenarios()]
        hint = difflib.get_close_matches(name, known, n=1)
        extra = f' (did you mean {hint[0]}?)' if hint else ''
        raise ConfigError(f'unknown scenario {name!r}{extra}; known: {", ".join(known)}')
    return path


def list_scenarios() -> list[tuple[str, str]]:
    """(name, description) of every scenario in ``config/scenarios``, sorted by name."""
    out = []
    for path in sorted((config_dir() / 'scenarios').glob('*.yaml')):
        data = load_yaml(path)
        description = data.get('description', '') if isinstance(data, dict) else ''
        out.append((path.stem, str(description)))
    return out


def load_scenario(name: str, overrides: list[str] | dict[str, Any] | None = None) -> Scenario:
    """
    Load and validate scenario ``name`` with optional overrides.

    Parameters
    ----------
    name
        Scenario name or YAML path.
    overrides
        ``KEY=VALUE`` strings or a mapping of dotted keys; ``vehicle_overrides.*`` keys
        apply to the vehicle file.

    Raises
    ------
    ConfigError
        Unknown scenario, kind or key, or an invalid value; the message names it.

    """
    path = scenario_path(name)
    data = load_yaml(path)
    if not isinstance(data, dict):
        raise ConfigError(f'{path}: a scenario file must be a mapping')
    kind = data.get('kind')
    if kind not in SCENARIO_KINDS:
        raise ConfigError(f'{path}: kind: {kind!r} is not one of {", ".join(SCENARIO_KINDS)}')
    items = _split_overrides(overrides)
    vehicle_items = {k[len('vehicle_overrides.'):]: v for k, v in items.items()
                     if k.startswith('vehicle_overrides.')}
    scenario_items = {k: v for k, v in items.items() if not k.startswith('vehicle_overrides.')}
    config: Any = scenario_class(kind).from_mapping(data, source=str(path))
    if scenario_items:
        config = config.with_overrides(scenario_items, source='--set')
    vehicle = load_vehicle(config.vehicle, overrides=vehicle_items or None)
    return Scenario(name=path.stem, config=config, vehicle=vehicle, path=path,
                    atmosphere=build_atmosphere(config.atmosphere), changes=items)


def _split_overrides(overrides: list[str] | dict[str, Any] | None) -> dict[str, Any]:
    if overrides is None:
        return {}
    if isinstance(overrides, dict):
        return dict(overrides)
    from ..config.params import parse_assignments
    return parse_assignments(list(overrides), '--set')
