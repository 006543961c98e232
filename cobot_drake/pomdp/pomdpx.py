"""Read POMDPX (the XML format of APPL/SARSOP and DESPOT); :mod:`.pomdpx_write` writes it, :mod:`.files`
reads any model file (POMDPX or Cassandra ``.pomdp``, :mod:`.cassandra`).

Reading supports TBL parameters with ``-`` (enumerate) and ``*`` (same for all) wildcards, the
``identity`` and ``uniform`` shorthands, ``NumValues`` or ``ValueEnum`` variables, fully observed
state variables, and several state variables: a factored model is flattened to its joint state
space (first variable most significant; joint names join the values with ``|``).
"""

from __future__ import annotations

import logging
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Sequence

import numpy as np

from .model import POMDP, ROW_TOLERANCE, check_model_size
from .pomdpx_vars import JOINT_SEPARATOR, POMDPXError, Var, joint_values, parse_numbers, values_of

log = logging.getLogger(__name__)


class _Reader:
    def __init__(self, path: Path, normalize: bool):
        self.path = path
        self.normalize = normalize
        try:
            self.root = ET.parse(path).getroot()
        except ET.ParseError as exc:
            raise POMDPXError(f"{path}: not well-formed XML: {exc}") from None
        except OSError as exc:
            raise POMDPXError(f"{path}: cannot read: {exc.strerror}") from None
        if self.root.tag != "pomdpx":
            raise POMDPXError(f"{path}: root element is <{self.root.tag}>, expected <pomdpx>")
        self._read_variables()

    def where(self, *parts: str) -> str:
        return f"{self.path}: " + "/".join(f"<{p}>" if not p.startswith("'") else p for p in parts)

    # -- variables -------------------------------------------------------------------
    def _read_variables(self) -> None:
        var_el = self.root.find("Variable")
        if var_el is None:
            raise POMDPXError(f"{self.where('pomdpx')}: missing <Variable>")
        self.vars: dict[str, Var] = {}
        self.state_prev: list[Var] = []
        self.state_curr: list[Var] = []
        self.obs_vars: list[Var] = []
        self.action_var: Var | None = None
        self.reward_vars: list[str] = []  # the total reward is the sum of their Funcs
        for el in var_el:
            w = self.where("Variable", el.tag)
            if el.tag == "StateVar":
                prev, curr = el.get("vnamePrev"), el.get("vnameCurr")
                if not prev or not curr:
                    raise POMDPXError(f"{w}: needs vnamePrev and vnameCurr attributes")
                values = values_of(el, "curr", f"{w} '{curr}'")
                fo = (el.get("fullyObs") or "false").strip().lower() == "true"
                k = len(self.state_curr)
                self._add(Var(prev, values, "prev", k, fo), w)
                self._add(Var(curr, values, "curr", k, fo), w)
                self.state_prev.append(self.vars[prev])
                self.state_curr.append(self.vars[curr])
            elif el.tag == "ObsVar":
                name = el.get("vname")
                if not name:
                    raise POMDPXError(f"{w}: needs a vname attribute")
                self._add(Var(name, values_of(el, "obs", f"{w} '{name}'"), "obs"), w)
                self.obs_vars.append(self.vars[name])
            elif el.tag == "ActionVar":
                name = el.get("vname")
                if not name or self.action_var is not None:
                    raise POMDPXError(f"{w}: exactly one <ActionVar> with a vname is supported")
                self._add(Var(name, values_of(el, "action", f"{w} '{name}'"), "action"), w)
                self.action_var = self.vars[name]
            elif el.tag == "RewardVar":
                self.reward_vars.append(el.get("vname"))
            else:
                raise POMDPXError(f"{w}: unknown variable element")
        if not self.state_curr:
            raise POMDPXError(f"{self.where('Variable')}: no <StateVar>")
        if self.action_var is None:
            raise POMDPXError(f"{self.where('Variable')}: no <ActionVar>")

    def _add(self, var: Var, where: str) -> None:
        if var.name in self.vars:
            raise POMDPXError(f"{where}: variable name '{var.name}' used twice")
        self.vars[var.name] = var

    # -- tables ----------------------------------------------------------------------
    def _table(self, elem: ET.Element, where: str, *, with_var: bool) -> tuple[list[Var], np.ndarray, list[Var]]:
        """Parse a CondProb/Func into a dense array over (parents..., vars...)."""
        var_el, par_el = elem.find("Var"), elem.find("Parent")
        if var_el is None or not (var_el.text or "").split():
            raise POMDPXError(f"{where}: missing <Var>")
        out_names = var_el.text.split()
        if not with_var:  # a reward Func names one reward variable, which has no values
            if self.reward_vars and (len(out_names) != 1 or out_names[0] not in self.reward_vars):
                raise POMDPXError(f"{where}: <Var> is '{' '.join(out_names)}', expected one reward variable of "
                                  f"'{' '.join(self.reward_vars)}'")
            out_names = []
        out_vars = [self._var(n, where) for n in out_names]
        parent_names = (par_el.text or "").split() if par_el is not None else []
        if parent_names == ["null"]:
            parent_names = []
        parents = [self._var(n, where) for n in parent_names]
        dims = parents + (out_vars if with_var else [])
        shape = tuple(len(v.values) for v in dims)
        full = np.zeros(shape)
        param = elem.find("Parameter")
        if param is None:
            raise POMDPXError(f"{where}: missing <Parameter>")
        ptype = param.get("type", "TBL")
        if ptype != "TBL":
            raise POMDPXError(f"{where}/<Parameter>: type '{ptype}' is not supported (only TBL)")
        entries = param.findall("Entry")
        if not entries:
            raise POMDPXError(f"{where}/<Parameter>: no <Entry>")
        table_tag = "ProbTable" if with_var else "ValueTable"
        for n, entry in enumerate(entries, start=1):
            ew = f"{where}/<Entry> {n}"
            inst = entry.find("Instance")
            tbl = entry.find(table_tag)
            if inst is None or tbl is None:
                raise POMDPXError(f"{ew}: needs <Instance> and <{table_tag}>")
            tokens = (inst.text or "").split()
            if len(tokens) != len(dims):
                raise POMDPXError(
                    f"{ew}: <Instance> has {len(tokens)} values, expected {len(dims)} "
                    f"({' '.join(v.name for v in dims) or 'none'})"
                )
            index: list = []
            value_shape: list[int] = []
            dash_dims: list[int] = []
            for d, (tok, var) in enumerate(zip(tokens, dims)):
                if tok == "-":
                    index.append(slice(None))
                    value_shape.append(len(var.values))
                    dash_dims.append(d)
                elif tok == "*":
                    index.append(slice(None))
                    value_shape.append(1)
                else:
                    index.append(var.value_index(tok, ew))
            text = (tbl.text or "").strip()
            if text == "uniform":
                if not with_var or tokens[-1] not in ("-", "*"):
                    raise POMDPXError(f"{ew}: 'uniform' needs the last variable as '-' or '*'")
                values = np.full(value_shape, 1.0 / len(dims[-1].values))
            elif text == "identity":
                if len(dash_dims) != 2 or len(set(shape[d] for d in dash_dims)) != 1:
                    raise POMDPXError(f"{ew}: 'identity' needs exactly two '-' variables of the same size")
                m = np.eye(shape[dash_dims[0]])
                values = m.reshape(value_shape)
            else:
                nums = np.array(parse_numbers(text, f"{ew}/<{table_tag}>"))
                expected = int(np.prod([value_shape[i] for i in range(len(value_shape))])) if value_shape else 1
                if nums.size != expected:
                    raise POMDPXError(f"{ew}/<{table_tag}>: has {nums.size} numbers, expected {expected}")
                values = nums.reshape(value_shape) if value_shape else nums[0]
            full[tuple(index)] = values
        return parents, full, out_vars

    def _var(self, name: str, where: str) -> Var:
        if name not in self.vars:
            raise POMDPXError(f"{where}: unknown variable '{name}'")
        return self.vars[name]

    def _check_cond(self, full: np.ndarray, parents: list[Var], out: list[Var], where: str) -> np.ndarray:
        n_out = len(out)
        sums = full.sum(axis=tuple(range(full.ndim - n_out, full.ndim)))
        bad = np.argwhere(np.abs(sums - 1.0) > ROW_TOLERANCE)
        if bad.size:
            for idx in bad:
                label = ", ".join(f"{p.name}={p.values[i]}" for p, i in zip(parents, idx)) or "no parents"
                msg = f"{where}: probabilities for ({label}) sum to {sums[tuple(idx)]:.9g}, not 1"
                if not self.normalize or sums[tuple(idx)] <= 0:
                    raise POMDPXError(msg)
                log.warning("%s; normalized (normalize=True)", msg)
            full = full.copy()
            safe = np.where(sums > 0, sums, 1.0)
            full /= safe.reshape(sums.shape + (1,) * n_out)
        if np.any(full < 0):
            raise POMDPXError(f"{where}: negative probability")
        return full

    @staticmethod
    def _expand(full: np.ndarray, have: list[Var], target: list[Var], where: str) -> np.ndarray:
        """Reorder ``full``'s axes (variables ``have``) into ``target`` order, size-1 where absent."""
        for v in have:
            if v not in target:
                raise POMDPXError(f"{where}: variable '{v.name}' cannot be a parent here")
        order = [have.index(v) for v in target if v in have]
        arr = np.transpose(full, order)
        shape = [len(v.values) if v in have else 1 for v in target]
        return arr.reshape(shape)

    # -- the model -------------------------------------------------------------------
    def sizes(self) -> tuple[int, int, int]:
        """(S, A, Z) of the flattened model."""
        S = int(np.prod([len(v.values) for v in self.state_curr], dtype=object))
        Z = int(np.prod([len(v.values) for v in self.obs_vars] +
                        [len(v.values) for v in self.state_curr if v.fully_observed], dtype=object))
        return S, len(self.action_var.values), Z

    def discount(self) -> float:
        discount_el = self.root.find("Discount")
        if discount_el is None:
            raise POMDPXError(f"{self.where('pomdpx')}: missing <Discount>")
        try:
            return float((discount_el.text or "").strip())
        except ValueError:
            raise POMDPXError(f"{self.where('Discount')}: not a number: {discount_el.text!r}") from None

    def initial_belief(self) -> np.ndarray:
        """The product of the per-variable (or joint) tables over the previous-step variables, flat."""
        prev = self.state_prev
        b0 = np.ones([len(v.values) for v in prev])
        isb = self.root.find("InitialStateBelief")
        if isb is None:
            raise POMDPXError(f"{self.where('pomdpx')}: missing <InitialStateBelief>")
        covered: set[str] = set()
        for i, cp in enumerate(isb.findall("CondProb"), start=1):
            w = self.where("InitialStateBelief", "CondProb") + f" {i}"
            parents, full, out = self._table(cp, w, with_var=True)
            if parents:
                raise POMDPXError(f"{w}: initial belief tables take no parents")
            named_curr = [v.name for v in out if v.kind != "prev"]
            if named_curr:
                raise POMDPXError(f"{w}: initial belief must name previous-step variables, not {named_curr}")
            full = self._check_cond(full, [], out, w)
            b0 = b0 * self._expand(full, out, prev, w)
            covered.update(v.name for v in out)
        missing = [v.name for v in prev if v.name not in covered]
        if missing:
            raise POMDPXError(f"{self.where('InitialStateBelief')}: no table for {missing}")
        return b0.reshape(-1)

    def transition_factors(self) -> list[np.ndarray]:
        """One factor per current state variable j: P(s'_j | its parents), over
        [action] + previous variables + current variables, size 1 where it does not depend (so
        the joint T is their product) and n_j only on the axis of s'_j."""
        prev, curr, act, k = self.state_prev, self.state_curr, self.action_var, len(self.state_curr)
        factors = [None] * k
        stf = self._section("StateTransitionFunction")
        for i, cp in enumerate(stf.findall("CondProb"), start=1):
            w = self.where("StateTransitionFunction", "CondProb") + f" {i}"
            parents, full, out = self._table(cp, w, with_var=True)
            if len(out) != 1 or out[0].kind != "curr":
                raise POMDPXError(f"{w}: <Var> must be one current state variable (vnameCurr)")
            full = self._check_cond(full, parents, out, w)
            target = [act] + prev + [curr[j] if j == out[0].index else None for j in range(k)]
            factor = self._expand_with_gaps(full, parents + out, target, w)
            j = out[0].index
            factors[j] = factor if factors[j] is None else factors[j] * factor
        missing = [v.name for v, f in zip(curr, factors) if f is None]
        if missing:
            raise POMDPXError(f"{self.where('StateTransitionFunction')}: no table for {missing}")
        return factors

    def observation_parts(self) -> tuple[list[np.ndarray], list[tuple[str, ...]], bool]:
        """The observation's factors, each P(its values | a, s') over [action] + current variables
        + [its values] (size 1 where it does not depend): the observation variables' tables, then
        an identity for each fully observed state variable; their value names; whether every
        state variable is fully observed. The joint observation is their product, in this order."""
        act, curr, k = self.action_var, self.state_curr, len(self.state_curr)
        obs_parts: list[np.ndarray] = []
        obs_names: list[tuple[str, ...]] = []
        ofn = self.root.find("ObsFunction")
        if self.obs_vars and ofn is None:
            raise POMDPXError(f"{self.where('pomdpx')}: observation variables but no <ObsFunction>")
        covered = set()
        for i, cp in enumerate(ofn.findall("CondProb") if ofn is not None else [], start=1):
            w = self.where("ObsFunction", "CondProb") + f" {i}"
            parents, full, out = self._table(cp, w, with_var=True)
            if len(out) != 1 or out[0].kind != "obs":
                raise POMDPXError(f"{w}: <Var> must be one observation variable")
            full = self._check_cond(full, parents, out, w)
            obs_parts.append(self._expand(full, parents + out, [act] + curr + out, w))
            obs_names.append(out[0].values)
            covered.add(out[0].name)
        missing = [v.name for v in self.obs_vars if v.name not in covered]
        if missing:
            raise POMDPXError(f"{self.where('ObsFunction')}: no table for {missing}")
        for v in curr:
            if v.fully_observed:
                n = len(v.values)
                shape = [1] + [n if j == v.index else 1 for j in range(k)] + [n]
                obs_parts.append(np.eye(n).reshape(shape))
                obs_names.append(v.values)
        fully_observable = all(v.fully_observed for v in curr) and not self.obs_vars
        return obs_parts, obs_names, fully_observable

    def observation_tables(self) -> tuple[np.ndarray, list[str], bool]:
        """O (A, S, Z): the product of :meth:`observation_parts`; the joint observations' names;
        whether every state variable is fully observed."""
        sizes = [len(v.values) for v in self.state_curr]
        S, A, _ = self.sizes()
        obs_parts, obs_names, fully_observable = self.observation_parts()
        if not obs_parts:
            return np.ones((A, S, 1)), ["none"], fully_observable
        O = np.ones((A, S, 1))
        for part in obs_parts:
            z = part.shape[-1]
            part = np.broadcast_to(part, [A] + sizes + [z]).reshape(A, S, z)
            O = (O[:, :, :, None] * part[:, :, None, :]).reshape(A, S, -1)
        return O, [JOINT_SEPARATOR.join(c) for c in joint_values(obs_names)], fully_observable

    def reward_tables(self) -> list[np.ndarray]:
        """Each reward Func over [action] + previous + current variables (size 1 where it does
        not depend); the reward is their sum."""
        tables = []
        rfn = self.root.find("RewardFunction")
        for i, fn in enumerate(rfn.findall("Func") if rfn is not None else [], start=1):
            w = self.where("RewardFunction", "Func") + f" {i}"
            parents, full, _ = self._table(fn, w, with_var=False)
            tables.append(self._expand(full, parents, [self.action_var] + self.state_prev + self.state_curr, w))
        return tables

    def state_names(self) -> list[str]:
        return [JOINT_SEPARATOR.join(c) for c in joint_values([v.values for v in self.state_curr])]

    def build(self, name: str, terminal_states: Sequence[str]) -> POMDP:
        S, A, Z = self.sizes()
        check_model_size(name, S, A, Z)  # before the joint tables are allocated
        sizes = [len(v.values) for v in self.state_curr]
        discount, b0 = self.discount(), self.initial_belief()
        T = np.ones([A] + sizes + sizes)
        for factor in self.transition_factors():
            T = T * factor
        O, observations, fully_observable = self.observation_tables()
        R = np.zeros([A] + sizes + sizes)
        for table in self.reward_tables():
            R = R + table
        R = np.broadcast_to(R, [A] + sizes + sizes).reshape(A, S, S)
        return POMDP.create(name=name, states=self.state_names(), actions=self.action_var.values,
                            observations=observations, T=T.reshape(A, S, S), O=O, R=R, discount=discount,
                            initial_belief=b0, terminal_states=terminal_states, normalize=self.normalize,
                            fully_observable=fully_observable)

    def _expand_with_gaps(self, full, have, target, where):
        """Like _expand, but ``None`` in target marks a size-1 axis of the joint next state."""
        real = [t for t in target if t is not None]
        arr = self._expand(full, have, real, where)
        shape, it = [], iter(arr.shape)
        for t in target:
            shape.append(next(it) if t is not None else 1)
        return arr.reshape(shape)

    def _section(self, tag: str) -> ET.Element:
        el = self.root.find(tag)
        if el is None:
            raise POMDPXError(f"{self.where('pomdpx')}: missing <{tag}>")
        return el


def read_pomdpx(path, terminal_states: Sequence[str] = (), *, normalize: bool = False, name: str | None = None) -> POMDP:
    """Load a POMDPX file; ``terminal_states`` become absorbing zero-reward states."""
    path = Path(path)
    reader = _Reader(path, normalize)
    return reader.build(name or path.stem, terminal_states)
