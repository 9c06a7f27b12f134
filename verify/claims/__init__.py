"""Claim checks, one module per part of the paper; importing this package registers them all."""
from . import catalogue  # noqa: F401  (declares every claim first)
from . import appendix, cycle, geometry, image, information, model, optimal_control, section5, strategies  # noqa: F401,E501  (attach the checks)
