"""Machine-checks of *Image Feedback based Optimal Control and the Value of Information in a Differential Game*.

Three floors: :mod:`verify.core` (statuses, records, rules, registry, runner, cache, engine, faults; paper-neutral),
:mod:`verify.prover` (Arb branch-and-bound, SOS validation, exact root counts, certificate records; paper-neutral)
and :mod:`verify.paper` (everything about this paper). The public API is small: the parameters, the registry of
claims and its records; the names are loaded on first use, so that importing a neutral floor loads no paper code.
"""
from __future__ import annotations

import importlib
from typing import Any

#: public name -> the module that holds it
_EXPORTS = {
    "DEFAULTS": "verify.paper.params", "GameParameters": "verify.paper.params", "ParameterError": "verify.paper.params",
    **{n: "verify.core" for n in ("REGISTRY", "Claim", "Context", "MethodResult", "Outcome", "Status", "check",
                                   "summarize")},
}
__all__ = list(_EXPORTS)
__version__ = "0.1.0"


def __getattr__(name: str) -> Any:
    """Load a public name from its module on first use (PEP 562)."""
    try:
        module = _EXPORTS[name]
    except KeyError:
        raise AttributeError(f"module 'verify' has no attribute {name!r}") from None
    return getattr(importlib.import_module(module), name)


def __dir__() -> list[str]:
    return sorted(list(globals()) + __all__)
