"""Discrete POMDP engine: models (dense, and sparse for the offline solver), POMDPX I/O, Bayes
filter, value iteration, DESPOT, POMCP and an HSVI-style offline solver. Pure Python + numpy, with
numba-compiled kernels (no pydrake)."""

from .belief import ImpossibleObservation, Recovery, update
from .despot import DESPOT, DESPOTConfig
from .evaluate import evaluate
from .mdp import MDPSolution, value_iteration
from .model import POMDP, ModelError
from .offline import AlphaVectorPolicy, OfflineSolution, solve
from .planners import PLANNERS, make_planner
from .planning import ParticleBelief, PlanResult, SearchStats
from .pomcp import POMCP, POMCPConfig
from .cassandra import CassandraError, read_cassandra, write_cassandra
from .files import read_model
from .pomdpx import POMDPXError, read_pomdpx
from .pomdpx_write import write_pomdpx
from .sparse import SparsePOMDP

__all__ = [
    "AlphaVectorPolicy", "CassandraError", "DESPOT", "DESPOTConfig", "ImpossibleObservation", "MDPSolution", "ModelError",
    "OfflineSolution", "PLANNERS", "POMCP", "POMCPConfig", "POMDP", "POMDPXError", "ParticleBelief", "PlanResult",
    "Recovery", "SearchStats", "SparsePOMDP", "evaluate", "make_planner", "read_cassandra", "read_model",
    "read_pomdpx", "solve", "update", "value_iteration",
    "write_cassandra", "write_pomdpx",
]
