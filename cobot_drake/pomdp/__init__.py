"""Discrete POMDP engine: models (dense, and sparse for the offline solver), POMDPX I/O, Bayes
filter, value iteration, DESPOT, POMCP and an HSVI-style offline solver. Pure Python + numpy, with
numba-compiled kernels (no pydrake)."""

from .evaluate import evaluate  # (a name of a module of its own too: bound now, so the module never shadows it)

# every other name is loaded from its module on first use, so importing one light module of the
# engine (the planner registry, the model) does not load the numba-compiled planners
_WHERE = {
    "AlphaVectorPolicy": "offline", "CassandraError": "cassandra", "DESPOT": "despot", "DESPOTConfig": "despot",
    "ImpossibleObservation": "belief", "MDPSolution": "mdp", "ModelError": "model", "OfflineSolution":
    "offline", "PLANNERS": "planners", "POMCP": "pomcp", "POMCPConfig": "pomcp", "POMDP": "model",
    "POMDPXError": "pomdpx", "ParticleBelief": "planning", "PlanResult": "planning", "Recovery": "belief",
    "SearchStats": "planning", "SparsePOMDP": "sparse", "make_planner": "planners",
    "read_cassandra": "cassandra", "read_model": "files", "read_pomdpx": "pomdpx", "solve": "offline", "update":
    "belief", "value_iteration": "mdp", "write_cassandra": "cassandra", "write_pomdpx": "pomdpx_write",
}


__all__ = [
    "AlphaVectorPolicy", "CassandraError", "DESPOT", "DESPOTConfig", "ImpossibleObservation", "MDPSolution", "ModelError",
    "OfflineSolution", "PLANNERS", "POMCP", "POMCPConfig", "POMDP", "POMDPXError", "ParticleBelief", "PlanResult",
    "Recovery", "SearchStats", "SparsePOMDP", "evaluate", "make_planner", "read_cassandra", "read_model",
    "read_pomdpx", "solve", "update", "value_iteration",
    "write_cassandra", "write_pomdpx",
]


def __getattr__(name: str):
    if name in _WHERE:
        import importlib
        value = getattr(importlib.import_module(f".{_WHERE[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(__all__)
