# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Declared, validated configuration values.

Every tunable value of the package is declared exactly once, as a field of a frozen dataclass that
derives from :class:`Config`, with :func:`param` giving its default, unit, range and description::

    @dataclasses.dataclass(frozen=True)
    class Propulsion(Config):
        specific_impulse_s: float = param(400.0, unit='s', minimum=1.0,
                                          description='Vacuum specific impulse')

The declaration is the single source for validation (done once, on construction), for YAML files
(nested mappings, :meth:`Config.from_mapping`), for command-line overrides (``KEY=VALUE`` with a
dotted key, :meth:`Config.with_overrides`) and for ROS parameter descriptors (the ROS layer reads
:meth:`Config.declarations`). Values are SI unless the field name carries another unit
(``delta_i_deg``).
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
import dataclasses
import difflib
import json
import math
from pathlib import Path
import re
import typing
from typing import Any, ClassVar, TypeVar

import yaml

__all__ = ['Config', 'ConfigError', 'Param', 'dotted_keys', 'flat_items', 'format_assignments',
           'load_yaml', 'param', 'parse_assignments', 'parse_yaml', 'same_as']

C = TypeVar('C', bound='Config')


class ConfigError(ValueError):
    """
    A configuration value is missing, unknown, of the wrong type or out of range.

    The message names the source (file or command line), the dotted key and the reason.
    """


@dataclasses.dataclass(frozen=True)
class Param:
    """
    Declaration of one scalar or fixed-length vector configuration value.

    Parameters
    ----------
    name
        Dotted key of the value (``propulsion.specific_impulse_s``); filled in by :class:`Config`.
    kind
        Python type of the value: ``float``, ``int``, ``bool``, ``str`` or ``tuple`` (a vector of
        floats of length ``length``).
    default
        Default value, already in SI (or in the unit the name states).
    unit
        Unit symbol (``'m'``, ``'kg m^2'``, ``'rad'``, ``'1'`` for dimensionless).
    description
        One sentence for documentation, ``--help`` and ROS parameter descriptors.
    minimum, maximum
        Inclusive bounds for numbers (each element of a vector), or None.
    choices
        Allowed values for strings, or None.
    length
        Length of a vector value.

    """

    name: str
    kind: type
    default: Any
    unit: str
    description: str
    minimum: float | None = None
    maximum: float | None = None
    choices: tuple[str, ...] | None = None
    length: int | None = None

    def coerce(self, value: Any) -> Any:
        """Return ``value`` converted to :attr:`kind`, or raise ConfigError with the reason."""
        if self.kind is bool:
            if isinstance(value, bool):
                return value
            raise ConfigError(f'{self.name}: expected true or false, got {value!r}')
        if self.kind is str:
            if not isinstance(value, str):
                raise ConfigError(f'{self.name}: expected a string, got {value!r}')
            if self.choices is not None and value not in self.choices:
                raise ConfigError(
                    f'{self.name}: {value!r} is not one of {", ".join(self.choices)}')
            return value
        if self.kind is tuple:
            if isinstance(value, (str, bytes)) or not hasattr(value, '__len__'):
                raise ConfigError(
                    f'{self.name}: expected a list of {self.length} numbers, got {value!r}')
            if self.length is not None and len(value) != self.length:
                raise ConfigError(
                    f'{self.name}: expected {self.length} numbers, got {len(value)}')
            return tuple(self._number(v, float) for v in value)
        return self._number(value, self.kind)

    def _number(self, value: Any, kind: type) -> Any:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f'{self.name}: expected a number [{self.unit}], got {value!r}')
        if kind is int and float(value) != int(value):
            raise ConfigError(f'{self.name}: expected an integer, got {value!r}')
        number = kind(value)
        if not math.isfinite(number):
            raise ConfigError(f'{self.name}: must be finite, got {value!r}')
        if self.minimum is not None and number < self.minimum:
            raise ConfigError(
                f'{self.name}: {value!r} is below the minimum {self.minimum} [{self.unit}]')
        if self.maximum is not None and number > self.maximum:
            raise ConfigError(
                f'{self.name}: {value!r} is above the maximum {self.maximum} [{self.unit}]')
        return number

    def range_text(self) -> str:
        """Human-readable range, e.g. ``[0, 1]``, ``>= 1`` or ``one of a, b``."""
        if self.choices:
            return 'one of ' + ', '.join(self.choices)
        if self.minimum is not None and self.maximum is not None:
            return f'[{self.minimum:g}, {self.maximum:g}]'
        if self.minimum is not None:
            return f'>= {self.minimum:g}'
        if self.maximum is not None:
            return f'<= {self.maximum:g}'
        return 'any'


