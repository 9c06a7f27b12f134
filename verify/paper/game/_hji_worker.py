"""The level-set solve of :mod:`verify.paper.game.hji`, run in a fresh interpreter (``python -m verify.paper.game._hji_worker``).

JAX is multithreaded and not fork-safe, so it is imported only here, in a process of its own
that nothing forks: the claims' worker pool never holds a JAX runtime. Input: a JSON list of
specs (:class:`verify.paper.game.hji.GridSpec` as a dict) and output paths; output: one ``.npz`` per spec.

Two numerical Hamiltonians (``spec["scheme"]``), both on ``hj_reachability``'s grid, boundary conditions and WENO5
one-sided derivatives:

* ``"lax-friedrichs"``: the library's own step (``hj_reachability.step``: Lax-Friedrichs dissipation, TVD-RK3).
* ``"godunov"``: Godunov's flux in ``x`` (the exact extremum of ``H`` over the interval of the two one-sided
  ``x``-derivatives, :func:`godunov_x_hamiltonian`) with Lax-Friedrichs dissipation in ``y``, stepped by the same
  TVD-RK3 at the same CFL number. Why: the value has a convex kink on the y-axis beyond ``y_c`` (the tracking
  surface), and there Lax-Friedrichs evaluates ``H`` at the average gradient ``(0, C)`` plus its dissipation, which
  is larger than ``H`` anywhere on the kink's subdifferential, so the front lags on the axis by ``O(h)`` (measured at
  the paper's parameters: 3.2% of V at ``h = 0.025 l``); Godunov's extremum over the subdifferential is the viscosity
  condition itself (0.18% at the same ``h``). It is monotone and consistent (Crandall-Lions), so it converges to the
  same viscosity solution; ``value-hji`` compares the two schemes' limits.
"""
from __future__ import annotations

import fcntl
import json
import os
import sys
import tempfile
import time

import numpy as np
import sympy as sp

from derivations.model import affine_form
from derivations.symbols import b as b_sym, x as x_sym, y as y_sym
from verify.core.procs import die_with_parent

# lazy imports: JAX (and hj_reachability, which loads it) is imported inside the functions that use it, after
# ``_one_core`` has pinned the process (JAX starts its thread pool on import); tqdm only when a bar is shown.


def _dynamics(spec: dict):
    """Eq. (1) from ``derivations.model.affine_form`` lambdified to JAX: pursuer in the square, evader in the disc."""
    import jax.numpy as jnp
    import hj_reachability as hj
    form = affine_form()
    if any(sp.simplify(e) != 0 for e in form.residual):
        raise RuntimeError("Eq. (1) is not control-affine as derived: the level-set form does not apply")
    num = {b_sym: spec["b"]}
    f0, Gu, Ge = (sp.lambdify((x_sym, y_sym), list(m.subs(num)), jnp) for m in (form.f0, form.G_u, form.G_e))

    def as_array(fn, s, shape):
        # entries are lambdified one by one (constants come back as Python numbers): stack and shape them
        return jnp.stack([jnp.asarray(e, dtype=s.dtype) for e in fn(s[0], s[1])]).reshape(shape)

    Vp, speed = spec["Vp"], spec["speed"]

    class ReducedGame(hj.ControlAndDisturbanceAffineDynamics):
        """The pursuer (wheel speeds, minimizing the capture time) against the evader (velocity, maximizing)."""

        def __init__(self):
            super().__init__("min", "max", hj.sets.Box(jnp.array([-Vp, -Vp]), jnp.array([Vp, Vp])),
                             hj.sets.Ball(jnp.zeros(2), speed))

        def open_loop_dynamics(self, s, t):
            return as_array(f0, s, (2,))

        def control_jacobian(self, s, t):
            return as_array(Gu, s, (2, 2))

        def disturbance_jacobian(self, s, t):
            return as_array(Ge, s, (2, 2))

    return ReducedGame()


