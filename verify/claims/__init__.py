"""Claim checks, one module per part of the paper; importing this package registers them all."""
from . import catalogue  # noqa: F401  (declares every claim first)
from . import (appendix, camera, cycle, geometry, image, image_strategy, information, model,  # noqa: F401
               optimal_control, section5, strategies, value)  # (attach the checks)
