"""``assembly-run prepare``: the peg-in-hole preparatory trials and their dataset.

Modules, one concept each: :mod:`~snapfit.prepare.elements` (the five task elements as plain
states), :mod:`~snapfit.prepare.recipes` (how each contact state is reached),
:mod:`~snapfit.prepare.trial` (one trial, as a worker runs it),
:mod:`~snapfit.prepare.session` (the rounds from S0 outwards),
:mod:`~snapfit.prepare.dataset` (the JSON-lines format, docs/peg_dataset.md),
:mod:`~snapfit.prepare.report` and :mod:`~snapfit.prepare.command` (the CLI).
"""
