"""The claim catalogue of ``CLAIMS.md``: every id, its place in the paper, dependencies and expectation.

This is the one place where claims are declared. Checks attach to these ids from the
modules beside this one (``model``, ``strategies``, ``appendix``, ``image``, ...).
``expected`` is what the toolkit finds for the default parameters; a claim with no
check yet expects ``skipped`` and names the issue that will implement it. ``methods``
declares every method a claim's check reports (the runner rejects any other name).

The catalogue is also where the paper's knowledge the generic runner needs lives: the
paper's title, and the hypotheses claims require (``capture``: the barrier does not close,
Lemma 7 / Theorem 4), registered with the registry.
Adding a claim touches this file and the module that implements its check.
"""
from __future__ import annotations

import math

from verify.paper.params import GameParameters
from verify.core import REGISTRY, Claim, Status

REGISTRY.paper = "Image Feedback based Optimal Control and the Value of Information in a Differential Game"


def capture_from_everywhere(params: GameParameters) -> str | None:
    """The hypothesis ``capture``: ``None`` if the barrier is open for ``params`` (Theorem 4), else why it fails."""
    if not params.barrier_closes:
        return None
    return (f"the barrier closes for these parameters "
            f"(rho_v = {params.rho_v:.6g} >= tan(S)/rho_d = {math.tan(params.S) / params.rho_d:.6g}, "
            f"Lemma 7 / Theorem 4), and this claim assumes capture from everywhere")


REGISTRY.hypothesis("capture", capture_from_everywhere)

C, V, S_ = Status.CERTIFIED, Status.VERIFIED, Status.SKIPPED

_SEC3 = "3 System model"
_SEC4 = "4 Motion strategies"
_SEC5 = "5 The value of information"
_SEC6 = "6 The image-based strategy"
_APPA = "A Previous supporting results"


def _claim(id, title, location, statement, section, depends=(), methods=(), expected=S_,
           expected_reason="", requires_capture=False, pending=(), issue=None, certifying=(), expected_at=(),
           pending_detail="", cost=None, corrects=None):
    if expected is S_ and not expected_reason:
        expected_reason = f"not implemented (issue {issue})" if issue else "not implemented"
    REGISTRY.add(Claim(id=id, title=title, location=location, statement=statement, section=section,
                       depends=tuple(depends), methods=tuple(methods), expected=expected,
                       expected_reason=expected_reason, requires=("capture",) if requires_capture else (),
                       pending=tuple(pending), certifying=tuple(certifying), expected_at=tuple(expected_at),
                       pending_detail=pending_detail, cost=float(cost if cost is not None else _COSTS.get(id, 1.0)),
                       corrects=corrects, general=id in GENERAL))


#: the claims the paper states for general parameters (Sections 4, 5 and 6.2-6.3's partition-based results, the
#: Appendix), and the toolkit's own statements about the game's value and corrections: the claim atlas maps these over
#: (rho_v, rho_d). Left out: the symbolic model (no parameter), and the camera's claims, which depend on the mirror, not
#: on the speed and length ratios.
GENERAL = ("usable-part", "table-1", "universal-surface", "dispersal-surface", "partition-ocp", "lemma-1", "eq-9",
           "remark-2", "theorem-1", "corollary-1", "proposition-1", "proposition-2", "lemma-2", "theorem-2",
           "observation-6-2", "lemma-4", "theorem-3", "theorem-4", "lemma-5", "lemma-6", "lemma-7", "lemma-8", "lemma-9",
           "lemma-10", "lemma-11", "theorem-5", "value-hji", "value-bounds", "partition-ocp-corrected",
           "universal-surface-corrected", "proposition-1-corrected", "lemma-10-corrected", "theorem-5-corrected")

#: rough seconds of the heavy checks at the default depth on 2 cores (measured; see the README's timing table): the
#: runner starts the longest chains first. A hint for scheduling only; a run's own timings (the cache) take over.
_COSTS = {"partition-ocp": 45, "image-robustness": 25, "lemma-2": 25, "value-hji": 75, "corollary-1": 20,
          "proposition-2": 15, "theorem-4": 40, "value-bounds": 35, "commutative-diagram": 13, "proposition-1": 12,
          "lemma-1": 11, "lemma-3": 11, "adjoint": 10, "theorem-3": 9}


# --- Section 3 -------------------------------------------------------------------------------
_claim("eq-1", "Reduced-space kinematics", "Eq. (1)",
       "The reduced-space kinematics follow from the DDR's unicycle kinematics and an evader "
       "moving at speed v1 in direction v2, written in the robot's frame.",
       _SEC3, methods=("sympy-derivation",), expected=C)
_claim("eq-2", "Wheel speeds to (nu, omega) and the turn-rate bound", "Eq. (2)",
       "omega = (u2-u1)/(2b), nu = (u1+u2)/2, and |omega| <= (Vp_max - |nu|)/b for u1, u2 in "
       "[-Vp_max, Vp_max]; the bound is tight.",
       _SEC3, methods=("sympy-derivation", "exact-polytope-image"), expected=C)

# --- Section 4 -------------------------------------------------------------------------------
_claim("isaacs-hamiltonian", "Isaacs Hamiltonian, main equation and optimal controls", "Sec. 4.4, Eq. (8)",
       "The Hamiltonian of Eq. (1) with payoff = capture time, the main equation, the pursuer's "
       "bang-bang controls as signs of two switching functions, and the evader's optimal controls "
       "v1* = Ve_max, (sin v2*, cos v2*) = grad V/|grad V|.",
       _SEC4, depends=("eq-1", "eq-2"), methods=("sympy-derivation", "eq-8-printed-vs-derived"),
       expected=C)
_claim("adjoint", "Adjoint equations", "Sec. 4.4",
       "|grad V| is constant along optimal paths and the evader's optimal motion is a straight "
       "line in the realistic space, under both pursuer controls.",
       _SEC4, depends=("isaacs-hamiltonian",), methods=("sympy-derivation", "ocp-multipliers"),
       expected=C, certifying=("sympy-derivation",))