def hamiltonian(xp, g, Vp: float, Ve: float, P, Q):
    """``H(q, (P, Q)) = min_u max_e (P, Q) . (G_u u + e)`` of Eq. (1) (``f0 = 0``, the evader's velocity entering as
    the identity; :func:`_affine_parts` checks both): the wheels' box gives ``-Vp sum_i |c_i|`` with
    ``c_i = P g[0][i] + Q g[1][i]``, the evader's disc ``Ve |(P, Q)|``. ``g``: the entries of ``G_u`` at the nodes
    (arrays of the grid's shape); ``xp``: the array module (NumPy or ``jax.numpy``)."""
    return Ve * xp.sqrt(P * P + Q * Q) - Vp * (xp.abs(P * g[0][0] + Q * g[1][0]) + xp.abs(P * g[0][1] + Q * g[1][1]))


def godunov_x_hamiltonian(xp, g, Vp: float, Ve: float, pl, pr, Q):
    """Godunov's numerical Hamiltonian in ``x`` at fixed ``Q``: the maximum of :func:`hamiltonian` over
    ``P in [pl, pr]`` if ``pl <= pr`` (a convex kink), its minimum over ``[pr, pl]`` otherwise (the sign convention of
    the level-set equation ``v_tau = H`` marched in ``tau = -t``).

    Exact, from a finite set of candidates: ``H`` is convex in ``P`` between the zeros of ``c_1, c_2`` (the disc's term
    is convex, the box's term linear there), so its maximum lies at an end of the interval or at a zero of a ``c_i``,
    and its minimum there or at a stationary point of ``Ve sqrt(P^2 + Q^2) - beta P`` with
    ``beta = Vp (s_1 g[0][0] + s_2 g[0][1])`` for one of the four sign patterns ``s_i = +-1``:
    ``P = beta |Q| / sqrt(Ve^2 - beta^2)`` where ``|beta| < Ve``. Every candidate is clipped into the interval, so each
    is a value of ``H`` on it and the extremum over the candidates is the extremum over the interval."""
    lo, hi = xp.minimum(pl, pr), xp.maximum(pl, pr)
    ends = [lo, hi]
    for i in (0, 1):   # the zeros of c_i = P g[0][i] + Q g[1][i]
        a, c = g[0][i], Q * g[1][i]
        safe = xp.where(a != 0, a, 1.0)
        ends.append(xp.clip(xp.where(a != 0, -c / safe, lo), lo, hi))
    at_ends = [hamiltonian(xp, g, Vp, Ve, P, Q) for P in ends]
    inner = []
    for s1 in (-1.0, 1.0):
        for s2 in (-1.0, 1.0):
            ratio = Vp * (s1 * g[0][0] + s2 * g[0][1]) / Ve
            ratio = xp.where(xp.abs(ratio) < 1, ratio, 0.0)
            P = ratio * xp.abs(Q) / xp.sqrt(1 - ratio * ratio)
            inner.append(hamiltonian(xp, g, Vp, Ve, xp.clip(P, lo, hi), Q))
    top = xp.max(xp.stack(at_ends), axis=0)
    bottom = xp.min(xp.stack(at_ends + inner), axis=0)
    return xp.where(pl <= pr, top, bottom)


def _affine_parts(spec: dict):
    """``G_u`` of Eq. (1) (``derivations.model.affine_form``) as a NumPy function of ``(x, y)``, after checking the
    structure :func:`hamiltonian` assumes: no drift and the evader's velocity entering as the identity."""
    form = affine_form()
    if any(sp.simplify(e) != 0 for e in form.residual):
        raise RuntimeError("Eq. (1) is not control-affine as derived: the level-set form does not apply")
    if form.f0 != sp.zeros(2, 1) or form.G_e != sp.eye(2):
        raise RuntimeError("the Godunov flux assumes Eq. (1) without drift and with the evader's velocity as given: "
                           f"f0 = {list(form.f0)}, G_e = {form.G_e.tolist()}")
    return sp.lambdify((x_sym, y_sym), form.G_u.subs({b_sym: spec["b"]}), "numpy")


