"""A claim is one unit: a toy claim written in a temporary module (its spec, check and key figure side by side) and
added to the order runs through the runner, the claim atlas and the report, with no other file touched."""
from __future__ import annotations

import json
import subprocess
import sys
import textwrap

from verify.core.io import ROOT

TOY = '''
from verify.core import Context, Outcome, Status, check, key_figure
from verify.paper.claims._spec import SEC4, claim

claim("toy-claim", "A toy claim", "nowhere", "The usable part's angle is positive.", SEC4,
      methods=("closed-form", "sampled"), expected=Status.VERIFIED, general=True, cost=0.5,
      expect="closed-form=certified sampled=verified|quick=verified")


@check("toy-claim")
def toy(ctx: Context) -> Outcome:
    out = Outcome()
    out.method("closed-form", "certified" if ctx.params.S > 0 else "refuted", f"S = {ctx.params.S:.6g}")
    out.method("sampled", "verified", f"{ctx.samples(10, 2)} samples")
    out.evidence["S"] = ctx.params.S
    return out


@key_figure("toy-claim", "S", "rad")
def _toy_S(evidence, params):
    return evidence.get("S")
'''

DRIVER = '''
import json, sys
from pathlib import Path
tmp = Path(sys.argv[1])
sys.path.insert(0, str(tmp))
import verify.paper.claims                        # the paper's claims, in the catalogue's order
from verify.paper.claims.catalogue import ORDER
import toy_module                                 # the new claim's module: spec, check, key figure
from verify.core import REGISTRY
REGISTRY.reorder(ORDER + ("toy-claim",))          # ... and the order: the only other place a claim touches
from verify.paper.params import DEFAULTS
from verify.core.io import write_json_atomic
from verify.core.runner import RunConfig, run_claims
res = run_claims(RunConfig(params=DEFAULTS, ids=("toy-claim",), quick=True, jobs=1, cache_dir=tmp / "cache",
                           figure_dir=tmp / "figures", progress=False))
again = run_claims(RunConfig(params=DEFAULTS, ids=("toy-claim",), quick=True, jobs=1, cache_dir=tmp / "cache",
                             figure_dir=tmp / "figures", progress=False))
write_json_atomic(tmp / "results.json", res)
from verify.paper.atlas import _primary, atlas_claims, heavy_claims, run_cell
from verify.core.runner import code_hash
cell = run_cell("toy-claim", _primary(DEFAULTS), "quick", str(tmp / "cell"), None, code_hash())
from verify.report import build_report
built = build_report(tmp / "results.json", tmp / "figures", tmp / "report" / "proof-check.tex", pdf=False)
print(json.dumps({"record": res["claims"]["toy-claim"], "cached": again["claims"]["toy-claim"]["cached"],
                  "in_atlas": "toy-claim" in atlas_claims(), "heavy": "toy-claim" in heavy_claims(), "cell": cell,
                  "tex": (tmp / "report" / "proof-check.tex").read_text()}))
'''


def test_a_toy_claim_runs_through_the_runner_the_atlas_and_the_report(tmp_path):
    (tmp_path / "toy_module.py").write_text(textwrap.dedent(TOY))
    proc = subprocess.run([sys.executable, "-c", DRIVER, str(tmp_path)], capture_output=True, text=True, cwd=ROOT,
                          timeout=300)
    assert proc.returncode == 0, proc.stderr[-3000:]
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    rec = out["record"]
    assert rec["status"] == rec["expected"] == "verified", rec    # a certified and a verified method: verified
    assert rec["expected_methods"] == {"closed-form": "certified", "sampled": "verified"}
    assert [m["status"] for m in rec["methods"]] == ["certified", "verified"]
    assert out["cached"] is True                                  # the one cache serves it
    assert out["in_atlas"] and not out["heavy"]                   # general and cheap: the atlas maps it by default
    assert out["cell"]["status"] in ("certified", "verified") and out["cell"]["key_figure"] is not None
    assert "A toy claim" in out["tex"] and "toy-claim" in out["tex"]   # the report has its section