_claim("usable-part", "The usable part", "Sec. 4.2",
       "The usable part is the arc |s| < S = arccos(rho_v) of the terminal circle.",
       _SEC4, depends=("isaacs-hamiltonian",), methods=("sympy-derivation", "S-printed-vs-derived", "BS-tangent-at-BUP", "geometric-partition"),
       certifying=("sympy-derivation", "S-printed-vs-derived"), expected=C,
       expected_reason=("proved by SymPy: max_v min_u n.f < 0 on the terminal circle iff |cos s| > rho_v, and S = acos(rho_v) "
                        "equals the printed angle; the geometric partition on dense angles is a numerical cross-check"))
_claim("table-1", "Pursuer controls per region", "Table 1, Fig. 2(b)",
       "US and I: straight; II and III: rotate in place toward the evader; DS: randomized; merged "
       "regions R_S, R_R, for all four quadrants by symmetry.",
       _SEC4, depends=("isaacs-hamiltonian", "eq-9", "lemma-7", "lemma-5"), requires_capture=True,
       methods=("symmetry", "synthesis", "characteristics-vs-partition"), expected=V,
       expected_reason="numerical characteristics and the synthesis of V against the partition")
_claim("universal-surface", "The universal surface", "Sec. 4.2, Table 1",
       "On the US (the y-axis beyond y_c) the time-optimal pursuer motion is a straight line, with "
       "the evader running directly away.",
       _SEC4, depends=("lemma-5", "table-1"), methods=("radial-flight-consistency", "evader-optimality-ocp", "reply-bound-witness"),
       expected=Status.REFUTED, expected_reason=("an evader running on a straight line off the axis forces a later "
                                                 "capture than radial flight (CasADi lower bound on the value, re-proven "
                                                 "in Arb by reply-bound-witness: every pursuer control captures after "
                                                 "the exact printed value)"),
       requires_capture=True)
_claim("dispersal-surface", "The dispersal surface", "Sec. 4.2",
       "On the DS an optimal strategy is not unique and the alternatives give the same value.",
       _SEC4, depends=("table-1", "universal-surface", "value-hji"), methods=("mirror-tie", "hji-corner"), expected=V,
       expected_reason=("turning to the front and to the back tie against the evader's best line (CasADi); the HJI value "
                        "has a ridge with a corner there and its pursuer takes the two tied rotations on the two sides"),
       requires_capture=True)
_claim("partition-ocp", "Partition against minimum-time optimal control", "Sec. 4.2-4.3",
       "At sampled states in every region, minimum-time solutions give the same first pursuer "
       "action and the same capture time as the analytic synthesis.",
       _SEC4, depends=("table-1", "universal-surface", "theorem-5"),
       methods=("first-action", "capture-time", "general-confirms-structure", "reply-bound-witness"),
       expected=Status.REFUTED, expected_reason=("the OCP value is the evader's best committed line, a lower bound on the "
                                                 "value, so it counts against V only where it lies above: in Region III and "
                                                 "beside the US it does (the evader forces a later capture than the synthesis "
                                                 "of the paper's play, rotate until aligned then straight); in Regions I, II "
                                                 "and around the TS and BS it forces V; beside the DS it lies below V "
                                                 "(consistent, not confirmed); reply-bound-witness re-proves the "
                                                 "largest excesses in Arb (V exact on the US, Krawczyk-enclosed in "
                                                 "Region III)"),
       requires_capture=True)

# --- Section 5 -------------------------------------------------------------------------------
_claim("lemma-1", "Straight-line region grows as the evader slows", "Lemma 1",
       "For Ve' < Ve, R_S(Ve) is contained in R_S(Ve').",
       _SEC5, depends=("usable-part", "lemma-5", "eq-9", "lemma-7", "lemma-8"), requires_capture=True,
       methods=("proof-steps", "dense-sampling", "ocp", "inclusion-arb-certificate", "inclusion-parameter-box"),
       certifying=("inclusion-arb-certificate",), expected=C,
       expected_reason=("proved for every speed pair 0.15 Ve_max <= Ve' < Ve <= Ve_max: the certified polar description at "
                        "every speed and, on every ray, the boundary radius of R_S strictly decreasing in the speed (exact "
                        "SymPy identities, two Arb inequalities over (s, Ve)); dense sampling and CasADi are cross-checks"))
_claim("eq-9", "The transition surface", "Eqs. (9)-(10), Lemma 6",
       "The transition surface is the retro-time trajectory of Eq. (11) at the switching time of Lemma 6.",
       _SEC5, depends=("lemma-6", "lemma-9"), methods=("sympy-derivation", "end-points", "characteristics"),
       certifying=("sympy-derivation", "end-points"), expected=C,
       expected_reason=("proved by SymPy: Eqs. (9)-(10) are the retro-time path (A.1) at Lemma 6's switching time and join "
                        "the US and the barrier; numerically integrated characteristics are a cross-check"))
_claim("remark-2", "Three regions of the first quadrant", "Remark 2, Fig. 4",
       "The first quadrant splits into R_S, R_S' - R_S, R_R', and the strategies differ exactly on R_S' - R_S.",
       _SEC5, depends=("lemma-1",), requires_capture=True, methods=("dense-sampling", "from-lemma-1-certificate"),
       certifying=("from-lemma-1-certificate",), expected=C,
       expected_reason=("exact consequence of lemma-1's certified inclusion for the pair (Ve, Ve_max) and Table 1's control "
                        "map (the same for both speeds); dense sampling of quadrant I is a cross-check"))
_claim("theorem-1", "Pi_P(Ve) can capture strictly earlier", "Theorem 1, Fig. 5",
       "From q1 with the evader at constant Ve = 0.3, Pi_P(Ve) captures strictly earlier than Pi_P(Ve_max).",
       _SEC5, depends=("remark-2", "table-1"), requires_capture=True,
       methods=("exact-simulation", "independent-integration"), expected=V,
       expected_reason="the paper's scenario simulated exactly (closed-form motions, events to ulps) and by solve_ivp")
