"""``make faults``: this paper's fault catalogue (:mod:`verify.paper.fault_catalogue`, and the faults written blind for
issue 27 in :mod:`verify.paper.fault_catalogue_fresh`, whose rate is reported apart) through the core harness.

``python -m verify.paper.faults [--only ID ...] [--sample K] [--full] [--json PATH] [--jobs N]``; see
:mod:`verify.core.faults` for what a fault, a detection and the report are.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any, Sequence

from verify.core import faults as _harness
from verify.core.faults import Fault, FaultError, apply_fault, copy_tree  # noqa: F401  (the harness's public names)
from verify.core.io import ROOT, run_entry_point
from verify.paper.fault_catalogue import FAULTS as _RAW
from verify.paper.fault_catalogue_fresh import FRESH_FAULTS as _FRESH
from verify.paper.params import DEFAULTS

__all__ = ["SPEC", "FAULTS", "Fault", "FaultError", "apply_fault", "copy_tree", "run_fault", "run_faults", "main"]

#: the paper's faults, run at its example's parameters; this module runs the probe inside each copy
SPEC = _harness.FaultSpec(module=__spec__.name if __spec__ else __name__,   # "__main__" under python -m: its real name
                          faults=_harness.catalogue(_RAW + _FRESH), params=DEFAULTS)   # the fresh set: rated apart
FAULTS = SPEC.faults


def run_fault(fault: Fault | None, **kw: Any) -> dict[str, Any]:
    """:func:`verify.core.faults.run_fault` with this paper's :data:`SPEC`."""
    return _harness.run_fault(fault, SPEC, **kw)


def run_faults(faults: Sequence[Fault], *, root: Path = ROOT, **kw: Any) -> dict[str, Any]:
    """:func:`verify.core.faults.run_faults` with this paper's :data:`SPEC`."""
    return _harness.run_faults(faults, SPEC, root=root, **kw)


def main(argv: list[str] | None = None) -> int:
    """``python -m verify.paper.faults``: :func:`verify.core.faults.main` with this paper's :data:`SPEC`."""
    return _harness.main(argv, SPEC)


if __name__ == "__main__":  # pragma: no cover
    run_entry_point(main)
