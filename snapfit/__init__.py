"""snapfit: the wiring layer that joins ``dsl``, ``solver``, ``runtime`` and ``sim``.

Its modules: ``snapfit.api`` (build, run and save tasks in Python; see docs/api.md),
``snapfit.cli`` (the ``assembly-run`` command), ``snapfit.runner`` (compile for a scene,
run an episode, write a run folder). Nothing is imported here, so ``assembly-run check``
does not pay for CasADi and MuJoCo.
"""

__all__ = ["api", "cli", "runner"]