_claim("corollary-1", "Innumerably many such scenarios", "Corollary 1",
       "The set Omega of initial states where Pi_P(Ve) is strictly faster has positive area.",
       _SEC5, depends=("theorem-1",), requires_capture=True, methods=("exact-simulation-area", "degrading-evader"),
       expected=V,
       expected_reason="cell counting on a grid of R_S' - R_S at three speeds, every cell simulated")
_claim("proposition-1", "Pi_P(Ve) attains the value at constant speed", "Proposition 1",
       "Against an evader at constant Ve, Pi_P(Ve)'s closed-loop capture time equals the game value.",
       _SEC5, depends=("table-1", "universal-surface", "isaacs-hamiltonian", "value-hji"), requires_capture=True,
       methods=("closed-loop-vs-synthesis", "closed-loop-vs-ocp", "closed-loop-vs-hji", "reply-bound-witness"),
       expected=Status.REFUTED,
       expected_reason=("Regions I and II agree with the CasADi value; in Region III the evader can force a later capture "
                        "on a straight line than J(Pi_P(Ve), Gamma_P(Ve)), so that J is not the value there; "
                        "reply-bound-witness makes it rigorous (Arb potential bound against the Krawczyk-enclosed J)"))
_claim("proposition-2", "Pi_P(Ve) never worse at constant speed", "Proposition 2",
       "For constant Ve, J(Pi_P(Ve)) <= J(Pi_P(Ve_max)) against Gamma_P(Ve).",
       _SEC5, depends=("proposition-1",), requires_capture=True, methods=("exact-simulation-grid",), expected=V,
       expected_reason="a dense polar grid at five speeds, both strategies simulated against Gamma_P(Ve)")
_claim("lemma-2", "A cycle without capture", "Lemma 2, Fig. 6",
       "There is an evader behaviour switching between Ve_max and Ve for which Pi_P(Ve(t)) cycles "
       "forever without capture, while Pi_P(Ve_max) captures.",
       _SEC5, depends=("remark-2", "theorem-4"), requires_capture=True,
       methods=("return-map-root", "long-run", "pi-vmax-captures", "fig6-q1"), expected=V,
       expected_reason=("an explicit two-arc cycle (scipy root on the exact return map) simulated for 1000 periods without "
                        "capture; the cycle is unstable (a Floquet multiplier above one), reported with its drift"))
_claim("theorem-2", "Instantaneous speed alone does not help", "Theorem 2",
       "The strategies agree on R_S and R_R', differ on R_S' - R_S, and Lemma 2 witnesses start in R_S' - R_S.",
       _SEC5, depends=("lemma-1", "lemma-2", "theorem-1"), requires_capture=True,
       methods=("dense-grid-controls", "witness-sampling", "conclusion"), expected=V,
       expected_reason=("the region-by-region comparison on a dense grid, Lemma 2 witnesses from R_S' - R_S, and the "
                        "witness re-played: Pi_P(Ve(t)) uncaptured over 200 periods while Pi_P(Ve_max) captures; the "
                        "theorem's quantifier over every strategy using Ve(t) alone is not computed"))

# --- Section 6 -------------------------------------------------------------------------------
_claim("observation-6-1", "The unified projection and its restriction", "Observation 6.1",
       "pi_{xi,psi} is not bijective on R^3; its restriction to the plane z = z0 is a bijection onto its image.",
       _SEC6, methods=("sympy-non-injective", "sympy-injectivity", "round-trip"), expected=C,
       certifying=("sympy-non-injective", "sympy-injectivity"),
       expected_reason="proved with SymPy (explicit inverse) for z0 < 0 and xi + psi != 0; numerical round trip as a cross-check")
_claim("mirror-table", "Mirror parameters (xi, psi)", "Sec. 6.1, table",
       "The (xi, psi) of the parabolic and hyperbolic mirrors reproduce ray-traced mirror images.",
       _SEC6, depends=("observation-6-1",),
       methods=("ray-trace-reflection", "ray-trace-parabolic", "sympy-closed-form", "ray-trace-hyperbolic-corrected",
                "ray-trace-hyperbolic-printed", "ray-trace-witness"), expected=Status.REFUTED,
       expected_reason=("the parabolic entry reproduces the orthographic ray trace exactly; the hyperbolic entry as printed "
                        "does not (erratum, kind false): read with d_fv the focus-to-vertex distance its images are up to 7.9% "
                        "off, and under no reading is it right without flipping the sign of 2 d_fv - 1 (xi + psi = 0 at "
                        "d_fv = 1); the fix: d_fv a quarter of the latus rectum (notation) and the sign (typo)"))
_claim("proposition-3", "Polar coordinates of a projected point", "Proposition 3",
       "r_bar = r(xi+psi)/(xi sqrt(r^2+z0^2) - z0), phi_bar = phi.",
       _SEC6, depends=("observation-6-1",), methods=("sympy-derivation", "polar-angle", "ray-traced-mirrors"),
       expected=C, certifying=("sympy-derivation", "polar-angle"))
_claim("lemma-3", "g is strictly increasing", "Lemma 3",
       "g(r) = r(xi+psi)/(xi sqrt(r^2+z0^2) - z0) is strictly increasing on r >= 0.",
       _SEC6, depends=("proposition-3",), methods=("sympy-derivation", "exact-condition", "arb-branch-and-bound"),
       expected=C, expected_reason=("exactly (SymPy): sign g' = sign(xi + psi) for xi >= 0, z0 < 0, r >= 0, so the lemma needs xi + psi > 0; "
                                    "Arb: dg/dr > 0 on r in [0, 10] over boxes containing the printed table's (xi, psi, z0) for "
                                    "realistic mirrors (d_fv in [0.005, 0.1] m, d in [0.01, 0.5] m, a in [0.1, 2] m)"))
