"""Claim checks, one module per part of the paper; importing this package registers them all.

The catalogue (:mod:`.catalogue`) declares every claim first; then every other public module of this
package is imported, in name order, and attaches its checks with ``@check(id)``. A new module of checks
needs no line here: adding a claim touches the catalogue and the module that implements its check.
"""
import importlib as _importlib
import pkgutil as _pkgutil

from verify.paper.claims import catalogue  # noqa: F401  (declares every claim first)

#: the modules of checks, imported (and so registered) in this order
CHECK_MODULES = tuple(sorted(m.name for m in _pkgutil.iter_modules(__path__)
                             if not m.name.startswith("_") and m.name != "catalogue"))

for _name in CHECK_MODULES:
    _importlib.import_module(f"{__name__}.{_name}")
