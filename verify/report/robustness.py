"""Checks that can fail, in the report (issue 15): negative controls, the power of sampled methods, fault injection.

The report reads what the run recorded (each claim's ``negative_control`` / ``negative_controls`` entries and its
``evidence["power"]``) and, when there is one, ``faults.json`` beside ``results.json`` (:mod:`verify.core.faults`); it
never runs them.
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Mapping

from verify.prover.record import collect_controls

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


def _power_rows(claims: Mapping[str, Any]) -> list[dict[str, Any]]:
    rows = []
    for cid, rec in claims.items():
        for method, entry in ((rec.get("evidence") or {}).get("power") or {}).items():
            if not isinstance(entry, Mapping):
                continue
            objects = [(k, v) for k, v in entry.items()
                       if k not in ("samples", "seconds", "ladder", "meaning") and (v is None or isinstance(v, (int, float)))
                       and not isinstance(v, bool)]
            hi = (entry.get("ladder") or {}).get("hi")
            rows.append({"claim": cid, "method": method, "samples": entry.get("samples"),
                         "objects": [{"what": k, "eps": v} for k, v in objects], "not_detected_up_to": hi})
    return rows


def robustness_context(results: Mapping[str, Any], faults: Mapping[str, Any] | None) -> dict[str, Any]:
    """The template's ``robustness`` variable: ``controls`` (per claim: count, kinds, smallest certified margin),
    ``power`` (per sampled method: the smallest detected displacement of each object it tests) and ``faults`` (the
    fault-injection summary, or ``None``)."""
    claims = results.get("claims") or {}
    controls = []
    for cid, rec in claims.items():
        c = collect_controls(rec.get("evidence") or {})
        if c["count"]:
            controls.append({"claim": cid, **c})
    fdoc = None
    if faults and faults.get("valid"):
        fdoc = {"total": faults.get("total"), "detected": faults.get("detected"), "rate": faults.get("rate"),
                "by_module": sorted((faults.get("by_module") or {}).items()), "survivors": faults.get("survivors") or [],
                "seconds": faults.get("seconds"), "code": faults.get("code_hash"),
                "stop_at_first_deviation": faults.get("stop_at_first_deviation")}
    return {"controls": controls, "power": _power_rows(claims), "faults": fdoc,
            "all_passed": all(c["passed"] for c in controls)}