_claim("proposition-4", "Order along rays is preserved", "Proposition 4",
       "For points on one ray, r_bar_1 < r_bar_2 iff r_1 < r_2.",
       _SEC6, depends=("lemma-3",), methods=("sympy-sign", "dense-rays"), expected=C, certifying=("sympy-sign",),
       expected_reason="proved for xi + psi > 0 (sign of dg/dr); dense rays for both mirror families as a cross-check")
_claim("observation-6-2", "The roots of F_phi", "Observation 6.2",
       "F_phi has degree four; R_phi is non-empty, has at most four elements, exactly one on the TS, all exceed l.",
       _SEC6, depends=("lemma-10", "eq-9"),
       methods=("sympy-degree", "2a-nonempty", "2b-at-most-four", "2c-exactly-one-on-TS", "2d-all-above-l-sampled",
                "2d-arb-certificate", "2d-sos-certificate", "2a-2c-ts-certificate", "2a-2b-root-counts",
                "2d-parameter-box"),
       certifying=("sympy-degree", "2a-2c-ts-certificate", "2a-2b-root-counts", "2d-arb-certificate"), expected=C,
       expected_reason=("certified at the given parameters: (1) degree four exactly; (2a), (2c) from the Arb TS certificate "
                        "(F vanishes on Eq. (9), each ray of [0, phi_TS] meets the TS once); (2a), (2b) from exact root "
                        "counts along x = m y (the discriminant's roots isolated exactly, Sturm counts on each piece, at "
                        "least one and at most four positive roots at every m); (2d) by Arb branch-and-bound and exact SOS; "
                        "(2d) also over a box of (rho_v, rho_d); the dense-phi samples are cross-checks"),
       requires_capture=True)
_claim("lemma-4", "The smallest root lies on the TS", "Lemma 4, Fig. 10",
       "For phi in (0, phi_TS), r_phi = min R_phi lies on the TS.",
       _SEC6, depends=("observation-6-2", "eq-9"), methods=("min-root-vs-TS", "ts-segment-arb-certificate", "ts-segment-parameter-box"),
       certifying=("ts-segment-arb-certificate",), expected=C,
       expected_reason=("Arb: F(t X(s)) < 0 for s in [s_c, S], t in [0, 1) at the given parameters, so for every phi in "
                        "[0, phi_TS] min R_phi = r_TS(phi); also over a +-5 % box of (rho_v, rho_d) (+-15 % thorough); "
                        "dense phi is a cross-check"), requires_capture=True)
_claim("theorem-3", "The image-based control law", "Theorem 3",
       "The image-space controls equal the state-space controls at every state.",
       _SEC6, depends=("proposition-4", "lemma-4", "lemma-11", "theorem-5"), requires_capture=True,
       methods=("dense-sampling", "polar-description", "reduction", "detects-wrong-camera", "closed-loop",
                "polar-description-certificate", "polar-description-parameter-box"),
       certifying=("reduction", "polar-description-certificate"), expected=C,
       expected_reason=("the image law is the polar description composed with g (exact: Lemma 3, Proposition 3, xi + psi > 0), "
                        "and the polar description is Partition.classify in exact arithmetic (exact identities, one Arb "
                        "inequality; min R_phi = r_TS by the TS segment certificate); dense, boundary and closed-loop sampling "
                        "cross-check it"))
_claim("commutative-diagram", "Congruent strategies", "Sec. 6.4",
       "pi_Im o pi = pi_RS.", _SEC6, depends=("theorem-3",), requires_capture=True,
       methods=("boundary-images", "image-law-vs-partition", "reduction-certificate"),
       certifying=("reduction-certificate",), expected=C,
       expected_reason=("Theorem 3's reduction for each of the check's 14 camera tables (xi + psi > 0 exactly) and the certified "
                        "polar description; boundary images and the image law on dense states are cross-checks"))
_claim("image-robustness", "Cost and robustness of the image law", "Abstract; Sec. 6.3, Sec. 7",
       "The image law is computationally cheap and robust to noise and occlusion.",
       _SEC6, depends=("theorem-3",), requires_capture=True,
       methods=("decision-cost", "misclassification-vs-noise", "closed-loop-noise", "occlusion", "stall-witness"),
       expected=Status.REFUTED,
       expected_reason=("cheap (below the 7 x 8 linear solve of the seven-point estimate it avoids) and robust per decision "
                        "(misclassification confined to states within 2 sigma of a boundary image); but in closed loop pixel "
                        "noise of any size makes the law chatter on the US (both sides rotate in place) and lose capture, so "
                        "'robust to noise' is false for the law as printed (erratum, kind false); occlusion is undecided for "
                        "it (sampled, it does not capture even without misses); see image-robustness-corrected"))

# --- Appendix A ------------------------------------------------------------------------------
_claim("theorem-4", "Capture from everywhere", "Theorem 4",
       "Capture from everywhere iff rho_v < |tan S| / rho_d.",
       _APPA, depends=("lemma-7",), methods=("phase-diagram", "capture-by-simulation", "capture-open-side",
                                            "escape-viability", "escape-closed-side", "capture-closed-side",
                                            "hji-capture-basin"), expected=Status.FAILED,
       expected_reason=("undecided on the open side next to the boundary: at (rho_v, rho_d) = (0.8, 0.9) (open; it closes at "
                        "rho_d = 0.9375) no non-stalling pursuer tried captures Gamma_P or the support-line evader within "
                        "t_max in sampled data (the exact Pi_P captures Gamma_P there but chatters against other evaders); "
                        "decided elsewhere: the boundary, capture of every evader class from every sampled start at three "
                        "open pairs, escape of the support-line evader behind a closed barrier (with its margin bound), "
                        "capture from the region contiguous to the UP, and the HJI basin"))
