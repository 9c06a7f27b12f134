"""The paper's witnesses re-evaluated from their printed fields (issue 28, item 6: reproducible from the page).

Each reproducer takes a proven witness record as ``results.json`` holds it (and the report prints it) and the run's
parameters, re-evaluates the counterexample from its exact fields alone, and says what does not give the figure the
record quotes (:data:`verify.core.reproduce.REPRODUCIBILITY_RULE`, judged at the end of every run):

* ``reply-bound-witness`` (universal-surface, partition-ocp, proposition-1): the evader's committed line from
  ``(x, y)`` along ``(u_x, u_y)`` at ``speed``; its potential bound (:func:`~verify.paper.certify.reply.
  float_line_bound`, the function the record's figure came from) is the quoted ``potential_bound_float`` and lies
  above the claimed value it refutes, as does the proven ``t_max``;
* ``arb-witness`` (lemma-10, theorem-5): ``F`` of Eq. (A.2) at ``(x, y)`` is the quoted enclosure of the sign
  condition (``F`` for ``F > 0``, ``-F`` for ``F < 0``), to float accuracy.
"""
from __future__ import annotations

import math
import re
from fractions import Fraction
from typing import Any, Mapping

import numpy as np

from verify.core import REGISTRY
from verify.paper.certify.reply import float_line_bound
from verify.paper.game import Partition
from verify.paper.game.surfaces import quartic_value

__all__ = ["line_witness_reproduces", "quartic_witness_reproduces", "REL_TOL"]

#: the relative agreement a re-evaluation must reach: the same float function of the same floats gives the same
#: number; the margin covers a different libm's last bits
REL_TOL = 1e-9

_LEAD = re.compile(r"\[?\s*(-?[\d.]+(?:e[+-]?\d+)?)(?:\s*\+/-\s*([\d.]+(?:e[+-]?\d+)?))?")


def _upper(text: str) -> float:
    """The upper end of a printed number or Arb ball (``3.75``, ``[4.267 +/- 3.7e-12]``)."""
    m = _LEAD.match(str(text).strip())
    if not m:
        raise ValueError(f"not a number or ball: {text!r}")
    return float(m.group(1)) + float(m.group(2) or 0.0)


def _f(record: Mapping[str, Any], name: str) -> float:
    return float(Fraction(record["witness"][name]))


@REGISTRY.add_reproducer("reply-bound-witness")
def line_witness_reproduces(record: Mapping[str, Any], params: Any) -> str | None:
    """The committed line's potential bound from the printed fields against the quoted one and the claimed value."""
    E0, u = (_f(record, "x"), _f(record, "y")), (_f(record, "u_x"), _f(record, "u_y"))
    bound = float_line_bound(params.l, params.b, params.Vp_max, _f(record, "speed"), E0, u)
    quoted = float(record["potential_bound_float"])
    if not math.isclose(bound, quoted, rel_tol=REL_TOL):
        return f"the printed line gives the potential bound {bound!r}, the record quotes {quoted!r}"
    claimed = _upper(record["claimed_value"])
    if not (bound > claimed and float(Fraction(record["t_max"])) > claimed):
        return f"the bound {bound!r} or t_max {record['t_max']} is not above the claimed value {claimed!r}"
    return None


@REGISTRY.add_reproducer("arb-witness")
def quartic_witness_reproduces(record: Mapping[str, Any], params: Any) -> str | None:
    """F of Eq. (A.2) at the printed state against the quoted enclosure of its sign condition."""
    cond = next(((k, v) for k, v in (record.get("conditions") or {}).items() if k.startswith("F(r, phi)")), None)
    if cond is None:
        return "no sign condition of F(r, phi) is quoted"
    name, value = cond
    x, y = _f(record, "x"), _f(record, "y")
    F = float(quartic_value(Partition.from_params(params).surfaces, np.hypot(x, y), np.arctan2(x, y)))
    margin = F if "> 0" in name else -F
    quoted = _upper(value["enclosure"]) if isinstance(value, Mapping) else float("nan")
    if not (margin > 0 and math.isclose(margin, quoted, rel_tol=REL_TOL, abs_tol=1e-15)):
        return f"F at the printed state gives the margin {margin!r} for {name!r}, the record quotes {quoted!r}"
    return None
