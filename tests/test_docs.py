"""Every public module, class and function of the toolkit has a docstring."""
import importlib
import inspect
import pkgutil

import pytest

import derivations
import verify
from verify.core.io import ROOT

MODULES = sorted({m.name for pkg in (verify, derivations)
                  for m in pkgutil.walk_packages(pkg.__path__, pkg.__name__ + ".") if not m.name.endswith("__main__")})


@pytest.mark.parametrize("name", MODULES)
def test_public_api_is_documented(name):
    mod = importlib.import_module(name)
    assert (mod.__doc__ or "").strip(), f"module {name} has no docstring"
    public = getattr(mod, "__all__", None) or [n for n in vars(mod) if not n.startswith("_")]
    missing = []
    for attr in public:
        obj = getattr(mod, attr)
        if (inspect.isfunction(obj) or inspect.isclass(obj)) and obj.__module__ == name:
            if not (obj.__doc__ or "").strip():
                missing.append(attr)
    assert not missing, f"undocumented in {name}: {missing}"


def test_the_readme_status_table_is_the_registry_s():
    """The statuses and their meanings are declared once (verify.core.Status); the README shows the same words."""
    from verify.core import Status
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    for st in Status:
        assert f"| `{st}` | {st.meaning} |" in readme, st
