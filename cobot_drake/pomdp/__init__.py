"""Discrete POMDP engine: models (dense, and sparse for the offline solver), POMDPX I/O, Bayes
filter, value iteration, DESPOT, POMCP and an HSVI-style offline solver. Pure Python + numpy, with
numba-compiled kernels (no pydrake)."""

from .evaluate import evaluate  # (a name of a module of its own too: bound now, so the module never shadows it)

# every other name is loaded from its module on first use, so importing one light module of the
# engine (the planner registry, the model) does not load the numba-compiled planners
_MODULES = {  # module: the names it gives
    "belief": ("BeliefUpdater", "ExactUpdater", "ImpossibleObservation", "Recovery", "update"),
    "cassandra": ("CassandraError", "read_cassandra", "write_cassandra"),
    "despot": ("DESPOT", "DESPOTConfig"),
    "files": ("read_model",),
    "mdp": ("MDPSolution", "value_iteration"),
    "model": ("ModelError", "POMDP"),
    "offline": ("AlphaVectorPolicy", "OfflineSolution", "solve"),
    "planners": ("PLANNERS", "make_planner"),
    "planning": ("ParticleBelief", "ParticleUpdater", "PlanResult", "SearchStats"),
    "pomcp": ("POMCP", "POMCPConfig"),
    "pomdpx": ("POMDPXError", "read_pomdpx"),
    "pomdpx_write": ("write_pomdpx",),
    "sparse": ("SparsePOMDP",),
}
_WHERE = {name: module for module, names in _MODULES.items() for name in names}
__all__ = sorted([*_WHERE, "evaluate"])


def __getattr__(name: str):
    if name in _WHERE:
        import importlib
        value = getattr(importlib.import_module(f".{_WHERE[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(__all__)