_claim("lemma-5", "The US starts at y_c", "Lemma 5, Eq. (A.1)",
       "Trajectories of Eq. (A.1) reaching the y-axis reach it at y = l / rho_v.",
       _APPA, depends=("adjoint", "usable-part"), methods=("sympy-derivation", "y-axis-crossing"), expected=C)
_claim("lemma-6", "The switching time", "Lemma 6",
       "tau_s = |b cos s / (Vp_max sin s)|; u2* switches first for s in [0, pi], otherwise u1*.",
       _APPA, depends=("adjoint", "usable-part"), methods=("sympy-derivation", "tau_s-quadrant-I"), expected=C)
_claim("lemma-7", "The barrier", "Lemma 7",
       "The barrier is a straight segment and meets the y-axis iff rho_v >= |tan S| / rho_d.",
       _APPA, depends=("usable-part", "lemma-6"), methods=("sympy-derivation", "condition-printed-vs-derived", "phase-diagram"),
       certifying=("sympy-derivation", "condition-printed-vs-derived"), expected=C,
       expected_reason=("proved by SymPy: the barrier is straight, ends at Eq. (9) at s = S, and tau_s(S) - tau_c = "
                        "l/(Ve tan S)(rho_v rho_d - tan S), which is the printed condition; the phase diagram is a "
                        "numerical cross-check"))
_claim("lemma-8", "UP angles reaching the y-axis", "Lemma 8",
       "Retro-time trajectories reaching the y-axis have s in [0, arctan(rho_v rho_d)].",
       _APPA, depends=("lemma-5", "lemma-6"), methods=("sympy-derivation", "s_c-printed-vs-derived"), expected=C)
_claim("lemma-9", "UP angles ending at the switch", "Lemma 9",
       "Straight trajectories with s in (arctan(rho_v rho_d), arccos(rho_v)] terminate when the DDR switches.",
       _APPA, depends=("lemma-6", "lemma-8"), methods=("sympy-derivation",), expected=C)
_claim("lemma-10", "The transition-surface quartic", "Lemma 10, Eq. (A.2)",
       "Eliminating s from Eq. (9) gives the quartic (A.2); if its right side is > 0 the state is above the TS.",
       _APPA, depends=("eq-9",), methods=("resultant-elimination", "elimination-facts", "sign-property-as-stated",
                                            "sign-property-on-(0,phi_TS)", "sign-property", "arb-witness"),
       expected=Status.REFUTED, expected_reason=("the quartic is certified, but F > 0 also holds inside Region I next to "
                                                 "the barrier (phi in [phi_TS, S]); on (0, phi_TS) the property holds"))
_claim("lemma-11", "The barrier radius", "Lemma 11, Eq. (A.3)",
       "On the BS, r = r_B = Vp_max l sin S / (Vp_max sin phi - Ve_max sin(phi - S)).",
       _APPA, depends=("lemma-7",), methods=("sympy-derivation", "end-points"), expected=C)
_claim("theorem-5", "State-feedback controls of [17]", "Theorem 5",
       "The controls as stated (the sign test of Lemma 10 and the barrier test) match the geometric partition.",
       _APPA, depends=("lemma-10", "lemma-11", "lemma-4"), methods=("dense-grid-vs-partition", "arb-witness"),
       expected=Status.REFUTED, expected_reason=("the sign test gives 'straight' on a wedge above the TS next to the US, "
                                                 "where F_phi has three positive roots"), requires_capture=True)

# --- Beyond the paper: the game's true value --------------------------------------------------
_BEYOND = "B Beyond the paper: the game's true value"
_claim("value-hji", "The synthesis against an independent HJI solution", "Sec. 4 (Eq. (1), (8)), beyond the paper",
       "The value built by the paper's synthesis equals the viscosity solution of the Hamilton-Jacobi-Isaacs equation "
       "of Eq. (1) (minimum capture time), family by family, at both speeds.",
       _BEYOND, depends=("table-1",), requires_capture=True,
       methods=("hji-convergence", "synthesis-vs-hji", "optimal-play"), expected=Status.FAILED,
       expected_at=(("thorough", Status.REFUTED),),
       expected_reason=("undecided at the default grids (h = 0.1, 0.05, 0.025 l at Ve_max): Regions I and II agree within "
                        "the HJI error bars (resolved to 2% of V); on the US and in Region III at Ve_max the HJI value lies "
                        "above the synthesis by about 0.21 (median) against an error bar of about 0.12, short of the three "
                        "error bars a disagreement needs. Refuted under --thorough (h down to 0.0125 l): US +0.21 +- 0.066, "
                        "Region III +0.23 +- 0.057. The evader's optimal heading from the US is oblique (HJI and the best "
                        "straight line agree), so the value has a corner on the axis"))
_claim("value-bounds", "Two-sided bounds on the value", "beyond the paper",
       "At sampled states on and beside the y-axis, in Regions I-III and beside the DS, the value lies between what "
       "the evader can force and what a pursuer feedback guarantees, and the HJI value lies between the two.",
       _BEYOND, depends=("value-hji",), requires_capture=True,
       methods=("lower-straight-line", "upper-feedback", "consistency", "filippov-stall"), expected=V,
       expected_reason=("numerical bounds: straight-line evaders against the best reply (lower), three sampled-data pursuer "
                        "feedbacks against the strongest evaders found (upper), the HJI value between them"))

_claim("value-solution", "The corrected synthesis near the y-axis", "beyond the paper",
       "Where the paper's synthesis is not the value (on and beside the y-axis beyond y_c, in Region III), the corrected "
       "synthesis: its singular surfaces, which player is indifferent where, both players' controls, its value V* "
       "against the HJI value and inside the bracket of value-bounds, and its strategies realizing V* in closed loop.",
       _BEYOND, depends=("value-bounds",), requires_capture=True,
       methods=("structure", "value-vs-hji", "inside-bracket", "closed-loop"),
       pending=("structure", "value-vs-hji", "inside-bracket", "closed-loop"), expected=Status.FAILED,
       pending_detail="the corrected synthesis is built in issue 29",
       expected_reason="registered before it is built (issue 29): every method is pending, and a pending method is "
                       "undecided, so the claim is failed")

