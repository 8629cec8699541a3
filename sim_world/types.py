"""Moved to swarm_contracts.types (issue 14): the old path is an alias of the new module."""

import sys

import swarm_contracts.types as _moved

sys.modules[__name__] = _moved