def param(default: Any, *, unit: str, description: str, minimum: float | None = None,
          maximum: float | None = None, choices: tuple[str, ...] | None = None,
          length: int | None = None) -> Any:
    """Declare a :class:`Config` field: default, unit, range, description (see :class:`Param`)."""
    meta = {'param': {'unit': unit, 'description': description, 'minimum': minimum,
                      'maximum': maximum, 'choices': choices, 'length': length}}
    if isinstance(default, (list, tuple)):
        frozen = tuple(float(v) for v in default)
        return dataclasses.field(default_factory=lambda: frozen, metadata=meta)
    return dataclasses.field(default=default, metadata=meta)


def same_as(section: type, name: str) -> Any:
    """
    Declare a field as the same value as field ``name`` of ``section`` (another :class:`Config`).

    The default, unit, range and description are those of the one declaration, so a value that
    two sections both need (an optimal scenario's inverse step and an inverse problem's) is
    declared once and can never disagree.
    """
    fields = {f.name: f for f in dataclasses.fields(section)}
    if name not in fields or 'param' not in fields[name].metadata:
        raise TypeError(f'{section.__name__} declares no value {name!r}')
    field = fields[name]
    if field.default_factory is not dataclasses.MISSING:
        return dataclasses.field(default_factory=field.default_factory, metadata=field.metadata)
    return dataclasses.field(default=field.default, metadata=field.metadata)


