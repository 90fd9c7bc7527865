"""The YAML ``estimators`` section: one scalar Kalman filter per entry (``dsl.estimators``).

::

    estimators:
      grasp:
        coordinate: z_u              # an uncertainty coordinate of a chain
        process_noise: 0.001 mm      # std of its random walk per control period (Q = ^2)
        measurement_noise: 2 mm/s    # std of the sideways-velocity measurement (R = ^2)
        initial: 0 mm                # the guess before any measurement
        initial_std: 3 mm            # and its std (P(0) = ^2)
        states: [rotate_psi]         # where the filter updates

The key table ``ESTIMATOR_KEYS`` is read here and written by ``dsl.yaml.writer`` (through
its ``SECTIONS``), so one table says the section's keys.
"""

from __future__ import annotations

from typing import Any

from yaml.nodes import MappingNode, Node, ScalarNode

from dsl.estimators import Estimator
from dsl.yaml.reader import Key, Reader
from dsl.yaml.values import names_value, quantity_keys, text_value

# The quantities' keys, dimensions and ranges come from the model's field table.
ESTIMATOR_KEYS = {
    "coordinate": Key("coordinate", text_value),
    **quantity_keys(Estimator),
    "states": Key("states", names_value),
}


# Keys of a state and none of an estimator: an entry with one is a state written below the
# estimators block (the block ends the shipped file), not a mistyped estimator.
_STATE_ONLY = ("constraints", "until", "timeout", "fail_if", "on_failure", "run", "store")


def read_estimator(r: Reader, node: Node, path: str, name: str) -> Any:
    """One entry of ``estimators``: ``NAME: {coordinate: ..., ...}``."""
    if isinstance(node, MappingNode):
        keys = [k.value for k, _ in node.value if isinstance(k, ScalarNode)]
        if any(k in _STATE_ONLY for k in keys) and "coordinate" not in keys:
            raise r.fail(node, f"'{name}' has the keys of a state ({', '.join(keys)}), not "
                         "of an estimator: a state goes under 'states:'", path,
                         "move it up into the states block; the estimators block holds "
                         "only estimators (coordinate, process_noise, ...)")
    return r.section(node, path, f"estimator '{name}'", Estimator, ESTIMATOR_KEYS)


__all__ = ["ESTIMATOR_KEYS", "read_estimator"]
