"""Sweeps: many seeded episodes of one task, on local processes or a Dask cluster, each run's
summary stored as it finishes, then a report (``report.json``, ``report.md``, plots).

Modules, one concept each: :mod:`~snapfit.sweep.vary` (``--vary`` overrides),
:mod:`~snapfit.sweep.job` (one seed as a worker runs it), :mod:`~snapfit.sweep.pool` and
:mod:`~snapfit.sweep.cluster` (where the seeds run), :mod:`~snapfit.sweep.folder` (the
sweep's folder, for resuming), :mod:`~snapfit.sweep.given_folder` (a folder given as a
sweep's, checked), :mod:`~snapfit.sweep.figures` (the aggregate figures),
:mod:`~snapfit.sweep.report_md` and :mod:`~snapfit.sweep.plots` (the report),
:mod:`~snapfit.sweep.progress` (the bar), :mod:`~snapfit.sweep.session` (all of it in order).
"""
