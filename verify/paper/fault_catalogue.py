"""The fault catalogue of :mod:`verify.core.faults` (issue 15): data only.

Each entry is one small, plausible code fault, applied by exact text replacement (``old`` occurs exactly once in
``path``, relative to the repository root) to a temporary copy of the tree; ``module`` is the deciding module family,
``kind`` one of ``sign-flip``, ``constant``, ``boundary``, ``swap``, ``off-by-one``, ``logic``; ``note`` says what the
fault breaks, in the paper's terms.
"""

FAULTS = (
    # ----- derivations (SymPy derivations, the printed formulas, the comparison rule) -----------------------------
    {"id": "wheel-map-omega-sign", "module": "derivations", "path": "derivations/model.py",
     "old": "om_ = (u2 - u1) / (2 * b)",
     "new": "om_ = (u1 - u2) / (2 * b)",
     "kind": "sign-flip",
     "note": "Eq. (2) derived with the turn rate's sign reversed, so the derived Eq. (1) rotates the reduced frame "
             "the wrong way and no longer matches the printed kinematics."},
    {"id": "main-equation-evader-sign", "module": "derivations", "path": "derivations/hamiltonian.py",
     "old": "main = sp.simplify(rest.subs(v1, 0)) + Ve * rho - Vp * (sp.Abs(sig1) + sp.Abs(sig2))",
     "new": "main = sp.simplify(rest.subs(v1, 0)) - Ve * rho - Vp * (sp.Abs(sig1) + sp.Abs(sig2))",
     "kind": "sign-flip",
     "note": "Isaacs' main equation min_u max_v H = 0 with the evader's term Ve |grad V| subtracted: the evader "
             "minimizes, and the costate on the usable part is no longer 1/(Vp cos s - Ve)."},
    {"id": "tau-s-one-percent", "module": "derivations", "path": "derivations/paths.py",
     "old": "    tau_s = b * sp.cos(s) / (Vp * sp.sin(s))\n",
     "new": "    tau_s = sp.Rational(101, 100) * b * sp.cos(s) / (Vp * sp.sin(s))\n",
     "kind": "constant",
     "note": "Lemma 6's switching time tau_s = b cos s / (Vp sin s) derived 1% too long, which moves the transition "
             "surface of Eq. (9) outward by about 1%."},
    {"id": "quartic-closed-form-sign", "module": "derivations", "path": "derivations/quartic.py",
     "old": "closed = x**2 * ((b + x) ** 2 + y**2) - (l * (b + x) - b * rho_v * y) ** 2",
     "new": "closed = x**2 * ((b + x) ** 2 + y**2) - (l * (b + x) + b * rho_v * y) ** 2",
     "kind": "sign-flip",
     "note": "Lemma 10's simplified implicit equation of the transition surface gets the rho_v term's sign wrong, so it "
             "is no longer a constant multiple of the elimination ideal's generator."},
    {"id": "printed-eq11-pursuer-sign", "module": "derivations", "path": "derivations/printed.py",
     "old": "-tau * Ve * sp.cos(s) + tau * Vp + l * sp.cos(s)",
     "new": "-tau * Ve * sp.cos(s) - tau * Vp + l * sp.cos(s)",
     "kind": "sign-flip",
     "note": "Eq. (11) transcribed with the pursuer's forward drive reversed (a back arc), so the printed Region I "
             "straight paths no longer match the derived retro-time paths."},
    {"id": "compare-witness-inverted", "module": "derivations", "path": "derivations/compare.py",
     "old": "if abs(dv) > _NONZERO:",
     "new": "if abs(dv) < _NONZERO:",
     "kind": "logic",
     "note": "The printed-versus-derived rule accepts a witness only where the two formulas agree, so real misprints "
             "get no witness and are reported undecided instead of as errata."},

    # ----- synthesis (verify/paper/game/synthesis.py) ---------------------------------------------------------------
    {"id": "synthesis-us-value-sign", "module": "synthesis", "path": "verify/paper/game/synthesis.py",
     "old": "Vv[m], Gx[m], Gy[m], fam_code[m] = (Y[m] - l) / (Vp - V), 0.0, 1.0 / (Vp - V), 2",
     "new": "Vv[m], Gx[m], Gy[m], fam_code[m] = (Y[m] - l) / (Vp + V), 0.0, 1.0 / (Vp - V), 2",
     "kind": "sign-flip",
     "note": "The value on the universal surface is computed as (y - l)/(Vp + Ve) instead of (y - l)/(Vp - Ve), "
             "as if the evader ran toward the pursuer along the axis."},
    {"id": "synthesis-region1-costate-sign", "module": "synthesis", "path": "verify/paper/game/synthesis.py",
     "old": "rho = 1.0 / (Vp * ny - V)",
     "new": "rho = 1.0 / (Vp * ny + V)",
     "kind": "sign-flip",
     "note": "The Region I costate magnitude is 1/(Vp cos s + Ve) instead of 1/(Vp cos s - Ve), so grad V there "
             "violates the main equation."},
    {"id": "synthesis-fan-start-value", "module": "synthesis", "path": "verify/paper/game/synthesis.py",
     "old": "lambda q: np.full_like(q, l / V))",
     "new": "lambda q: np.full_like(q, 1.01 * l / V))",
     "kind": "constant",
     "note": "The characteristics of the fan at (0, y_c) start from a value 1% above the capture time l/Ve of the "
             "corner, shifting V in that part of the rotation region."},
    {"id": "synthesis-rotation-start-swap", "module": "synthesis", "path": "verify/paper/game/synthesis.py",
     "old": "r0, r1 = x0 - Vs * np.sin(th), y0 - Vs * np.cos(th)",
     "new": "r0, r1 = x0 - Vs * np.cos(th), y0 - Vs * np.sin(th)",
     "kind": "swap",
     "note": "In the rotating families the evader's straight retro-time run uses (cos, sin) of its direction instead "
             "of (sin v2, cos v2), so the characteristics of Regions II and III go the wrong way."},

    # ----- strategies (verify/paper/game/strategies.py) --------------------------------------------------------------
    {"id": "degrading-distance-sign", "module": "strategies", "path": "verify/paper/game/strategies.py",
     "old": "return self.v_min * tau - (self.v0 - self.v_min) * self.tau",
     "new": "return self.v_min * tau + (self.v0 - self.v_min) * self.tau",
     "kind": "sign-flip",
     "note": "The distance run by the degrading (battery) evader gets the wrong sign on its decaying part, so the "
             "evader of Sec. 5's time-varying speed covers less than v_min per unit time."},
    {"id": "instantaneous-partition-ignores-speed", "module": "strategies", "path": "verify/paper/game/strategies.py",
     "old": "_partition_controls(self.partition(self.params.Ve_max), x, y, self._rng, speed=sp)",
     "new": "_partition_controls(self.partition(self.params.Ve_max), x, y, self._rng, speed=None)",
     "kind": "logic",
     "note": "Pi_P(Ve(t)) plays the fixed partition P(Ve_max) instead of the partition of the evader's current speed, "
             "so the strategy Theorem 2 and Lemma 2 are about is no longer played."},
    {"id": "pursuit-law-turn-sign", "module": "strategies", "path": "verify/paper/game/strategies.py",
     "old": "om = -ahead * np.clip(bearing / self.phi0, -1.0, 1.0) * Vp / b",
     "new": "om = ahead * np.clip(bearing / self.phi0, -1.0, 1.0) * Vp / b",
     "kind": "sign-flip",
     "note": "The continuous pursuit law turns away from the evader's bearing instead of toward it, so the guaranteed "
             "capture time of value-bounds is no longer a guarantee."},
    {"id": "switching-speed-edge-side", "module": "strategies", "path": "verify/paper/game/strategies.py",
     "old": "return np.asarray(self.speeds, float)[np.searchsorted(self.times, u, side=\"right\")]",
     "new": "return np.asarray(self.speeds, float)[np.searchsorted(self.times, u, side=\"left\")]",
     "kind": "boundary",
     "note": "A switching schedule reports the old speed at the switching instant itself (the left limit instead of the "
             "right one), so the segment that starts at a speed change runs at the wrong speed."},

    # ----- OCP (verify/paper/ocp.py) ---------------------------------------------------------------------------------
    {"id": "ocp-straight-heading-swap", "module": "ocp", "path": "verify/paper/ocp.py",
     "old": "wx, wy = ex - drive * Vp * np.cos(th), ey - drive * Vp * np.sin(th)",
     "new": "wx, wy = ex - drive * Vp * np.sin(th), ey - drive * Vp * np.cos(th)",
     "kind": "swap",
     "note": "The closed-form capture time of the rotate-then-straight reply drives the pursuer along (sin, cos) of its "
             "heading, so after no rotation it moves sideways instead of along its axis."},
    {"id": "ocp-arc-midpoint-sign", "module": "ocp", "path": "verify/paper/ocp.py",
     "old": "mid = Xs[2, k] + z",
     "new": "mid = Xs[2, k] - z",
     "kind": "sign-flip",
     "note": "The multiple-shooting NLP integrates each constant-control arc with the mid-arc heading on the wrong side, "
             "so the general minimum-time solution follows wrong unicycle kinematics."},
    {"id": "ocp-turn-tie-or", "module": "ocp", "path": "verify/paper/ocp.py",
     "old": "return abs(cw - ccw) <= tol and max(cw, ccw) < none - tol",
     "new": "return abs(cw - ccw) <= tol or max(cw, ccw) < none - tol",
     "kind": "logic",
     "note": "A first action counts as a tie between the two rotation senses whenever rotating beats driving straight, "
             "even when one sense is strictly better, which hides first-action disagreements off the dispersal surface."},
    {"id": "ocp-structured-speed-one-percent", "module": "ocp", "path": "verify/paper/ocp.py",
     "old": "P = p[5] * Vp * t2 * ca.vertcat(ca.cos(th), ca.sin(th))",
     "new": "P = p[5] * 1.01 * Vp * t2 * ca.vertcat(ca.cos(th), ca.sin(th))",
     "kind": "constant",
     "note": "The structured CasADi reply lets the pursuer drive 1% faster than Vp_max, so the optimal-control capture "
             "times fall about 1% below the game value."},

    # ----- camera (verify/paper/image/mirrors.py, projection.py, strategy.py) ----------------------------------------
    {"id": "mirror-reflection-sign", "module": "camera", "path": "verify/paper/image/mirrors.py",
     "old": "rR, rz = iR - 2 * dot * nR, iz - 2 * dot * nz",
     "new": "rR, rz = iR + 2 * dot * nR, iz + 2 * dot * nz",
     "kind": "sign-flip",
     "note": "The ray trace reflects with r = i + 2 (i.n) n instead of the law of reflection r = i - 2 (i.n) n, so the "
             "traced mirror images that test the Sec. 6.1 table are wrong."},
    {"id": "parabolic-slope-constant", "module": "camera", "path": "verify/paper/image/mirrors.py",
     "old": "return R / (2 * self.f)",
     "new": "return R / (4 * self.f)",
     "kind": "constant",
     "note": "The paraboloid's slope h'(R) = R/(2f) is computed as R/(4f), so the traced parabolic mirror uses wrong "
             "normals and no longer matches the unified model with xi = 1."},
    {"id": "corrected-hyperbolic-psi-sign", "module": "camera", "path": "verify/paper/image/projection.py",
     "old": "return d / q, d * (2 * d_fv - 1) / q",
     "new": "return d / q, d * (1 - 2 * d_fv) / q",
     "kind": "sign-flip",
     "note": "The corrected hyperbolic entry psi = d(2 d_fv - 1)/sqrt(d^2 + 4 d_fv^2) reverts to the printed sign, so "
             "the corrected table no longer reproduces the ray-traced mirror."},
    {"id": "inverse-radius-root", "module": "camera", "path": "verify/paper/image/projection.py",
     "old": "(_kabs + _xi * sp.sqrt(_kabs**2 + _rb**2 * (1 - _xi**2)))",
     "new": "(_kabs - _xi * sp.sqrt(_kabs**2 + _rb**2 * (1 - _xi**2)))",
     "kind": "sign-flip",
     "note": "The inverse of Proposition 3's radial map g takes the other root of the quadratic, so reconstructing the "
             "state radius from the image radius is wrong."},
    {"id": "image-law-polar-angle-swap", "module": "camera", "path": "verify/paper/image/strategy.py",
     "old": "ph = np.arctan2(X, Y)",
     "new": "ph = np.arctan2(Y, X)",
     "kind": "swap",
     "note": "The image law of Theorem 3 measures phi_bar from the x-axis instead of the y-axis, so it compares r_bar "
             "with the image of the wrong boundary ray."},

    # ----- certify (verify/paper/certify/*) --------------------------------------------------------------------------
    {"id": "prover-monotone-wrong-end", "module": "certify", "path": "verify/prover/arb.py",
     "old": "red_hi[i] = lo[i]",
     "new": "red_lo[i] = hi[i]",
     "kind": "swap",
     "note": "The branch-and-bound's monotonicity reduction keeps the upper end point of a coordinate in which f "
             "increases, where f is largest, so its lower bounds are unsound and it can certify false inequalities."},
    {"id": "prover-dyadic-above-off-by-one", "module": "certify", "path": "verify/prover/arb.py",
     "old": "q = fmpq(n + 1, 1 << bits)",
     "new": "q = fmpq(n, 1 << bits)",
     "kind": "off-by-one",
     "note": "The dyadic rounding of an enclosure's upper end drops the +1 ulp, so the rational t_max above a claimed "
             "value is not above it and the certified bounds built on it cannot be stated."},
    {"id": "sos-ldl-update-sign", "module": "certify", "path": "verify/prover/arb.py",
     "old": "A[i][j] -= f * A[k][j]",
     "new": "A[i][j] += f * A[k][j]",
     "kind": "sign-flip",
     "note": "The exact LDL^T that validates the Gram matrices of the Putinar certificate adds the elimination term "
             "instead of subtracting it, so positive definiteness of Observation 6.2's SOS certificate is misjudged."},
    {"id": "sturm-remainder-sign", "module": "certify", "path": "verify/prover/roots.py",
     "old": "chain.append(-r)",
     "new": "chain.append(r)",
     "kind": "sign-flip",
     "note": "The Sturm chain uses rem(q_{k-1}, q_k) instead of its negative, so the exact root counts behind "
             "Observation 6.2 (2b) and the wedge of Theorem 5 are wrong."},
    {"id": "wedge-multiple-roots-boundary", "module": "certify", "path": "verify/paper/certify/lemma10.py",
     "old": "multi = [i for i, n in enumerate(counts) if n > 1]",
     "new": "multi = [i for i, n in enumerate(counts) if n >= 1]",
     "kind": "boundary",
     "note": "The exact sign-test wedge counts a piece with one positive root of F_phi as having several, so phi* (the "
             "end of the wedge where the printed sign test of Theorem 5 fails) moves to phi_TS."},
    {"id": "us-value-enclosure-sign", "module": "certify", "path": "verify/paper/certify/reply_values.py",
     "old": "return (abs(yy) - l) / (Vp - v)",
     "new": "return (abs(yy) + l) / (Vp - v)",
     "kind": "sign-flip",
     "note": "The exact printed value on the universal surface is taken as (|y| + l)/(Vp - Ve), above the true "
             "(|y| - l)/(Vp - Ve), so the rigorous witnesses that the straight-line evader beats it fail."},

    # ----- registry (the status rule) --------------------------------------------------------------------------
    {"id": "summarize-any-certified", "module": "registry", "path": "verify/core/rules.py",
     "old": "if all(s is Status.CERTIFIED for s in ran):",
     "new": "if any(s is Status.CERTIFIED for s in ran):",
     "kind": "logic",
     "note": "The status rule calls a claim certified when any one of its methods certified, so claims whose other "
             "methods only verified numerically are promoted to certified."},
    {"id": "method-deviations-key-swap", "module": "registry", "path": "verify/core/rules.py",
     "old": "ran = {m.get(\"name\"): m.get(\"status\") for m in",
     "new": "ran = {m.get(\"status\"): m.get(\"name\") for m in",
     "kind": "swap",
     "note": "The method-level expectations look methods up by status instead of by name, so every pinned method reads "
             "as not reported (skipped) and the method rule misjudges every claim."},
    {"id": "deviates-and-instead-of-or", "module": "registry", "path": "verify/core/rules.py",
     "old": "return record.get(\"status\") != record.get(\"expected\") or bool(method_deviations(record))",
     "new": "return record.get(\"status\") != record.get(\"expected\") and bool(method_deviations(record))",
     "kind": "logic",
     "note": "A run deviates only when a claim's status and one of its methods both differ from the catalogue, so a "
             "wrong claim status alone, or a regression inside a refuted claim's confirming methods, passes."},

    # ----- HJI (verify/paper/game/hji.py) ----------------------------------------------------------------------------
    {"id": "hji-pursuer-wheels-swap", "module": "hji", "path": "verify/paper/game/hji.py",
     "old": "return -Vp * np.sign(s1), -Vp * np.sign(s2)",
     "new": "return -Vp * np.sign(s2), -Vp * np.sign(s1)",
     "kind": "swap",
     "note": "The HJI pursuer applies u1 = -Vp sign(sigma2) and u2 = -Vp sign(sigma1), its wheels swapped, so it turns "
             "away from the minimizing control of Eq. (8)."},
    {"id": "hji-richardson-sign", "module": "hji", "path": "verify/paper/game/hji.py",
     "old": "value = np.where(mono, T[2] - d2 / denom, T[2])",
     "new": "value = np.where(mono, T[2] + d2 / denom, T[2])",
     "kind": "sign-flip",
     "note": "The Richardson extrapolation of the level-set capture time steps away from the grid limit instead of "
             "toward it, biasing the independent HJI value the synthesis is compared with."},

    {"id": "hji-godunov-extremum-swap", "module": "hji", "path": "verify/paper/game/_hji_worker.py",
     "old": "return xp.where(pl <= pr, top, bottom)",
     "new": "return xp.where(pl <= pr, bottom, top)",
     "kind": "swap",
     "note": "The level-set solve's Godunov flux takes the minimum of H over the one-sided derivatives' interval at a "
             "convex kink and the maximum at a concave one, the reverse of the viscosity condition, so the reference "
             "HJI value the synthesis and V* are compared with is a different function."},

    # ----- the tracking pursuers' guarantees (verify/paper/game/tracking.py) ----------------------------------------
    {"id": "ts-entry-guarantee-short", "module": "strategies", "path": "verify/paper/game/tracking.py",
     "old": "        return (np.where(on_ts, tx, self.end[0] + w * (self.bup[0] - self.end[0])),\n"
            "                np.where(on_ts, ty, self.end[1] + w * (self.bup[1] - self.end[1])),\n"
            "                np.where(on_ts, tt, self.end_time * (1.0 - w)))",
     "new": "        return (np.where(on_ts, tx, self.end[0] + w * (self.bup[0] - self.end[0])),\n"
            "                np.where(on_ts, ty, self.end[1] + w * (self.bup[1] - self.end[1])),\n"
            "                np.where(on_ts, 0.995 * tt, self.end_time * (1.0 - w)))",
     "kind": "constant",
     "note": "The straight drive's guarantee from a TS point, tau_s(s), taken 0.5% short in the rotate-to-TS pursuer's "
             "guarantee, so the bound it gives in Region II falls below the value there."},

    # ----- cycle (verify/paper/game/cycle.py) ------------------------------------------------------------------------
    {"id": "cycle-schedule-speeds-swap", "module": "cycle", "path": "verify/paper/game/cycle.py",
     "old": "return cls((float(t_A),), (params.Ve_max, params.Ve), period=float(t_A) + float(t_B))",
     "new": "return cls((float(t_A),), (params.Ve, params.Ve_max), period=float(t_A) + float(t_B))",
     "kind": "swap",
     "note": "Lemma 2's evader runs at Ve during the rotating phase A and at Ve_max during the straight phase B, the "
             "reverse of the schedule that closes the non-capturing cycle."},
    {"id": "cycle-phase-b-velocity-sign", "module": "cycle", "path": "verify/paper/game/cycle.py",
     "old": "return np.stack([om * y + p.Ve * sx, -om * x - nu + p.Ve * cy])",
     "new": "return np.stack([om * y + p.Ve * sx, -om * x + nu + p.Ve * cy])",
     "kind": "sign-flip",
     "note": "Phase B's reduced velocity of Eq. (1) gets the pursuer's forward speed with the wrong sign, so the "
             "straight characteristic of P(Ve) through q used to guess Lemma 2's cycle points the wrong way."},
)

