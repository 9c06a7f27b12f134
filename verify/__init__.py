"""Machine-checks of *Image Feedback based Optimal Control and the Value of Information in a Differential Game*.

The public API is small: the parameters, the registry of claims, and the runner.
"""
from .params import DEFAULTS, GameParameters, ParameterError
from .registry import REGISTRY, Claim, Context, MethodResult, Outcome, Status, check, summarize

__all__ = ["DEFAULTS", "GameParameters", "ParameterError", "REGISTRY", "Claim", "Context",
           "MethodResult", "Outcome", "Status", "check", "summarize"]
__version__ = "0.1.0"
