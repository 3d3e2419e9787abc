# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Sizes and rendering of the figures: :class:`FigureStyle`, the rc settings, and saving.

Figures are built without pyplot (no global state, never shown; the Agg canvas renders them)
under the rc settings of their ``style`` argument (:func:`styled`); :func:`save_figure` writes
PNG and SVG files that a rerun writes again byte for byte.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
import dataclasses
import functools
import inspect
import os
from pathlib import Path
from typing import Any, TypeVar

import matplotlib

matplotlib.use('Agg')

from matplotlib.figure import Figure  # noqa: E402, I100 (after selecting the backend)

from ...core.config.params import Config, param  # noqa: E402

__all__ = ['DEFAULT_STYLE', 'FigureStyle', 'rc_params', 'save_figure', 'styled']


@dataclasses.dataclass(frozen=True)
class FigureStyle(Config):
    """Sizes and rendering of the figures."""

    width_in: float = param(11.0, unit='in', minimum=4.0, maximum=40.0,
                            description='Figure width')
    panel_height_in: float = param(1.9, unit='in', minimum=1.0, maximum=10.0,
                                   description='Height of one row of panels')
    header_height_in: float = param(0.8, unit='in', minimum=0.0, maximum=5.0,
                                    description='Height added for the title and the legend')
    dpi: int = param(110, unit='1/in', minimum=30, maximum=600,
                     description='Resolution of the PNG files')
    font_size_pt: float = param(9.0, unit='pt', minimum=4.0, maximum=30.0,
                                description='Base font size')
    line_width_pt: float = param(1.3, unit='pt', minimum=0.2, maximum=10.0,
                                 description='Width of the data lines')
    limit_view_factor: float = param(
        1.5, unit='1', minimum=0.0, maximum=1e6,
        description='A limit is drawn as a line when it lies within this many data spans of '
                    'the data; otherwise it is named in the axis label')


DEFAULT_STYLE = FigureStyle()


def rc_params(style: FigureStyle) -> Any:
    """Matplotlib rc settings of a style (font sizes, line width, grid, SVG id salt)."""
    return {'font.size': style.font_size_pt, 'axes.titlesize': style.font_size_pt,
            'axes.labelsize': style.font_size_pt, 'legend.fontsize': style.font_size_pt,
            'xtick.labelsize': style.font_size_pt - 1, 'ytick.labelsize': style.font_size_pt - 1,
            'lines.linewidth': style.line_width_pt, 'axes.formatter.useoffset': False,
            'axes.grid': True, 'grid.alpha': 0.3, 'svg.hashsalt': 'aeroassist_ros'}


#: A function that builds a figure.
FigureBuilder = TypeVar('FigureBuilder', bound=Callable[..., Figure])


def styled(function: FigureBuilder) -> FigureBuilder:
    """Build the figure under the rc settings of its ``style`` argument."""
    signature = inspect.signature(function)

    @functools.wraps(function)
    def wrapper(*args: Any, **kwargs: Any) -> Figure:
        bound = signature.bind(*args, **kwargs)
        bound.apply_defaults()
        with matplotlib.rc_context(rc_params(bound.arguments.get('style', DEFAULT_STYLE))):
            return function(*args, **kwargs)
    return wrapper  # type: ignore[return-value]


def save_figure(fig: Figure, directory: str | os.PathLike[str], stem: str,
                formats: Sequence[str] = ('png', 'svg')) -> list[Path]:
    """
    Write ``fig`` as ``<directory>/<stem>.<format>`` for each format; return the paths.

    SVG files carry no date and a fixed id salt, so a rerun writes the same file.
    """
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    paths = []
    for fmt in formats:
        path = directory / f'{stem}.{fmt}'
        metadata = {'Date': None} if fmt == 'svg' else None
        with matplotlib.rc_context(rc_params(DEFAULT_STYLE)):
            fig.savefig(path, format=fmt, metadata=metadata)
        paths.append(path)
    return paths
