"""Checks that can fail, in the report (issue 15): negative controls, the power of sampled methods, fault injection.

The report reads what the run recorded, typed (:class:`verify.core.results.ClaimResult`: each claim's
:attr:`~verify.core.results.ClaimResult.controls`, its ``negative_control`` / ``negative_controls`` entries, and its
:attr:`~verify.core.results.ClaimResult.power`, ``evidence["power"]``) and, when there is one, ``faults.json`` beside ``results.json`` (:mod:`verify.core.faults`); it
never runs them.
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Mapping

from verify.core.results import Results, as_results

__all__ = ["robustness_context", "load_faults", "FAULTS_FILE"]

#: the fault-injection document a report looks for beside ``results.json`` (``make faults``)
FAULTS_FILE = "faults.json"


def load_faults(path: Path) -> dict[str, Any] | None:
    """The fault-injection document at ``path``, or ``None`` (missing, unreadable, not schema 1)."""
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not (isinstance(data, dict) and data.get("kind") == "fault-injection" and data.get("schema") == 1):
        return None
    return data


def _power_rows(results: Results) -> list[dict[str, Any]]:
    return [{"claim": cid, "method": p.method, "samples": p.samples,
             "objects": [{"what": k, "eps": v} for k, v in p.displacements.items()],
             "not_detected_up_to": p.ladder.get("hi")}
            for cid, rec in results.claims.items() for p in rec.power]


def robustness_context(results: Results | Mapping[str, Any], faults: Mapping[str, Any] | None) -> dict[str, Any]:
    """The template's ``robustness`` variable: ``controls`` (per claim: count, kinds, smallest certified margin),
    ``power`` (per sampled method: the smallest detected displacement of each object it tests) and ``faults`` (the
    fault-injection summary, or ``None``). ``results`` is the typed document (a parsed one is read partially)."""
    results = as_results(results)
    controls = []
    for cid, rec in results.claims.items():
        c = rec.controls
        if c.count:
            controls.append({"claim": cid, **c.to_dict()})
    fdoc = None
    if faults and faults.get("valid"):
        fdoc = {"total": faults.get("total"), "detected": faults.get("detected"), "rate": faults.get("rate"),
                "by_module": sorted((faults.get("by_module") or {}).items()), "survivors": faults.get("survivors") or [],
                "seconds": faults.get("seconds"), "code": faults.get("code_hash"),
                "stop_at_first_deviation": faults.get("stop_at_first_deviation")}
    return {"controls": controls, "power": _power_rows(results), "faults": fdoc,
            "all_passed": all(c["passed"] for c in controls)}