def _godunov_advance(spec: dict, grid):
    """``advance(t, v, t_target)``: the level-set equation ``v_tau = min(H_num, 0)`` (the backward reachable tube)
    marched from ``tau = t`` to ``t_target`` by TVD-RK3 (Shu-Osher, as ``hj_reachability``'s) at CFL 0.75 with
    ``H_num`` = :func:`godunov_x_hamiltonian` at the mean ``y``-derivative plus Lax-Friedrichs dissipation in ``y``
    (the library's coefficients ``alpha_i = Vp sum_j |G_u[i, j]| + Ve``, which also set the time step)."""
    import jax
    import jax.numpy as jnp
    import hj_reachability as hj

    Gu = _affine_parts(spec)
    Vp, Ve = spec["Vp"], spec["speed"]
    X, Y = np.meshgrid(*[np.asarray(c, dtype=np.float64) for c in grid.coordinate_vectors], indexing="ij")
    G = Gu(X, Y)
    g = [[jnp.asarray(np.broadcast_to(np.asarray(G[i][j], dtype=np.float64), X.shape), dtype=grid.states.dtype)
          for j in range(2)] for i in range(2)]
    alpha_x = Vp * (jnp.abs(g[0][0]) + jnp.abs(g[0][1])) + Ve
    alpha_y = Vp * (jnp.abs(g[1][0]) + jnp.abs(g[1][1])) + Ve
    hx, hy = grid.spacings
    dt_max = 0.75 / jnp.max(alpha_x / hx + alpha_y / hy)
    weno = hj.finite_differences.upwind_first.WENO5

    def rate(v):
        left, right = grid.upwind_grad_values(weno, v)
        ql, qr = left[..., 1], right[..., 1]
        H = godunov_x_hamiltonian(jnp, g, Vp, Ve, left[..., 0], right[..., 0], (ql + qr) / 2)
        return jnp.minimum(H + alpha_y * (qr - ql) / 2, 0.0)

    @jax.jit
    def advance(t, v, t_target):
        def stage(tv):
            t, v = tv
            d = jnp.minimum(dt_max, t_target - t)
            v1 = v + d * rate(v)
            v2 = 0.75 * v + 0.25 * (v1 + d * rate(v1))
            return t + d, v / 3 + 2 / 3 * (v2 + d * rate(v2))
        return jax.lax.while_loop(lambda tv: tv[0] < t_target, stage, (t, v))[1]

    return advance


def _mirror_low_end(v, pad_width):
    """Reflect about the first node (the symmetry axis) and extrapolate linearly at the far end."""
    import jax.numpy as jnp
    far = v[-1] + (v[-1] - v[-2]) * jnp.arange(1, pad_width + 1)
    return jnp.concatenate([v[pad_width:0:-1], v, far])


