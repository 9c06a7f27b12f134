"""The session's quick pipeline (started in the background by ``conftest.py``): ``python -m verify --quick`` into
``OUT``, then ``OUT/proc.json`` (its return code and output) written atomically, which the tests wait for.

Usage: ``python tests/quick_pipeline.py OUT``
"""
import json
import os
import subprocess
import sys
from pathlib import Path


def main(out: Path) -> None:
    try:
        proc = subprocess.run([sys.executable, "-m", "verify", "--quick", "--json", str(out / "results.json"),
                               "--figures", str(out / "figures")], capture_output=True, text=True, timeout=1200)
        rec = {"returncode": proc.returncode, "stdout": proc.stdout, "stderr": proc.stderr}
    except Exception as exc:   # noqa: BLE001  (the waiting tests must learn of it, not time out)
        rec = {"returncode": -1, "stdout": "", "stderr": f"the quick pipeline did not run: {type(exc).__name__}: {exc}"}
    tmp = out / "proc.json.tmp"
    tmp.write_text(json.dumps(rec))
    os.replace(tmp, out / "proc.json")


if __name__ == "__main__":
    main(Path(sys.argv[1]))
