"""The findings about the paper: one root cause each, with the claims and errata it explains (issue 28, item 1).

The claims are the evidence; a finding says what is wrong with the paper, once. Every refuted claim and every erratum
of kind false or hypothesis at a run's parameters must belong to exactly one of these
(:data:`verify.core.findings.FINDING_RULE`, judged at the end of every run): a refutation that none explains is a
rule violation, and so the sign that a new root cause needs its finding here. The provenance follows the paper's
own attributions: "This partition was found in [29]" (Sec. 4), Table 1 "was obtained in state-based feedback form in
[17]" (Sec. 4.2), and "Theorem 4 and Lemmas 5, 6, 7, 8 and 9 were obtained in [29] and Lemmas 10, 11 and Theorem 5
were obtained in [17]" (Appendix A). No figure of a run is quoted here: the report prints the witnesses from the
records.
"""
from __future__ import annotations

from verify.core import REGISTRY
from verify.core.findings import Finding

__all__ = ["FINDINGS"]

FINDINGS = (
    Finding(
        "synthesis-off-axis",
        cause="On the y-axis beyond y_c and in Region III the synthesis of [29] is not the value: on the axis its V "
              "(y - l)/(Vp - Ve) has a convex corner at which Isaacs' equation fails in the viscosity sense (for "
              "every 0 < Ve < Vp and l >= b: the evader's best local heading is atan(b/y) off the axis, to either "
              "side), and an evader that commits to a straight line off the axis forces the pursuer's best reply to "
              "take longer than the synthesis's V, so the universal surface's play (pursuer straight, evader "
              "radially away) and the partition's Region III play are not optimal there.",
        severity="false-where-used", provenance="cited",
        citation="[29] (Sec. 4: the partition and the evader's controls were found in [29])",
        location="Sec. 4.2 (the universal surface, Table 1), Sec. 4.3, Proposition 1",
        claims=("universal-surface", "partition-ocp", "proposition-1", "value-hji"),
        errata=("universal-surface:false", "partition-ocp:false", "proposition-1:false", "value-hji:false"),
        uses=("Proposition 1's proof, which takes Gamma_P(Ve) as the evader's optimal play",
              "Theorem 1's proof, through the Nash property of the partition's strategies [29]",
              "Sec. 5, where the capture times J are compared with the value V"),
        change="Restrict Proposition 1 (and every use of V as the value: Theorem 1's proof, Sec. 5) to Regions I and II "
               "and to the axis below y_c, or replace the synthesis beyond y_c and in Region III by the game's "
               "solution there; state the universal surface's value as an upper bound on the evader's payoff only "
               "where it is proven.",
        # the exact argument: on the axis beyond y_c the synthesis violates Isaacs' equation in the viscosity sense
        # (derivations/viscosity.py, for all parameters; re-proven in Arb); the rigorous witnesses (reply-bound-witness)
        # give the evader's forced excess at sampled states
        evidence="symbolic proof", proof=("universal-surface", "viscosity-supersolution")),
    Finding(
        "theorem-5-extra-roots",
        cause="Theorem 5's sign test of the Lemma 10 quartic does not decide the partition in the wedge phi < phi*: "
              "there F_phi has two positive roots beyond r_TS that lie on the continuation of Eq. (9), not on the "
              "transition surface, and between them F < 0 although the state lies above the TS, so the law drives "
              "straight where the partition rotates.",
        severity="false-where-used", provenance="cited",
        citation="[17] (Appendix A: Lemmas 10, 11 and Theorem 5 were obtained in [17])",
        location="Appendix A, Theorem 5 (used by Theorem 3 and Sec. 6.4)",
        claims=("theorem-5",), errata=("theorem-5:false",), premise_of=("commutative-diagram",),
        uses=("Theorem 3 and Sec. 6.4, which call the image law congruent with Theorem 5's state feedback",
              "Sec. 4.2, where Table 1 is the state-feedback form of [17]"),
        change="Decide by the root on the TS: straight iff r < r_TS(phi), the smallest positive root of F_phi, or "
               "state the wedge phi < phi* as an exception of Theorem 5 and of the image law built on it.",
        evidence="rigorous witness"),
    Finding(
        "lemma-10-interval",
        cause="Lemma 10 is stated without its angular interval: for phi in [phi_TS, S] a positive right-hand side of "
              "(A.2) does not place the state above the transition surface.",
        severity="missing-hypothesis", provenance="cited",
        citation="[17] (Appendix A: Lemmas 10, 11 and Theorem 5 were obtained in [17])",
        location="Appendix A, Lemma 10, Eq. (A.2)",
        claims=("lemma-10",), errata=("lemma-10:hypothesis",),
        change="State Lemma 10 for phi in (0, phi_TS), the only interval on which Theorem 5 applies it.",
        evidence="rigorous witness"),
    Finding(
        "mirror-table-reading",
        cause="The table of mirror parameters, read as printed with d_fv the focus-to-vertex distance, does not "
              "reproduce the ray-traced hyperbolic mirror: d_fv has to be read as the mirror parameter and the sign "
              "of 2 d_fv - 1 flipped.",
        severity="notation", provenance="this paper",
        location="Sec. 6.1, the table of (xi, psi)",
        claims=("mirror-table",), errata=("mirror-table:false",),
        change="Define d_fv as the mirror parameter p (not the focus-to-vertex distance) and print "
               "psi = d(2 d_fv - 1)/sqrt(d^2 + 4 d_fv^2) for the hyperbolic mirror.",
        evidence="rigorous witness"),
    Finding(
        "xi-plus-psi-positive",
        cause="The image results need xi + psi > 0, which their proofs take for granted (Lemma 3's derivative drops "
              "the factor xi + psi) and which the printed table of mirror parameters does not give (its psi is "
              "negative for a parabolic mirror with d_fv < 1/2, and its hyperbolic entry has xi + psi <= 0 for "
              "d_fv >= 1).",
        severity="missing-hypothesis", provenance="this paper",
        location="Observation 6.1, Proposition 3, Lemma 3, Proposition 4",
        errata=("observation-6-1:hypothesis", "proposition-3:hypothesis", "lemma-3:hypothesis",
                "proposition-4:hypothesis"),
        change="Add xi + psi > 0 to the standing assumptions of Sec. 6 (it holds for every real catadioptric mirror "
               "once the table is corrected) and keep the factor xi + psi in Lemma 3's derivative.",
        evidence="symbolic proof", proof=("lemma-3", "exact-condition")),
    Finding(
        "table-1-stall",
        cause="Table 1's law used as a state feedback does not move the pursuer on the universal surface: beside the "
              "y-axis it rotates one way on one side and the other way on the other, so the closed loop slides along "
              "the axis and an evader that leaves it at a small angle is never captured.",
        severity="false-where-used", provenance="cited",
        citation="[17] (Sec. 4.2: Table 1 was obtained in state-based feedback form in [17])",
        location="Table 1 (as the feedback Pi_P of Sec. 5 and the image law of Sec. 6); Abstract and Sec. 6.3 "
                 "(robust to noise)",
        claims=("image-robustness",), errata=("image-robustness:false", "universal-surface:false@value-bounds"),
        premise_of=("table-1", "theorem-2", "theorem-4"),
        uses=("Sec. 5, where Pi_P(Ve_max) and Pi_P(Ve) are played as state feedbacks (Theorem 1, Theorem 2)",
              "Sec. 6, where the image-based law implements Table 1 as a feedback (Theorem 3, the robustness claim "
              "of the Abstract and Sec. 6.3)"),
        change="Give Table 1 a rule on and beside the universal surface (drive straight within a band around the "
               "axis, or a sliding rule), and state the robustness of the image law only for that corrected law.",
        evidence="rigorous witness"),
)

for _f in FINDINGS:
    REGISTRY.add_finding(_f)