# --- Corrected statements (CLAIMS.md): `<id>-corrected`, corrects=<id>, decided by the same machinery ----------------
_CORR = "C Corrected statements"
# corrected: optimal_control (universal-surface, partition-ocp)
# partition-ocp-corrected reads partition-ocp's solves from their file cache (optimal_control.partition_solves): the
# runner runs a corrected claim after the claim it corrects (Claim.run_after); run alone it solves them itself
_claim("partition-ocp-corrected", "Partition against minimum-time optimal control, region by region",
       "Sec. 4.2-4.3 (corrected)",
       "Changed against the paper: agreement holds in Regions I and II and around the TS and BS, not in every region, and "
       "the capture-time comparison is one-sided (the OCP value is the evader's best committed straight line against the "
       "pursuer's best reply: a lower bound L on the value). At sampled states of three parameter sets with the barrier "
       "open: (a) in Regions I and II and on both sides of the TS and the BS, L equals the synthesis's V to 1e-5 (1 + V) "
       "wherever the pursuer's two rotation senses do not tie against the line (so the value is at least V there: V is "
       "attained from below; that the pursuer can hold the evader to V is not shown by this method), at a tie (near the "
       "DS) L may lie below V, and no L exceeds V in these strata nor beside the DS; (b) in Region III and beside the US "
       "the synthesis's V (the paper's play: rotate until aligned, then straight, the evader fleeing along the axis) is "
       "not the value: L > V at every sampled state, so the evader forces a later capture by at least L - V; (c) in every "
       "stratum the OCP's first pursuer action against the evader's best line equals the partition's, except where the "
       "OCP's two rotation senses tie (beside the DS), which neither confirms nor refutes.",
       _CORR, depends=("table-1",), requires_capture=True, corrects="partition-ocp",
       methods=("agreement", "later-capture", "first-action", "later-capture-certificate"), expected=V,
       expected_reason=("numerical, the same CasADi solves as partition-ocp (309 states by default): L within 1e-5 (1 + V) "
                        "of V at every untied state of Regions I, II, TS and BS; above V at every state of Region III and "
                        "beside the US (by 0.031 to 0.097); first actions agree or tie"),
       cost=2)
_claim("universal-surface-corrected", "The y-axis beyond y_c: straight pursuit against radial flight, which is not optimal",
       "Sec. 4.2, Table 1 (corrected)",
       "Changed against the paper: radial flight is not the evader's optimal play on the y-axis beyond y_c and "
       "(|y| - l)/(Vp - Ve) is not the value there. Against radial flight the pursuer's best reply is straight pursuit with "
       "that time; but at every sampled |y| in [1.05, 5] y_c an evader committed to a straight line off the axis forces a "
       "later capture against the pursuer's best reply, so the value exceeds (|y| - l)/(Vp - Ve) by at least that line's "
       "excess; where the HJI state box reaches, the HJI evader's heading at x = 0+ is oblique beyond three error bars, "
       "and the value lies between that lower bound and the guarantee of the best sampled-data pursuer feedback found "
       "(a bound only as far as the evader search goes), with the HJI value in that bracket within its error bar. The "
       "pursuer's optimal first action on the axis is not decided (against a committed oblique line its best reply first "
       "turns toward the line's side).",
       _CORR, depends=("lemma-5", "value-hji"), requires_capture=True, corrects="universal-surface",
       methods=("radial-reply", "line-beats-radial", "oblique-heading", "bracket", "line-beats-radial-certificate"),
       expected=V,
       expected_reason=("numerical: at 9 axis states (|y| = 1.05 to 5 y_c) the best committed line (23.5 to 5.2 deg off the "
                        "axis) beats radial flight by 0.029 to 0.097 (CasADi lower bounds); the HJI heading at x = 0+ is "
                        "22.8 to 14.7 deg, beyond 3 error bars; value-bounds' bracket is consistent at the 4 states inside "
                        "the HJI box"),
       cost=10)
# corrected: section5 (proposition-1)
_claim("proposition-1-corrected", "Proposition 1 where it holds: Regions I and II", "Proposition 1 (corrected)",
       "Changed against the paper: Regions I and II of P(Ve) only (not Region III nor the US, where a straight-line evader "
       "forces a later capture), and the value equality as a numerical two-sided bracket. Against an evader at constant "
       "Ve, at sampled states of Regions I and II: no evader committed to a straight line forces a later capture than "
       "J = J(Pi_P(Ve), Gamma_P(Ve)) against the pursuer's best reply (lower bound L <= J + 1e-5 (1 + J)); the strongest "
       "evaders searched force no later capture than J + 2 dt against the best sampled-data pursuer feedback (upper "
       "estimate U, a bound on V only as far as the search goes); and J agrees with the HJI value within one error bar. "
       "Where L reaches J, V lies in [L, U] with J, so |J - V| <= U - L; beside the DS the committed line stays below J "
       "and only the HJI value speaks for J = V. Not shown: that Pi_P(Ve) guarantees J against every evader.",
       _CORR, depends=("table-1", "value-hji"), requires_capture=True, corrects="proposition-1",
       methods=("lower-bound-lines", "upper-bound-feedback", "hji-within-bars"), expected=V,
       expected_reason=("on value-bounds' 17 states of Regions I and II of P(0.3) no straight line forces more than J (it "
                        "reaches J at 14, falls short beside the DS at 3), the best sampled pursuer captures by J + 2 dt "
                        "(at (0.375, 3.125) l next to the axis only with the hold halved: U - J = 0.021 at dt = 0.01, "
                        "0.002 at dt = 0.005, a sampling effect) and the HJI value agrees within one bar at all 17"),
       cost=10)
