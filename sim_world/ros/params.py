"""Moved to swarm_contracts.ros.params (issue 14): the old path is an alias of the new module."""

import sys

import swarm_contracts.ros.params as _moved

sys.modules[__name__] = _moved
