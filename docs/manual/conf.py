# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""Sphinx configuration of the aeroassist_ros manual (``make docs``; warnings fail the build)."""

import os
from pathlib import Path
import sys

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / '_ext'))
sys.path.insert(0, str(HERE.parents[1]))
os.environ.setdefault('COLUMNS', '99')   # argparse help in the CLI reference: fixed width

project = 'aeroassist_ros'
author = 'aeroassist_ros maintainers'
copyright = '2026, aeroassist_ros maintainers'   # noqa: A001 (the name Sphinx reads)

extensions = ['myst_parser', 'sphinx.ext.autodoc', 'sphinx.ext.napoleon',
              'sphinx.ext.mathjax', 'aeroassist_reference']
source_suffix = {'.md': 'markdown', '.rst': 'restructuredtext'}
exclude_patterns = ['_build']
myst_heading_anchors = 4
myst_enable_extensions = ['dollarmath']
suppress_warnings = ['myst.header']   # moved sections start below the page's top level

autodoc_default_options = {'members': True, 'show-inheritance': False}
autodoc_member_order = 'bysource'
autodoc_typehints = 'description'
autodoc_class_signature = 'separated'
napoleon_google_docstring = False
napoleon_numpy_docstring = True

html_theme = 'alabaster'
html_title = 'aeroassist_ros manual'
html_static_path: list = []
