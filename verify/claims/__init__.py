"""Claim checks, one module per part of the paper; importing this package registers them all."""
from . import catalogue  # noqa: F401  (declares every claim first)
from . import appendix, geometry, image, information, model, optimal_control, strategies  # noqa: F401  (attach the checks)