FAULTS += (
    # ----- surfaces (verify/paper/game/surfaces.py: the singular surfaces the partition and the checks share) -----------
    {"id": "ts-one-percent-out", "module": "surfaces", "path": "verify/paper/game/surfaces.py",
     "old": "        return self._as_shape(fx(s_), s_), self._as_shape(fy(s_), s_)",
     "new": "        return 1.01 * self._as_shape(fx(s_), s_), 1.01 * self._as_shape(fy(s_), s_)",
     "kind": "constant",
     "note": "The transition surface of Eq. (9) evaluated 1% too far out (the issue's motivating fault): Region I "
             "grows into R_R."},
    {"id": "y-c-one-percent", "module": "surfaces", "path": "verify/paper/game/surfaces.py",
     "old": "        return self.l / self.rho_v\n",
     "new": "        return 1.01 * self.l / self.rho_v\n",
     "kind": "constant",
     "note": "The US starts 1% beyond y_c = l / rho_v (Lemma 5)."},
    {"id": "tau-s-numeric-sign", "module": "surfaces", "path": "verify/paper/game/surfaces.py",
     "old": "        return self.b * np.cos(s_) / (self.Vp * np.sin(s_))",
     "new": "        return self.b * np.cos(s_) / (self.Vp * np.sin(s_)) * 1.01",
     "kind": "constant",
     "note": "Lemma 6's switching time in the numeric surfaces 1% long."},
    {"id": "bup-sin-cos-swap", "module": "surfaces", "path": "verify/paper/game/surfaces.py",
     "old": "        return (self.l * math.sin(S), self.l * math.cos(S))",
     "new": "        return (self.l * math.cos(S), self.l * math.sin(S))",
     "kind": "swap",
     "note": "The boundary of the usable part at (l cos S, l sin S): the barrier starts at the wrong end point."},
    {"id": "phi-ts-atan2-swap", "module": "surfaces", "path": "verify/paper/game/surfaces.py",
     "old": "        return math.atan2(*self.barrier_end)",
     "new": "        return math.atan2(*self.barrier_end[::-1])",
     "kind": "swap",
     "note": "phi_TS, the polar angle of the TS/BS junction, measured from the x-axis instead of the y-axis."},
    {"id": "ts-parameter-bisection-direction", "module": "surfaces", "path": "verify/paper/game/surfaces.py",
     "old": "            below = self.ts_angle(mid) < phi_",
     "new": "            below = self.ts_angle(mid) > phi_",
     "kind": "logic",
     "note": "The bisection for the TS point on a ray moves the wrong way: r_TS(phi) is the end of the arc."},
    {"id": "quartic-root-keeps-negative", "module": "surfaces", "path": "verify/paper/game/surfaces.py",
     "old": "    real = real[real > 0]\n",
     "new": "    real = real[real > -1]\n",
     "kind": "boundary",
     "note": ("R_phi of Observation 6.2 keeps negative roots above -1: min R_phi can be a negative number. The dense "
              "checks re-solve in 60-digit mpmath whenever min R_phi is off r_TS (so their verdicts hold), and "
              "fast-vs-precise-roots counts that fallback: at Ve = 0.3 it fires for phi in (0.52, 1.04), above its "
              "pinned rate (tests/paper/claims/test_fast_vs_precise.py)")},
    # ----- certify (more) -------------------------------------------------------------------------------------------
    {"id": "prover-accepts-negative-bounds", "module": "certify", "path": "verify/prover/arb.py",
     "old": "        if lb is not None and lb > 0:\n",
     "new": "        if lb is not None and lb > -1e-9:\n",
     "kind": "boundary",
     "note": "The branch-and-bound prover accepts boxes whose lower bound is slightly negative (the issue's example)."},
    {"id": "prover-mean-value-radius", "module": "certify", "path": "verify/prover/arb.py",
     "old": "                h = (red_hi[i] - red_lo[i]) / 2\n",
     "new": "                h = (red_hi[i] - red_lo[i]) / 4\n",
     "kind": "constant",
     "note": "The mean-value form with half the box's radius: an unsound lower bound."},
)

