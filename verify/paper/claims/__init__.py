"""Claim checks, one module per part of the paper; importing this package registers them all.

The catalogue (:mod:`.catalogue`) registers the hypotheses first; then every other public module of this package
is imported, in name order, and declares its claims (:func:`~verify.paper.claims._spec.claim`) with their checks
(``@check(id)``) side by side; last, the catalogue puts the registry in the paper's order. A new module of checks
needs no line here: adding a claim touches its module and the catalogue's order.
"""
import importlib as _importlib
import pkgutil as _pkgutil

from verify.paper.claims import catalogue  # the hypotheses first; the order last

#: the modules of checks, imported (and so registered) in this order
CHECK_MODULES = tuple(sorted(m.name for m in _pkgutil.iter_modules(__path__)
                             if not m.name.startswith("_") and m.name != "catalogue"))

for _name in CHECK_MODULES:
    _importlib.import_module(f"{__name__}.{_name}")

catalogue.finalize()
