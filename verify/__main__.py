"""``python -m verify``: run the claims, write results.json and the report."""
from verify.cli import main
from verify.core.io import run_entry_point

run_entry_point(main)
