# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Analysis of runs and bags without ROS: run data, figures and reports.

Modules, from the bottom up (each imports only those above it):

* :mod:`.series`: :class:`~.series.Series` (named, unit-tagged time series), unit conversion,
  display symbols, and :class:`~.series.AnalysisError`;
* :mod:`.loading`: reading runs from disk (run directories, ``histories.npz``, plan folders,
  bags through :mod:`aeroassist_ros.bags.histories`) and finding them in a folder;
* :mod:`.derived`: physics recomputed from recorded states (the run's atmosphere, L/D from
  the model and from the motion, (L/D)max), with the core's models and equations;
* :mod:`.run_data`: :class:`~.run_data.RunData`, the data of one run with unit-tagged
  accessors (recorded histories, else :mod:`.derived`);
* :mod:`.catalog`: the paper's figures (the figure of each scenario, captions, file stems);
* :mod:`.checks`: the checks of a run and their tolerances (:class:`~.checks.ReportConfig`);
* :mod:`.comparison`: a run beside the paper and beside another run;
* :mod:`.figures`: the figures (a package, one module per family of figures);
* :mod:`.report`: the Markdown report with its figures;
* :mod:`.gallery`: the README's figures regenerated from core-only runs.

Nothing under this package imports rclpy or message packages; bags are decoded from the message
definitions stored in them.
"""
