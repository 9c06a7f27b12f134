"""The level-set solve of :mod:`verify.paper.game.hji`, run in a fresh interpreter (``python -m verify.paper.game._hji_worker``).

JAX is multithreaded and not fork-safe, so it is imported only here, in a process of its own
that nothing forks: the claims' worker pool never holds a JAX runtime. Input: a JSON list of
specs (:class:`verify.paper.game.hji.GridSpec` as a dict) and output paths; output: one ``.npz`` per spec.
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
    dyn = _dynamics(spec)
    settings = hj.SolverSettings.with_accuracy(spec.get("accuracy", "very_high"),
                                               hamiltonian_postprocessor=hj.solver.backwards_reachable_tube)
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
        values = hj.step(settings, dyn, grid, -t, values, -t_next, progress_bar=False)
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
