"""The paper-neutral core: statuses, records, rules, the registry, the run context, the runner, the cache, the
Dask engine, the fault harness and the I/O helpers.

Nothing here imports the paper (``tests/test_imports.py`` imports this package with ``verify.paper`` and
``derivations`` made unimportable): a second paper could be audited on it unchanged. A paper registers its claims
by naming a module under the entry-point group :data:`~verify.core.registry.CLAIM_PLUGINS`.
"""
from verify.core.context import Check, Context
from verify.core.findings import FINDING_RULE, Finding
from verify.core.records import ERRATUM_KINDS, Erratum, MethodResult, Outcome, RecordError, RunRecord
from verify.core.registry import (CLAIM_PLUGINS, REGISTRY, Claim, HypothesisNotMet, KeyFigure, Registry,
                                  UnknownClaimError, check, key_figure, load_claims)
from verify.core.rules import (DOMAIN_RULE, ERRATUM_RULE, REFUTING_KINDS, STATUS_RULE, STRENGTH_RULE, RuleSelfTestError,
                               deviates, domain_deviations,
                               erratum_rule_problems, method_deviations, rule_self_test, rule_violations,
                               strength_deviations, summarize)
from verify.core.status import Status

__all__ = ["Check", "Context", "ERRATUM_KINDS", "Erratum", "MethodResult", "Outcome", "RecordError", "RunRecord",
           "CLAIM_PLUGINS", "REGISTRY", "Claim", "HypothesisNotMet", "KeyFigure", "Registry", "UnknownClaimError",
           "check", "key_figure", "load_claims", "ERRATUM_RULE", "REFUTING_KINDS", "STATUS_RULE", "STRENGTH_RULE",
           "RuleSelfTestError", "strength_deviations", "DOMAIN_RULE", "domain_deviations",
           "deviates", "erratum_rule_problems", "method_deviations", "rule_self_test", "rule_violations", "summarize",
           "Status", "FINDING_RULE", "Finding"]
