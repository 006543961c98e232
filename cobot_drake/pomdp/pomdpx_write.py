"""Write a POMDP as a flat (one state variable) POMDPX file."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from .model import POMDP
from .model_text import check_writable_names, fmt_number, table_rows


def write_pomdpx(model: POMDP, path) -> None:
    """Write ``model`` as a flat (one state variable) POMDPX file; reading it back gives identical
    arrays. Names with whitespace, or the wildcards ``*`` and ``-``, are refused (ModelError)."""
    check_writable_names(model, "POMDPX", "", reserved=("*", "-", "null", "uniform", "identity"))
    path = Path(path)
    root = ET.Element("pomdpx", version="0.1", id=model.name)
    ET.SubElement(root, "Description").text = f"{model.name}, written by cobot_drake"
    ET.SubElement(root, "Discount").text = fmt_number(model.discount)
    var = ET.SubElement(root, "Variable")
    sv = ET.SubElement(var, "StateVar", vnamePrev="state_0", vnameCurr="state_1",
                       fullyObs="true" if model.fully_observable else "false")
    ET.SubElement(sv, "ValueEnum").text = " ".join(model.states)
    if not model.fully_observable:
        ov = ET.SubElement(var, "ObsVar", vname="obs")
        ET.SubElement(ov, "ValueEnum").text = " ".join(model.observations)
    av = ET.SubElement(var, "ActionVar", vname="action")
    ET.SubElement(av, "ValueEnum").text = " ".join(model.actions)
    ET.SubElement(var, "RewardVar", vname="reward")

    def cond(parent_el, var_name, parents, entries):
        cp = ET.SubElement(parent_el, "CondProb")
        ET.SubElement(cp, "Var").text = var_name
        ET.SubElement(cp, "Parent").text = parents
        param = ET.SubElement(cp, "Parameter", type="TBL")
        for inst, table in entries:
            e = ET.SubElement(param, "Entry")
            ET.SubElement(e, "Instance").text = inst
            ET.SubElement(e, "ProbTable").text = "\n" + table + "\n"

    cond(ET.SubElement(root, "InitialStateBelief"), "state_0", "null", [("-", table_rows(model.initial_belief[None]))])
    cond(ET.SubElement(root, "StateTransitionFunction"), "state_1", "action state_0",
         [(f"{a} - -", table_rows(model.T[i])) for i, a in enumerate(model.actions)])
    if not model.fully_observable:
        cond(ET.SubElement(root, "ObsFunction"), "obs", "action state_1",
             [(f"{a} - -", table_rows(model.O[i])) for i, a in enumerate(model.actions)])

    rf = ET.SubElement(root, "RewardFunction")
    fn = ET.SubElement(rf, "Func")
    ET.SubElement(fn, "Var").text = "reward"
    R = model.R
    if np.all(R == R[:, :, :1]):  # R(s, a)
        parents, tables = "action state_0", [(f"{a} -", table_rows(R[i, :, 0][None])) for i, a in enumerate(model.actions)]
    elif np.all(R == R[:, :1, :]):  # R(a, s')
        parents, tables = "action state_1", [(f"{a} -", table_rows(R[i, 0, :][None])) for i, a in enumerate(model.actions)]
    else:
        parents, tables = "action state_0 state_1", [(f"{a} - -", table_rows(R[i])) for i, a in enumerate(model.actions)]
    ET.SubElement(fn, "Parent").text = parents
    param = ET.SubElement(fn, "Parameter", type="TBL")
    for inst, table in tables:
        e = ET.SubElement(param, "Entry")
        ET.SubElement(e, "Instance").text = inst
        ET.SubElement(e, "ValueTable").text = table

    ET.indent(root)
    path.write_text('<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n")