class Config:
    """
    Base of the frozen configuration dataclasses; see the module docstring.

    A field is either a declared value (:func:`param`) or a nested :class:`Config` section (its
    default given with ``dataclasses.field(default_factory=Section)``). Construction validates
    every declared value, so an existing object is always valid.
    """

    #: Set by subclasses that are loaded from files: what the mapping describes (for messages).
    KIND: ClassVar[str] = 'configuration'

    def __post_init__(self) -> None:
        for field, declared in self._fields():
            value = getattr(self, field.name)
            if declared is None:
                continue
            object.__setattr__(self, field.name, declared.coerce(value))
        self.check()

    def check(self) -> None:
        """Cross-field checks of a subclass; raise ConfigError naming the fields."""

    # -- declarations -------------------------------------------------------------------------

    @classmethod
    def _fields(cls) -> Iterator[tuple[dataclasses.Field, Param | None]]:
        hints = typing.get_type_hints(cls)
        for field in dataclasses.fields(cls):  # type: ignore[arg-type]
            spec = field.metadata.get('param')
            if spec is None:
                yield field, None
                continue
            kind = _kind_of(hints[field.name])
            default = (field.default if field.default is not dataclasses.MISSING
                       else field.default_factory())  # type: ignore[misc,operator]
            yield field, Param(name=field.name, kind=kind, default=default, **spec)

    @classmethod
    def _section_type(cls, name: str) -> type[Config] | None:
        hint = typing.get_type_hints(cls)[name]
        return hint if isinstance(hint, type) and issubclass(hint, Config) else None

    @classmethod
    def declarations(cls, prefix: str = '') -> list[Param]:
        """All declared values, depth first, with dotted names (``section.field``)."""
        out: list[Param] = []
        for field, declared in cls._fields():
            if declared is not None:
                out.append(dataclasses.replace(declared, name=prefix + field.name))
                continue
            section = cls._section_type(field.name)
            if section is None:
                raise TypeError(f'{cls.__name__}.{field.name} is neither a param nor a section')
            out.extend(section.declarations(prefix + field.name + '.'))
        return out

    # -- construction -------------------------------------------------------------------------

    @classmethod
    def from_mapping(cls: type[C], mapping: Mapping[str, Any] | None, source: str = '',
                     _path: str = '') -> C:
        """
        Build from a nested mapping (e.g. parsed YAML); absent keys take their defaults.

        Raises
        ------
        ConfigError
            For an unknown key (with the closest known one), a wrong type or an out-of-range
            value; the message starts with ``source`` and names the dotted key.

        """
        mapping = {} if mapping is None else mapping
        where = f'{source}: ' if source else ''
        if not isinstance(mapping, Mapping):
            raise ConfigError(f'{where}{_path or cls.KIND}: expected a mapping, got {mapping!r}')
        known = {f.name: (f, d) for f, d in cls._fields()}
        for key in mapping:
            if key not in known:
                hint = difflib.get_close_matches(str(key), list(known), n=1)
                extra = f' (did you mean {_path}{hint[0]}?)' if hint else ''
                raise ConfigError(f'{where}unknown key {_path}{key}{extra}')
        kwargs: dict[str, Any] = {}
        for name, (field, declared) in known.items():
            if name not in mapping:
                continue
            value = mapping[name]
            if declared is None:
                section = cls._section_type(name)
                assert section is not None
                kwargs[name] = section.from_mapping(value, source, f'{_path}{name}.')
            else:
                kwargs[name] = value
        try:
            return cls(**kwargs)
        except ConfigError as error:
            raise ConfigError(f'{where}{_path}{error}') from None

    @classmethod
    def from_yaml(cls: type[C], path: str | Path, key: str | None = None) -> C:
        """Load from a YAML file (optionally its top-level ``key``), naming the file in errors."""
        data = load_yaml(path)
        if key is not None:
            data = data.get(key) if isinstance(data, Mapping) else None
        return cls.from_mapping(data, source=str(path))

    def to_mapping(self) -> dict[str, Any]:
        """Nested plain-Python mapping of all values (the inverse of :meth:`from_mapping`)."""
        out: dict[str, Any] = {}
        for field, declared in self._fields():
            value = getattr(self, field.name)
            out[field.name] = value.to_mapping() if declared is None else (
                list(value) if isinstance(value, tuple) else value)
        return out

    def flat(self) -> dict[str, Any]:
        """Flat mapping of dotted keys to values."""
        return dict(flat_items(self.to_mapping()))

    def with_overrides(self: C, overrides: Mapping[str, Any] | list[str],
                       source: str = 'override') -> C:
        """
        Copy with dotted-key overrides, given as a mapping or as ``KEY=VALUE`` strings.

        String values are parsed as YAML scalars (``1e3``, ``true``, ``[0, 1, 2]``).
        """
        items = parse_assignments(overrides, source) if isinstance(overrides, list) else dict(
            overrides)
        nested = self.to_mapping()
        for key, value in items.items():
            node: Any = nested
            parts = key.split('.')
            for part in parts[:-1]:
                if not isinstance(node.get(part), dict):
                    raise ConfigError(f'{source}: unknown key {key}')
                node = node[part]
            if parts[-1] not in node:
                known = [p.name for p in self.declarations()]
                hint = difflib.get_close_matches(key, known, n=1)
                extra = f' (did you mean {hint[0]}?)' if hint else ''
                raise ConfigError(f'{source}: unknown key {key}{extra}')
            node[parts[-1]] = value
        return type(self).from_mapping(nested, source)


def _kind_of(hint: Any) -> type:
    origin = typing.get_origin(hint)
    if origin is tuple:
        return tuple
    if hint in (float, int, bool, str):
        return hint
    raise TypeError(f'unsupported configuration type {hint!r}')


def flat_items(mapping: Mapping[str, Any], prefix: str = '') -> Iterator[tuple[str, Any]]:
    """Yield (dotted key, value) of a nested mapping, sections first-to-last as they stand."""
    for key, value in mapping.items():
        if isinstance(value, Mapping):
            yield from flat_items(value, f'{prefix}{key}.')
        else:
            yield prefix + key, value


