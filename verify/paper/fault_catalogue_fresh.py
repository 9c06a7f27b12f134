"""Fresh faults for issue 27, item 7: written without reading the checks, the tests or the old catalogue. Data only:
one dict per fault with the fields of verify.core.faults.Fault (id, module, path, old, new, kind, note) and
``batch`` = "fresh-27"; ``kind`` is the blind-spot kind. The first run (2026-12-24) caught 13 of 30; the checks built
for issue 27's items 2-6 since caught 29 (``make faults``, code adce1d4cc0b0); one of them is equivalent since (the
re-solve's conditioning clause), so 28. ``survives`` gives the measured reason of the two equivalent faults; the notes
are as written blind."""

FRESH_FAULTS = (
    # ----- wrong-hypothesis: a predicate deciding whether a hypothesis holds, wrong at the paper's parameters -----
    {"id": "fresh-barrier-closes-polarity-inverted", "module": "params", "path": "verify/paper/params.py",
     "old": "    return rho_v >= math.tan(usable_part_angle(rho_v)) / rho_d",
     "new": "    return rho_v < math.tan(usable_part_angle(rho_v)) / rho_d",
     "kind": "wrong-hypothesis",
     "note": "barrier_closes returns Theorem 4's capture-everywhere condition rho_v < tan(S)/rho_d instead of Lemma 7's "
             "closing condition, so at the paper's (rho_v, rho_d) = (0.6, 0.75) the barrier is said to close and every "
             "hypothesis of an open barrier (capture from everywhere) is judged to fail.",
     "batch": "fresh-27"},
    {"id": "fresh-lemma2-start-partitions-swapped", "module": "simulator", "path": "verify/paper/game/cycle.py",
     "old": "    a, c = L.A.classify(x, y), L.B.classify(x, y)",
     "new": "    a, c = L.B.classify(x, y), L.A.classify(x, y)",
     "kind": "wrong-hypothesis",
     "note": "Lemma 2's hypothesis q in R_S' - R_S is tested with P(Ve) and P(Ve_max) swapped (q in R_S - R_S'), so the "
             "paper's q1 and every start of the barrier band are refused as not satisfying the lemma's hypotheses.",
     "batch": "fresh-27"},
    {"id": "fresh-image-law-hypothesis-on-psi-alone", "module": "image", "path": "verify/paper/image/strategy.py",
     "old": "        if self.camera.k <= 0 and not self.allow_negative:",
     "new": "        if self.camera.psi <= 0 and not self.allow_negative:",
     "kind": "wrong-hypothesis",
     "note": "Theorem 3's (Lemma 3's) hypothesis xi + psi > 0 is tested on psi alone, so a parabolic mirror of the "
             "printed table (psi = 2 d_fv - 1 < 0, xi + psi = 2 d_fv > 0) is refused although g is increasing for it.",
     "batch": "fresh-27"},
    {"id": "fresh-ts-arc-test-ends-at-phi-ts", "module": "surfaces", "path": "verify/paper/game/theorem5.py",
     "old": "    on_ts = plus and surfaces.s_c - 1e-9 <= s_ <= surfaces.usable_part_angle + 1e-9",
     "new": "    on_ts = plus and surfaces.s_c - 1e-9 <= s_ <= surfaces.phi_TS + 1e-9",
     "kind": "wrong-hypothesis",
     "note": "A zero of F read back on Eq. (9) is judged on the TS arc only for UP angles s up to the polar angle phi_TS "
             "of the TS/BS junction instead of the BUP angle S, so TS points with s in (phi_TS, S] are declared off the "
             "TS (Observation 6.2 (2c): exactly one root of F_phi lies on the TS).",
     "batch": "fresh-27"},
    {"id": "fresh-lemma2-crossing-downstream", "module": "simulator", "path": "verify/paper/game/cycle.py",
     "old": "    k = k[along[k + 1] > 0]",
     "new": "    k = k[along[k + 1] < 0]",
     "kind": "wrong-hypothesis",
     "note": "The crossing test of Lemma 2's two-arc cycle keeps the re-crossings of the phase-A orbit with the straight "
             "characteristic of P(Ve) downstream of q instead of upstream, so the test of whether a start admits the "
             "cycle of Fig. 6 answers for the wrong half of the characteristic.",
     "batch": "fresh-27"},

    # ----- smaller-domain: a certificate proving its inequality over less than it claims -----
    {"id": "fresh-reply-bound-circle-short-of-full-turn", "module": "certify", "path": "verify/paper/certify/reply.py",
     "old": "W_RANGE = (fmpq(0), fmpq(63, 10))",
     "new": "W_RANGE = (fmpq(0), fmpq(31, 5))",
     "kind": "smaller-domain",
     "note": "The potential bound G(t, w) > 0 of the straight-line reply is proven for w in [0, 6.2] only, short of a full "
             "turn 2 pi, so the capture points X = E(t) + l (sin w, cos w) on an arc of about 5 degrees of the capture "
             "circle are never checked and the lower bound on the pursuer's best reply is not established.",
     "batch": "fresh-27"},
    {"id": "fresh-ts-segment-arc-stops-below-S", "module": "certify", "path": "verify/paper/certify/lemma10.py",
     "old": "        s_lo, s_hi = _below(sca, 40), dyadic_above(Sa, 40)",
     "new": "        s_lo, s_hi = _below(sca, 40), _below(Sa, 40)",
     "kind": "smaller-domain",
     "note": "The TS-segment certificate (Lemma 10 / Lemma 4 on [0, phi_TS]) proves K > 0 on s up to a dyadic just below "
             "S instead of above it, so the segment to the TS end X(S) at the TS/BS junction is left out of the proof.",
     "batch": "fresh-27"},
    {"id": "fresh-ts-box-certificate-gap-in-u", "module": "certify", "path": "verify/paper/certify/lemma10.py",
     "old": "                setup[\"K\"], {\"u\": (delta, 1), \"t\": (half, 1), **pbox}, max_boxes=max_boxes, **opts)",
     "new": "                setup[\"K\"], {\"u\": (2 * delta, 1), \"t\": (half, 1), **pbox}, max_boxes=max_boxes, **opts)",
     "kind": "smaller-domain",
     "note": "In the parameter-box TS-segment certificate the box A2 starts at u = 1/4 while the derivative box B ends at "
             "u = 1/8, so K > 0 (F(t X(s)) < 0 below the TS, Lemma 4) is never proven on u in [1/8, 1/4], t in [1/2, 1].",
     "batch": "fresh-27"},
    {"id": "fresh-observation-6-2-angle-below-phi-ts", "module": "certify", "path": "verify/paper/certify/paper.py",
     "old": "        phi_hi = dyadic_above(phi_ts, 20)",
     "new": "        phi_hi = -dyadic_above(-phi_ts, 20)",
     "kind": "smaller-domain",
     "note": "Observation 6.2 (2d) (F < 0 on [0, phi_TS] x [0, l], Eq. (A.2)) is proven up to a dyadic angle just below "
             "the enclosure of phi_TS rather than above it, so the rays next to the TS/BS junction are not covered.",
     "batch": "fresh-27"},
    {"id": "fresh-inclusion-ts-extension-stops-at-S", "module": "certify", "path": "verify/paper/certify/inclusion.py",
     "old": "    ss = sc + u * (sp.pi / 2 - sc)",
     "new": "    ss = sc + u * (sp.acos(v) - sc)",
     "kind": "smaller-domain",
     "note": "Lemma 1's inequalities (identity (7) > 0 and x + b > 0) are proven on the TS arc [s_c, S] of each speed only, "
             "not on the extension to pi/2 that the radius-derivative argument needs where the TS of a slower speed lies "
             "beyond the faster speed's S.",
     "batch": "fresh-27"},

    # ----- fast-path: a fast float path with a precise fallback, slightly wrong or with a wrong trigger -----
    {"id": "fresh-image-table-error-measured-at-nodes", "module": "image", "path": "verify/paper/image/strategy.py",
     "old": "        mid = 0.5 * (ph[1:] + ph[:-1])",
     "new": "        mid = ph[1:]",
     "kind": "fast-path",
     "note": "The interpolation error of the g(r_TS(phi)) table is measured at its nodes (where it is zero) instead of "
             "the mid-nodes, so the band in which Theorem 3's image law re-decides with the exact r_TS shrinks to "
             "rounding and states just either side of the TS image are decided by the interpolated boundary.",
     "batch": "fresh-27"},
    {"id": "fresh-quartic-root-pair-gap-threshold", "module": "surfaces", "path": "verify/paper/game/surfaces.py",
     "old": "np.min(np.diff(R) / R[1:]) < 1e-3)",
     "new": "np.min(np.diff(R) / R[1:]) < 1e-6)",
     "kind": "fast-path",
     "note": "r_phi = min R_phi (Lemma 4, Eq. (A.2)) is re-solved in 60-digit mpmath only when two positive roots are "
             "within 1e-6 relative instead of 1e-3, so near phi -> 0, where the TS root and the next one both tend to "
             "y_c, the float64 companion-matrix roots (off by ~sqrt(eps)) are kept.",
     "survives": "equivalent since the re-solve also fires where the smallest root is ill-conditioned (8 kappa eps > "
                 "1e-13, surfaces.ROOT_RTOL; added when min-root-vs-arb, which caught this fault, found the gap clause "
                 "missing such an angle at the edge parameters p11): with the fault, at theorem-5-corrected's 134 quick "
                 "wedge angles the re-solve fires at the same 16 (6 clustered, 10 ill-conditioned instead of 13 and 3) "
                 "and the worst error of r_phi against Arb is the same 2.2e-15",
     "batch": "fresh-27"},
    {"id": "fresh-quartic-small-leading-coefficient-threshold", "module": "surfaces",
     "path": "verify/paper/game/surfaces.py",
     "old": "    if abs(c[0]) < 1e-6 * np.max(np.abs(c)):",
     "new": "    if abs(c[0]) < 1e-10 * np.max(np.abs(c)):",
     "kind": "fast-path",
     "note": "The mpmath fallback of the roots of F_phi (Eq. (A.2)) for a tiny leading coefficient sin^2 phi fires only "
             "below 1e-10 of the largest coefficient instead of 1e-6, so for small phi the companion matrix, which loses "
             "the small roots there, decides R_phi.",
     "survives": "equivalent: measured against Arb, the companion matrix (one Newton step) is as accurate as the "
                  "float64 coefficients allow wherever the 1e-10 threshold hands it angles the 1e-6 one sent to mpmath "
                  "(worst 1.27 eps*cond over 1e-10 <= |c0|/max|c| < 1e-6; mpmath on the same float coefficients is no "
                  "better), and it loses roots only below |c0|/max|c| = 1.7e-15 (400 log-spaced angles per speed), "
                  "inside both thresholds. At the claims' angles: the roots differ at 4 (quick) / 12 (default) of "
                  "observation-6-2's and lemma-4's, worst 0.918 eps*cond with the fault and without it (tolerance 64); "
                  "theorem-5's phi* and root counts unchanged; theorem-5-corrected's r_phi identical at every wedge "
                  "angle (its re-solve decides there; min-root-vs-arb)",
     "batch": "fresh-27"},
    {"id": "fresh-synthesis-kdtree-reach-one-spacing", "module": "synthesis", "path": "verify/paper/game/synthesis.py",
     "old": "            out.append((fam, q, sig, tree, 4.0 * spacing))",
     "new": "            out.append((fam, q, sig, tree, 1.0 * spacing))",
     "kind": "fast-path",
     "note": "The nearest-sample start of the Newton inversion of the rotating characteristics (Regions II, III and the "
             "fan at (0, y_c)) accepts only table samples within one sample spacing, so states between sparse rows of a "
             "family's table are not inverted and get no value (family -1) or the value of another family.",
     "batch": "fresh-27"},
    {"id": "fresh-synthesis-far-inversion-threshold", "module": "synthesis", "path": "verify/paper/game/synthesis.py",
     "old": "unreached & (np.hypot(Xr, Yr) > 0.5 * self.TABLE_RADIUS)",
     "new": "unreached & (np.hypot(Xr, Yr) > 2.0 * self.TABLE_RADIUS)",
     "kind": "fast-path",
     "note": "Region III's inversion from the rotation's own start, the fallback beyond the table's last US start "
             "y0 = 40, fires only beyond radius 80 instead of 20, so Region III states between the table's end and 80 l "
             "are left without a characteristic (V and grad V nan).",
     "batch": "fresh-27"},

    # ----- symmetry: a localized break of x -> -x, y -> -y or time reversal -----
    {"id": "fresh-us-pursuit-bearing-abs-dropped", "module": "strategies", "path": "verify/paper/game/strategies.py",
     "old": "        near = (np.abs(np.arctan2(x, np.abs(y))) < self.phi0) & (u1 != u2)",
     "new": "        near = (np.arctan2(x, np.abs(y)) < self.phi0) & (u1 != u2)",
     "kind": "symmetry",
     "note": "The regularised Pi_P uses the pursuit law beside the y-axis by the signed bearing, so for x < 0 it replaces "
             "every rotation of Table 1 by the pursuit law: the x -> -x mirror (wheels swapped) of the pursuer's feedback "
             "breaks on the left half-plane only.",
     "batch": "fresh-27"},
    {"id": "fresh-image-law-signed-bearing", "module": "image", "path": "verify/paper/image/strategy.py",
     "old": "        ph = np.arctan2(X, Y)                                  # phi_bar in [0, pi/2]",
     "new": "        ph = np.arctan2(xb, Y)                                 # phi_bar in [0, pi/2]",
     "kind": "symmetry",
     "note": "Theorem 3's image law reads the polar angle phi_bar from the signed x_bar, so image points with x_bar < 0 "
             "fall on negative angles and are compared with the wrong boundary image: the law is no longer mirror "
             "symmetric under x -> -x (it differs from the partition on the left half of the image only).",
     "batch": "fresh-27"},
    {"id": "fresh-pursuit-law-turn-sign-behind", "module": "strategies", "path": "verify/paper/game/strategies.py",
     "old": "        om = -ahead * np.clip(bearing / self.phi0, -1.0, 1.0) * Vp / b",
     "new": "        om = -np.clip(bearing / self.phi0, -1.0, 1.0) * Vp / b",
     "kind": "symmetry",
     "note": "The continuous pursuit law turns with the sense of the forward case also when the evader is behind "
             "(y < 0), so driving backward it turns away from the bearing: the y -> -y symmetry of Eq. (1) "
             "(u_i(x, -y) = -u_i(x, y)) breaks on the back half-plane only.",
     "batch": "fresh-27"},
    {"id": "fresh-synthesis-y-mirror-flips-vx", "module": "synthesis", "path": "verify/paper/game/synthesis.py",
     "old": "            Gy = np.where(neg, -Gy, Gy)",
     "new": "            Gx = np.where(neg, -Gx, Gx)",
     "kind": "symmetry",
     "note": "The y -> -y image of grad V flips V_x instead of V_y for y < 0 (a copy of the x -> -x line), so behind the "
             "pursuer V_x is odd and V_y even in y, the reverse of Eq. (1)'s symmetry, and the evader's direction of "
             "Eq. (8) is mirrored wrongly in the lower half-plane only.",
     "batch": "fresh-27"},
    {"id": "fresh-retro-costate-forward-sign", "module": "synthesis", "path": "verify/paper/game/characteristics.py",
     "old": "-(om * ly), -(-om * lx)]",
     "new": "-(om * ly), -om * lx]",
     "kind": "symmetry",
     "note": "The retro-time characteristic integrates the costate's y-component with its forward-time sign, so on the "
             "rotating stretches (omega != 0: Regions II and III) the costate is not the time reversal of the adjoint "
             "equation; the straight paths of Region I (omega = 0) are unchanged.",
     "batch": "fresh-27"},

    # ----- loop: closed-loop and integration loops -----
    {"id": "fresh-sampled-hold-heading-after-pose", "module": "simulator", "path": "verify/paper/game/play/sampled.py",
     "old": "        wx, wy = self.pl.heading(live, x, y, self.th[live], tt, vv)\n"
            "        self.Px[live], self.Py[live], self.th[live] = pose(self.Px[live], self.Py[live], self.th[live], nu, om, dt)",
     "new": "        self.Px[live], self.Py[live], self.th[live] = pose(self.Px[live], self.Py[live], self.th[live], nu, om, dt)\n"
            "        wx, wy = self.pl.heading(live, x, y, self.th[live], tt, vv)",
     "kind": "loop",
     "note": "In the exact sampled-data hold the feedback evader's reduced-frame direction is turned into the world with "
             "the pursuer's heading at the end of the hold instead of its start, so a rotating hold moves the evader in a "
             "direction rotated by omega dt from its feedback.",
     "batch": "fresh-27"},
    {"id": "fresh-exact-sim-speed-jump-not-an-event", "module": "simulator", "path": "verify/paper/game/play/exact.py",
     "old": "        H = np.minimum(np.minimum(t_max[idx] - t, pl.next_change(idx, t) - t), H_cap)",
     "new": "        H = np.minimum(t_max[idx] - t, H_cap)",
     "kind": "loop",
     "note": "The event-driven simulator no longer ends a segment at the evader's speed jumps, so a segment runs across a "
             "jump of Ve(t) at the speed of its start (the schedule's distance assumes no jump inside) and Pi_P(Ve(t)) "
             "keeps the old partition: the switching-speed play of Lemma 2 and Theorem 2 is integrated wrongly.",
     "batch": "fresh-27"},
    {"id": "fresh-rk4-third-stage-from-first", "module": "simulator", "path": "verify/paper/game/play/motion.py",
     "old": "    k3 = rhs(x + 0.5 * dt * k2[0], y + 0.5 * dt * k2[1], nu, om, t + 0.5 * dt)",
     "new": "    k3 = rhs(x + 0.5 * dt * k1[0], y + 0.5 * dt * k1[1], nu, om, t + 0.5 * dt)",
     "kind": "loop",
     "note": "The third Runge-Kutta stage of the fixed-step loop of Eq. (1) (the image claims' loop) is taken from the "
             "first stage's slope, so the step is no longer fourth order and the capture times drift by O(dt^3) per step.",
     "batch": "fresh-27"},
    {"id": "fresh-rotation-limited-hold-max", "module": "simulator", "path": "verify/paper/game/play/sampled.py",
     "old": "    return min(float(dt), max_turn * params.b / params.Vp_max)",
     "new": "    return max(float(dt), max_turn * params.b / params.Vp_max)",
     "kind": "loop",
     "note": "The sampled-data hold is the larger of the hold asked for and the rotation limit max_turn b / Vp, so at "
             "b = 0.75 l the pursuer holds its controls 7.5 times longer than asked and a held rotation overshoots the "
             "evader's bearing.",
     "batch": "fresh-27"},
    {"id": "fresh-switching-speed-left-at-jump", "module": "strategies", "path": "verify/paper/game/strategies.py",
     "old": "        return np.asarray(self.speeds, float)[np.searchsorted(self.times, u, side=\"right\")]",
     "new": "        return np.asarray(self.speeds, float)[np.searchsorted(self.times, u, side=\"left\")]",
     "kind": "loop",
     "note": "A piecewise-constant speed schedule reports the speed before a jump at the jump time itself, and the "
             "simulator starts every segment at a jump, so the segment after a speed change of Ve(t) runs at the old "
             "speed (Lemma 2's phase B at Ve_max, with Pi_P(Ve(t)) on P(Ve_max)).",
     "batch": "fresh-27"},

    # ----- weakening: a change that can only make a check weaker -----
    {"id": "fresh-crosscheck-tolerance-tenfold", "module": "simulator", "path": "verify/paper/game/crosscheck.py",
     "old": "REL_TOL = 1e-8",
     "new": "REL_TOL = 1e-7",
     "kind": "weakening",
     "note": "The independent solve_ivp replay of the closed-loop play accepts capture times and capture points ten "
             "times farther from the exact simulator's (1e-7 (l/Vp + J) instead of 1e-8).",
     "batch": "fresh-27"},
    {"id": "fresh-mirror-relations-stop-at-first-missing", "module": "synthesis",
     "path": "verify/paper/game/symmetry.py",
     "old": "            if q not in here or q_img not in there:\n                continue",
     "new": "            if q not in here or q_img not in there:\n                break",
     "kind": "weakening",
     "note": "The mirror relations of Eq. (1) stop at the first quantity the evaluated function does not return, so a "
             "function giving only the controls (u1, u2) or only the evader's direction has none of its x -> -x and "
             "y -> -y relations checked.",
     "batch": "fresh-27"},
    {"id": "fresh-upper-bound-fan-quarter-turn", "module": "hji", "path": "verify/paper/game/bounds.py",
     "old": "    headings = np.linspace(0, 2 * np.pi, HEADINGS[depth], endpoint=False)",
     "new": "    headings = np.linspace(0, np.pi / 2, HEADINGS[depth], endpoint=False)",
     "kind": "weakening",
     "note": "The fan of straight-line evaders searched against each pursuer feedback of the value's upper bound covers "
             "a quarter turn of world headings instead of the full circle, so the strongest evader is searched in one "
             "quadrant of directions only.",
     "batch": "fresh-27"},
    {"id": "fresh-polar-grid-quadrant-one-only", "module": "partition", "path": "verify/paper/game/sampling.py",
     "old": "    ph = np.linspace(-math.pi, math.pi, n_phi, endpoint=False) + math.pi / n_phi / 2",
     "new": "    ph = np.linspace(0, math.pi / 2, n_phi, endpoint=False) + math.pi / n_phi / 2",
     "kind": "weakening",
     "note": "The polar grid of starts of Section 5's closed-loop games (Proposition 2) and of Theorem 4's capture runs "
             "covers quadrant I only instead of all four quadrants (a quarter of its angular range).",
     "batch": "fresh-27"},
    {"id": "fresh-best-line-fewer-headings", "module": "ocp", "path": "verify/paper/ocp.py",
     "old": "def best_straight_line(params: GameParameters, x0: float, y0: float, speed: float, n_alpha: int = 144,",
     "new": "def best_straight_line(params: GameParameters, x0: float, y0: float, speed: float, n_alpha: int = 36,",
     "kind": "weakening",
     "note": "The evader's best committed straight line (the lower bound on the value against the pursuer's best "
             "rotate-then-straight reply) is scanned over 36 headings instead of 144 before its bounded refinement, so the "
             "refinement may start near a worse local maximum and the lower bound can only get lower.",
     "batch": "fresh-27"},
)