# corrected: camera (mirror-table)
_claim("mirror-table-corrected", "Mirror parameters (xi, psi), corrected", "Sec. 6.1, table",
       "With d_fv read as p = b^2/(2a) (a quarter of the latus rectum) for the hyperbolic mirror, the hyperbolic entry "
       "(xi, psi) = (d/sqrt(d^2+4p^2), d(2p-1)/sqrt(d^2+4p^2)) (the printed psi with the sign of 2 d_fv - 1 flipped) and "
       "the parabolic entry (1, 2 d_fv - 1) as printed are the unified-model parameters of the mirrors (pinhole at the "
       "second focus with focal length d; orthographic camera), for every d > 0, d_fv > 0.",
       _CORR, depends=("observation-6-1",), methods=("sympy-closed-form", "ray-trace"), expected=C,
       certifying=("sympy-closed-form",), corrects="mirror-table",
       expected_reason=("SymPy proves both entries from the mirrors' closed forms (exact); ray traces of 6 + 6 mirrors "
                        "reproduce them with scale 1 as a cross-check"))
_claim("image-robustness-corrected", "Cost and robustness of the image law, corrected", "Abstract; Sec. 6.3, Sec. 7",
       "The image law decides in well under a microsecond per decision (vectorized), less than the 7 x 8 linear solve "
       "alone of the seven-point estimate it avoids; each decision is robust to pixel noise (misclassification only "
       "within 2 sigma of a boundary image, none beyond 6 sigma, sigma <= 16 px). Changed against the paper: closed-loop "
       "robustness holds not for the law as printed (it chatters on the US under any pixel noise and loses capture, "
       "decided in image-robustness) but for the law modified by an 8 px hysteresis band and straight driving within "
       "8 px of the US image: it captures from every sampled start (fixed-step loop, 10 fps, against "
       "Gamma_P(Ve_max)) under pixel noise sigma <= 8 px, and under missed detections with hold-the-last-action for "
       "detection probability p >= 0.5 (independent) and p >= 0.7 (bursts of mean 5 frames).",
       _CORR, depends=("theorem-3",), requires_capture=True,
       methods=("decision-cost", "misclassification-vs-noise", "band-law-noise", "band-law-occlusion"), expected=V,
       corrects="image-robustness", cost=30,
       expected_reason=("measured and sampled: the cost against a lower bound of the avoided method, the decision-level "
                        "criterion, and 24 starts per noise level and per miss probability in the fixed-step loop"))
# corrected: appendix (lemma-10, theorem-5)
_claim("lemma-10-corrected", "The transition-surface quartic, sign property on (0, phi_TS)", "Lemma 10, Eq. (A.2)",
       "Eliminating s from Eq. (9) gives the quartic (A.2); changed against the paper: the hypothesis 0 < phi < phi_TS is "
       "added, so: if F(r, phi) > 0 and 0 < phi < phi_TS, then r > r_TS(phi), the state is above the TS (in R_R).",
       _CORR, depends=("eq-9",), corrects="lemma-10",
       methods=("resultant-elimination", "sign-property-on-(0,phi_TS)", "ts-segment-arb-certificate"),
       certifying=("resultant-elimination", "ts-segment-arb-certificate"), expected=C, requires_capture=True,
       expected_reason=("the quartic identity is exact (SymPy); F(t X(s)) < 0 on every segment from the origin to a TS point "
                        "X(s), s in [s_c, S], by Arb at the given parameters (so F > 0 => r > r_TS(phi) for every phi in "
                        "[0, phi_TS]); the sampled states with F > 0 in the wedge all lie in the partition's R_R"), cost=8)
_claim("theorem-5-corrected", "State-feedback controls of [17] with the root test", "Theorem 5",
       "Theorem 5 with (1a)/(2a) changed: for phi in (0, phi_TS), rotate iff r >= r_phi = min R_phi (Lemma 4, the test of "
       "Theorem 3), straight iff r < r_phi; (1b), (1c), (2b) as printed. The printed sign test stays right where stated: "
       "(1a) 'F >= 0 => rotate' on all of (0, phi_TS), (2a) 'F < 0 => straight' exactly for phi in [phi*, phi_TS), where "
       "tan phi* is the root of the discriminant of F_phi below which F_phi has three positive roots.",
       _CORR, depends=("lemma-10-corrected", "lemma-11", "lemma-4"), corrects="theorem-5", requires_capture=True,
       methods=("dense-grid-vs-partition", "sign-test-where-valid", "phi-star-exact", "min-root-is-TS-certificate",
                "polar-description-certificate"),
       certifying=("phi-star-exact", "min-root-is-TS-certificate", "polar-description-certificate"), expected=C,
       expected_reason=("proved at the given parameters: min R_phi = r_TS (Arb TS certificate) and the polar description "
                        "of the partition (certified) make the root test the partition wherever Theorem 5 assigns a control "
                        "((1b), (1c), (2b) are the polar description's barrier clauses); the exact root counts along "
                        "x = m y (1 positive root above phi*, 3 simple ones below) decide where the printed sign test is "
                        "right; the dense grid and the sampled sign test are cross-checks"), cost=8)