def solve(spec: dict, progress: bool = True) -> dict:
    """First-reach time of the capture disc on the grid of ``spec`` (folded in snapshot by snapshot)."""
    import jax
    import jax.numpy as jnp
    import hj_reachability as hj

    jax.config.update("jax_enable_x64", bool(spec.get("x64", False)))
    h, xm, ym, horizon, l = spec["h"], spec["x_max"], spec["y_max"], spec["horizon"], spec["l"]
    nx, ny = int(round(xm / h)) + 1, int(round(ym / h)) + 1
    if spec["domain"] == "quarter":
        box = hj.sets.Box(jnp.array([0.0, 0.0]), jnp.array([(nx - 1) * h, (ny - 1) * h]))
        grid = hj.Grid.from_lattice_parameters_and_boundary_conditions(
            box, (nx, ny), boundary_conditions=(_mirror_low_end, _mirror_low_end))
    else:
        box = hj.sets.Box(jnp.array([-(nx - 1) * h, -(ny - 1) * h]), jnp.array([(nx - 1) * h, (ny - 1) * h]))
        grid = hj.Grid.from_lattice_parameters_and_boundary_conditions(box, (2 * nx - 1, 2 * ny - 1))
    scheme = spec.get("scheme", "godunov")
    if scheme == "lax-friedrichs":
        dyn = _dynamics(spec)
        settings = hj.SolverSettings.with_accuracy(spec.get("accuracy", "very_high"),
                                                   hamiltonian_postprocessor=hj.solver.backwards_reachable_tube)
        advance = lambda t, v, t_next: hj.step(settings, dyn, grid, -t, v, -t_next, progress_bar=False)
    elif scheme == "godunov":
        advance = _godunov_advance(spec, grid)
    else:
        raise ValueError(f"scheme: 'godunov' or 'lax-friedrichs', got {scheme!r}")
    values = jnp.linalg.norm(grid.states, axis=-1) - l
    prev = np.asarray(values, dtype=np.float64)
    # captured means |q| <= l, decided in float64 (a float32 |q| - l on the circle can round either way)
    X, Y = (np.asarray(c, dtype=np.float64) for c in np.meshgrid(*grid.coordinate_vectors, indexing="ij"))
    T = np.where(np.hypot(X, Y) <= l * (1 + 1e-6), 0.0, np.inf)
    dt = spec["snapshot"]
    n_snap = int(np.ceil(horizon / dt - 1e-9))
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=n_snap, desc=f"HJI {spec['domain']} h={h:g} V={spec['speed']:g}", unit="snap",
                   file=sys.stderr, leave=False, dynamic_ncols=True)
    t0 = time.perf_counter()
    t = 0.0
    for k in range(n_snap):
        t_next = min(horizon, (k + 1) * dt)
        values = advance(t, values, t_next)
        cur = np.asarray(values, dtype=np.float64)
        crossed = np.isinf(T) & (cur <= 0)
        if crossed.any():
            # the tube's value decreases through zero between snapshots: linear interpolation of the crossing
            a, c = prev[crossed], cur[crossed]
            T[crossed] = t + (t_next - t) * np.where(a > c, a / (a - c), 1.0)
        prev, t = cur, t_next
        if bar is not None:
            bar.update(1)
    if bar is not None:
        bar.close()
    xs, ys = (np.asarray(c, dtype=np.float64) for c in grid.coordinate_vectors)
    return {"T": T, "x": xs, "y": ys, "seconds": time.perf_counter() - t0}


def _one_core() -> None:
    """Keep XLA on one core: its CPU thread pool spins on these small grids. Measured on 2 cores, the finest default
    field (161 x 161) takes 17.6 s wall at 141% CPU unpinned and 17.0 s at 99% pinned, so the second core is pure
    waste that slows the claims running beside the solve.

    Two solvers at once (``value-hji`` and ``theorem-4`` in one run) must not share a core: each takes the first core
    whose lock file (in the temporary directory) no other solver holds, and keeps the lock while it lives.
    ``VERIFY_HJI_PIN=0`` in the environment leaves the solver unpinned (cold claims 174 s against 152-155 s pinned).
    """
    if not hasattr(os, "sched_getaffinity") or os.environ.get("VERIFY_HJI_PIN") == "0":
        return
    cpus = sorted(os.sched_getaffinity(0))
    if len(cpus) < 2:
        return
    for cpu in cpus[::-1]:   # from the last core: the first is busier with the parent and the system
        fh = open(os.path.join(tempfile.gettempdir(), f"verify-hji-cpu{cpu}.lock"), "w")
        try:
            fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            fh.close()
            continue
        _HELD.append(fh)     # held until the process exits
        os.sched_setaffinity(0, {cpu})
        return
    # every core has a solver: leave the scheduler to share them


_HELD: list = []


def main(argv: list[str]) -> int:
    """``argv[0]``: a JSON list of ``{"spec": ..., "out": path}``; each field is written to its ``.npz`` in turn."""
    die_with_parent()   # a run stopped by SIGTERM must not leave the solver computing
    _one_core()         # before JAX starts its thread pool
    jobs = json.loads(open(argv[0], encoding="utf-8").read())
    for job in jobs:
        spec = job["spec"]
        res = solve(spec, progress=spec.get("progress", True))
        np.savez(job["out"], T=res["T"], x=res["x"], y=res["y"], seconds=res["seconds"])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
