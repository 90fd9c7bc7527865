"""snapfit: the wiring layer. The ``assembly-run`` CLI and the library entry points."""

from snapfit.runner import RunReport, compile_for_scene, run_episode, write_outputs

__all__ = ["RunReport", "compile_for_scene", "run_episode", "write_outputs"]
