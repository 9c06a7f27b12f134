"""``python -m verify``: run the claims, write results.json and the report."""
import sys

from verify.cli import main

sys.exit(main())