FAULTS += (
    # ----- partition (verify/paper/game/partition.py: the analytic partition, Table 1's controls) -------------------------
    {"id": "switch-test-sign", "module": "partition", "path": "verify/paper/game/partition.py",
     "old": "        g_sw = b_sw * dy - Vp_tau * X                    # > 0: before the switch (the TS is 0)",
     "new": "        g_sw = b_sw * dy + Vp_tau * X                    # > 0: before the switch (the TS is 0)",
     "kind": "sign-flip",
     "note": "Lemma 6's switch test with the x term's sign flipped: the TS moves and Region I swallows part of R_R."},
    {"id": "reach-test-sign", "module": "partition", "path": "verify/paper/game/partition.py",
     "old": "        reach = l - V * tau                              # >= 0: not past the y-axis (Lemma 5)",
     "new": "        reach = l + V * tau                              # >= 0: not past the y-axis (Lemma 5)",
     "kind": "sign-flip",
     "note": "Lemma 5's y-axis test always passes: straight paths beyond the axis count as Region I."},
    {"id": "retro-time-larger-root", "module": "partition", "path": "verify/paper/game/partition.py",
     "old": "        tau = C / (B + np.sqrt(disc))                    # the smaller root, no cancellation (nan if disc < 0)",
     "new": "        tau = C / (B - np.sqrt(disc))                    # the smaller root, no cancellation (nan if disc < 0)",
     "kind": "sign-flip",
     "note": "The retro-time of the straight path from the UP takes the other root of the quadratic."},
    {"id": "bs-test-strict", "module": "partition", "path": "verify/paper/game/partition.py",
     "old": "        inside = (B > 0) & (reach >= 0) & (g_sw > 0) & (g_up >= 0)   # nan compares False",
     "new": "        inside = (B > 0) & (reach >= 0) & (g_sw > 0) & (g_up > 0)   # nan compares False",
     "kind": "boundary",
     "note": "The BS itself classified as rotate instead of straight (a measure-zero set).",
     "survives": ("equivalent on every sampled state: the BS has measure zero and no check samples a state exactly on "
                  "it in float arithmetic; the exact polar description (certify/partition.py) states the convention "
                  "separately")},
    {"id": "table1-rotation-direction", "module": "partition", "path": "verify/paper/game/partition.py",
     "old": "    q2 = np.where((region == _I) | (region == _US), Vp, -Vp)",
     "new": "    q2 = np.where((region == _I) | (region == _US), Vp, Vp * 0.99)",
     "kind": "constant",
     "note": "Table 1's rotation in place becomes a slow forward drive on one wheel (u2 = 0.99 Vp instead of -Vp)."},
    {"id": "table1-mirror-wheels", "module": "partition", "path": "verify/paper/game/partition.py",
     "old": "    a = sy * np.where(left, q2, Vp)\n    c = sy * np.where(left, Vp, q2)",
     "new": "    a = sy * np.where(left, Vp, q2)\n    c = sy * np.where(left, q2, Vp)",
     "kind": "swap",
     "note": "The x -> -x symmetry of Eq. (1) applied the wrong way: the wheels are swapped on the wrong half plane."},
    # ----- simulator (verify/paper/game/play/: the closed-loop engine, its shared motions and its event-driven mode) ------
    {"id": "arc-chord-midpoint", "module": "simulator", "path": "verify/paper/game/play/motion.py",
     "old": "    mid = th0 + 0.5 * om * tau\n",
     "new": "    mid = th0 + om * tau\n",
     "kind": "constant",
     "note": "The exact arc's chord taken along the final heading instead of the mean one (arcs with nu and omega both "
             "non-zero)."},
    {"id": "frame-sign", "module": "simulator", "path": "verify/paper/game/play/motion.py",
     "old": "    return (s, -c), (c, s)\n",
     "new": "    return (-s, c), (c, s)\n",
     "kind": "sign-flip",
     "note": "The robot frame's x axis reversed: the reduced state is mirrored."},
    {"id": "closed-form-capture-root", "module": "simulator", "path": "verify/paper/game/play/segment.py",
     "old": "            root = (2 * C) / (-B + np.sqrt(disc))              # the smaller root, without cancellation",
     "new": "            root = (2 * C) / (-B + np.sqrt(disc)) * 1.01       # the smaller root, without cancellation",
     "kind": "constant",
     "note": "The closed-form capture time of a straight or rotating segment 1% late.",
     "survives": ("equivalent: the closed-form root only shortens the event search's horizon; the search's own disc test (|q| > l in Segment._ok) locates the capture to ulps inside it, so a later root changes a play only by a grazing pass that enters and leaves the disc between two samples (none at the sampled starts)")},
    {"id": "capture-radius-strict", "module": "simulator", "path": "verify/paper/game/play/exact.py",
     "old": "        captured = ((hit & (r <= l)) | cap_hit) & ~lost",
     "new": "        captured = ((hit & (r < l)) | cap_hit) & ~lost",
     "kind": "boundary",
     "note": "Capture at the event only strictly inside the disc: an event located exactly on |x| = l continues."},
)