def parse_assignments(items: list[str], source: str) -> dict[str, Any]:
    """
    Parse ``KEY=VALUE`` strings (``--set`` arguments) into a mapping of dotted keys to values.

    Values are read as YAML 1.2 scalars or flow collections (``1e4`` is a float, ``[1, 2]`` a
    list, an empty value the empty string); ``source`` names the origin in error messages.
    """
    out: dict[str, Any] = {}
    for item in items:
        key, sep, text = item.partition('=')
        if not sep or not key.strip():
            raise ConfigError(f'{source}: expected KEY=VALUE, got {item!r}')
        try:
            out[key.strip()] = parse_yaml(text) if text.strip() else ''
        except yaml.YAMLError as error:
            raise ConfigError(f'{source}: {key}: cannot parse {text!r}: {error}') from None
    return out


def format_assignments(values: Mapping[str, Any]) -> list[str]:
    """
    Return ``KEY=VALUE`` strings of a mapping of dotted keys: the inverse of parse_assignments.

    Each value is written so that :func:`parse_assignments` reads it back equal: a string
    bare when YAML reads it as that string (``vehicle=reference_spacecraft_rarefied``), else
    quoted; numbers, booleans and lists in YAML flow form (``inverse.step_s=0.05``,
    ``trim=false``).
    """
    out = []
    for key, value in values.items():
        if isinstance(value, str):
            try:
                bare = parse_yaml(value) == value if value.strip() else value == ''
            except yaml.YAMLError:
                bare = False
            text = value if bare else json.dumps(value)
        elif isinstance(value, bool):
            text = 'true' if value else 'false'
        elif isinstance(value, (int, float)):
            text = repr(value)
        else:
            text = json.dumps(value)
        out.append(f'{key}={text}')
    return out


def dotted_keys(*sections: Mapping[str, Any] | None, source: str = 'changes') -> dict[str, Any]:
    """
    Merge nested mappings of values into one mapping of dotted keys.

    ``{'inverse': {'step_s': 0.05}}`` and ``{'inverse.step_s': 0.05}`` both give
    ``{'inverse.step_s': 0.05}``; a mapping is a section (no declared value is a mapping), any
    other value a leaf. Later mappings win. A key that is not a non-empty string raises
    ConfigError naming ``source``.
    """
    out: dict[str, Any] = {}

    def walk(mapping: Mapping[str, Any], prefix: str) -> None:
        for key, value in mapping.items():
            if not isinstance(key, str) or not key.strip('.'):
                raise ConfigError(f'{source}: a key must be a non-empty string, got {key!r}')
            if isinstance(value, Mapping):
                walk(value, f'{prefix}{key}.')
            else:
                out[prefix + key] = value
    for section in sections:
        if section is None:
            continue
        if not isinstance(section, Mapping):
            raise ConfigError(f'{source}: expected a mapping of values, got {section!r}')
        walk(section, '')
    return out


class _Loader(yaml.SafeLoader):
    """YAML 1.2 numbers: PyYAML's YAML 1.1 resolver reads ``1e4`` as a string."""


_Loader.add_implicit_resolver(
    'tag:yaml.org,2002:float',
    re.compile(r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
                |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
                |\.[0-9_]+(?:[eE][-+][0-9]+)?
                |[-+]?\.(?:inf|Inf|INF)
                |\.(?:nan|NaN|NAN))$""", re.X),
    list('-+0123456789.'))


def parse_yaml(text: str) -> Any:
    """Parse YAML text with YAML 1.2 number rules (``1e4`` is a float)."""
    return yaml.load(text, Loader=_Loader)  # noqa: S506 (a SafeLoader subclass)


def load_yaml(path: str | Path) -> Any:
    """Parse a YAML file; a missing or malformed file raises ConfigError naming it."""
    path = Path(path)
    try:
        text = path.read_text(encoding='utf-8')
    except OSError as error:
        raise ConfigError(f'{path}: cannot read: {error.strerror}') from None
    try:
        return parse_yaml(text)
    except yaml.YAMLError as error:
        raise ConfigError(f'{path}: not valid YAML: {error}') from None