#: the expected status of every method of every claim at the default parameters (ISSUE 15): "name=status", with
#: "|quick=status" where the quick run differs. Pinned from the runs at the paper's parameters and reviewed; a change
#: is a catalogue decision, like a claim's expectation. A method a check does not report counts as skipped.
METHOD_EXPECTATIONS = {
    "eq-1": "sympy-derivation=certified",
    "eq-2": "sympy-derivation=certified exact-polytope-image=certified",
    "isaacs-hamiltonian": "sympy-derivation=certified eq-8-printed-vs-derived=certified",
    "adjoint": "sympy-derivation=certified ocp-multipliers=verified",
    "usable-part": ("sympy-derivation=certified S-printed-vs-derived=certified BS-tangent-at-BUP=certified "
                    "geometric-partition=verified"),
    "table-1": "symmetry=certified synthesis=verified characteristics-vs-partition=verified",
    "universal-surface": ("radial-flight-consistency=verified evader-optimality-ocp=refuted "
                          "reply-bound-witness=refuted"),
    "dispersal-surface": "mirror-tie=verified hji-corner=verified|quick=skipped",
    "partition-ocp": ("first-action=verified capture-time=refuted general-confirms-structure=verified "
                      "reply-bound-witness=refuted"),
    "lemma-1": ("proof-steps=certified dense-sampling=verified ocp=verified inclusion-arb-certificate=certified "
                "inclusion-parameter-box=certified"),
    "eq-9": "sympy-derivation=certified end-points=certified characteristics=verified",
    "remark-2": "dense-sampling=verified from-lemma-1-certificate=certified",
    "theorem-1": "exact-simulation=verified independent-integration=verified",
    "corollary-1": "exact-simulation-area=verified degrading-evader=verified",
    "proposition-1": ("closed-loop-vs-synthesis=verified closed-loop-vs-ocp=refuted "
                      "closed-loop-vs-hji=failed|quick=verified reply-bound-witness=refuted"),
    "proposition-2": "exact-simulation-grid=verified",
    "lemma-2": "return-map-root=verified long-run=verified pi-vmax-captures=verified fig6-q1=verified",
    "theorem-2": "dense-grid-controls=verified witness-sampling=verified conclusion=verified",
    "observation-6-1": "sympy-non-injective=certified sympy-injectivity=certified round-trip=verified",
    "mirror-table": ("ray-trace-reflection=verified ray-trace-parabolic=verified sympy-closed-form=certified "
                     "ray-trace-hyperbolic-corrected=verified ray-trace-hyperbolic-printed=refuted "
                     "ray-trace-witness=refuted"),
    "proposition-3": "sympy-derivation=certified polar-angle=certified ray-traced-mirrors=verified",
    "lemma-3": "sympy-derivation=certified exact-condition=certified arb-branch-and-bound=certified",
    "proposition-4": "sympy-sign=certified dense-rays=verified",
    "observation-6-2": ("sympy-degree=certified 2a-nonempty=verified 2b-at-most-four=certified "
                        "2c-exactly-one-on-TS=verified 2d-all-above-l-sampled=verified 2d-arb-certificate=certified "
                        "2d-sos-certificate=certified 2a-2c-ts-certificate=certified 2a-2b-root-counts=certified "
                        "2d-parameter-box=certified"),
    "lemma-4": "min-root-vs-TS=verified ts-segment-arb-certificate=certified ts-segment-parameter-box=certified",
    "theorem-3": ("dense-sampling=verified polar-description=verified reduction=certified "
                  "detects-wrong-camera=verified closed-loop=verified polar-description-certificate=certified "
                  "polar-description-parameter-box=certified"),
    "commutative-diagram": "boundary-images=verified image-law-vs-partition=verified reduction-certificate=certified",
    "image-robustness": ("decision-cost=verified misclassification-vs-noise=verified closed-loop-noise=refuted "
                         "occlusion=failed stall-witness=refuted"),
    "theorem-4": ("phase-diagram=verified capture-by-simulation=verified capture-open-side=failed "
                  "escape-viability=verified escape-closed-side=verified capture-closed-side=verified "
                  "hji-capture-basin=verified"),
    "lemma-5": "sympy-derivation=certified y-axis-crossing=certified",
    "lemma-6": "sympy-derivation=certified tau_s-quadrant-I=certified",
    "lemma-7": "sympy-derivation=certified condition-printed-vs-derived=certified phase-diagram=verified",
    "lemma-8": "sympy-derivation=certified s_c-printed-vs-derived=certified",
    "lemma-9": "sympy-derivation=certified",
    "lemma-10": ("resultant-elimination=certified elimination-facts=certified sign-property-as-stated=refuted "
                 "sign-property-on-(0,phi_TS)=verified sign-property=skipped arb-witness=refuted"),
    "lemma-11": "sympy-derivation=certified end-points=certified",
    "theorem-5": "dense-grid-vs-partition=refuted arb-witness=refuted",
    "value-hji": "hji-convergence=verified synthesis-vs-hji=failed|thorough=refuted optimal-play=verified",
    "value-bounds": ("lower-straight-line=verified upper-feedback=verified consistency=verified "
                     "filippov-stall=verified"),
    "value-solution": "structure=skipped value-vs-hji=skipped inside-bracket=skipped closed-loop=skipped",
    "partition-ocp-corrected": ("agreement=verified later-capture=verified first-action=verified "
                                "later-capture-certificate=certified"),
    "universal-surface-corrected": ("radial-reply=verified line-beats-radial=verified oblique-heading=verified "
                                    "bracket=verified line-beats-radial-certificate=certified"),
    "proposition-1-corrected": "lower-bound-lines=verified upper-bound-feedback=verified hji-within-bars=verified",
    "mirror-table-corrected": "sympy-closed-form=certified ray-trace=verified",
    "image-robustness-corrected": ("decision-cost=verified misclassification-vs-noise=verified "
                                   "band-law-noise=verified band-law-occlusion=verified"),
    "lemma-10-corrected": ("resultant-elimination=certified sign-property-on-(0,phi_TS)=verified "
                           "ts-segment-arb-certificate=certified"),
    "theorem-5-corrected": ("dense-grid-vs-partition=verified sign-test-where-valid=verified phi-star-exact=certified "
                            "min-root-is-TS-certificate=certified polar-description-certificate=certified"),
}


def _pin_methods(table: dict[str, str]) -> None:
    """Attach :data:`METHOD_EXPECTATIONS` to the claims (``Claim.expected_methods``; names must be declared)."""
    for cid, spec in table.items():
        base, at = [], []
        for token in spec.split():
            name, _, rest = token.partition("=")
            default, *overrides = rest.split("|")
            base.append((name, Status(default)))
            for o in overrides:
                depth, _, st = o.partition("=")
                at.append((depth, name, Status(st)))
        REGISTRY.pin_methods(cid, base, at)


_pin_methods(METHOD_EXPECTATIONS)
