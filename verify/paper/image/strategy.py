"""The image-based pursuer law of Theorem 3 (Sec. 6.3), all four quadrants, decided from image coordinates only.

A camera of the unified model (``xi``, ``psi``, the reduced-space plane at ``z = z0``) maps a reduced
state ``(x, y)`` to the image point ``(x_bar, y_bar) = lambda(r) (x, y)``, ``lambda = g(r) / r``
(Proposition 3; ``g`` is :func:`derivations.camera.radial_map`, lambdified here, never re-typed).
For ``xi + psi > 0`` the image polar angle equals the state's and ``g`` is strictly increasing
(Lemma 3), so the region of the state is read off the image by comparing ``r_bar`` with the images
of the boundary radii on the ray of angle ``phi_bar``:

* ``phi_bar`` in ``(0, phi_TS]``: straight iff ``r_bar < g(r_TS(phi_bar))`` (the TS rotates);
* ``phi_bar`` in ``(phi_TS, S]``: straight iff ``r_bar <= g(r_B(phi_bar))`` (the BS goes straight);
* ``phi_bar`` in ``(S, pi/2)``: rotate; ``r_bar <= g(l)``: captured;
* ``x_bar = 0``: the y-axis (straight; the US beyond ``g(y_c)``); ``y_bar = 0``: the DS.

These are the conventions of :meth:`verify.paper.game.partition.Partition.classify`; the other quadrants
follow from the signs of ``x_bar``, ``y_bar`` exactly as there. For ``xi + psi < 0`` (possible with
the printed hyperbolic table, ``d_fv > 1``) the image is reflected through the centre and ``g`` is
decreasing (recorded erratum of ``lemma-3`` / ``proposition-3``); the law then gives wrong controls,
and the constructor refuses such a camera unless ``allow_negative=True`` (used by the tests to show
that the disagreement is detected).

Boundary images: ``g(r_B(phi))`` is evaluated exactly (closed form, Eq. (A.3)) per call. ``g(r_TS(phi))``
comes from a table over ``phi`` in ``[0, phi_TS]`` (linear interpolation, ``table_size`` nodes) whose
interpolation error is measured at every mid-node against the exact value; every state whose image
radius lies within ``4 x`` that error (plus ``1e-13`` relative) of the interpolated boundary is
re-decided with the exact ``r_TS`` (the vectorized bisection of
:meth:`verify.paper.game.surfaces.SingularSurfaces.ts_radius`, 60 halvings: exact to rounding). So every
decision is the exact one up to floating-point rounding; the table only makes it cheap.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from verify.paper.game.partition import Partition, Region, regions_of_quadrant_one, table1_controls
from verify.paper.game.play import Match, play_sampled_matches
from verify.paper.params import GameParameters
from verify.paper.image.projection import UnifiedCamera

__all__ = ["HYSTERESIS", "HYSTERESIS_US", "LAW", "REALISTIC_MIRRORS", "Camera", "HysteresisImagePursuer", "ImageDecision",
           "ImageStrategy", "NoisyImagePursuer", "fixed_step_play", "fixed_step_play_many", "frame_noise",
           "image_law_controls", "mirror_camera"]


#: the camera of the image law: one class for the unified model (:class:`verify.paper.image.projection.UnifiedCamera`)
Camera = UnifiedCamera


def mirror_camera(kind: str, d: float, d_fv: float, a: float) -> UnifiedCamera:
    """The camera of the printed Sec. 6.1 table (:meth:`UnifiedCamera.from_table`) at ``z0 = -(a + d)``."""
    return UnifiedCamera.from_table(kind, d, d_fv, a)


#: realistic mirrors in units of the capture radius l (l = robot radius): camera height a above the robot's
#: centre plane, d the focus-to-camera distance, d_fv the focus-to-vertex distance; all give xi + psi > 0
REALISTIC_MIRRORS = {
    "parabolic": {"kind": "parabolic", "d": 0.25, "d_fv": 0.05, "a": 1.2},
    "hyperbolic": {"kind": "hyperbolic", "d": 0.5, "d_fv": 0.08, "a": 1.2},
}


@dataclass(frozen=True)
class ImageDecision:
    """The image law's answer for an array of image points (all arrays have the points' shape).

    ``region`` and ``u1``, ``u2`` follow :class:`verify.paper.game.partition.Classification` (``nan`` inside
    the capture disc's image and on the DS); ``boundary`` is the image radius of the relevant radial
    boundary on the point's ray (``g(r_TS)``, ``g(r_B)`` or ``g(l)``) and ``margin = r_bar - boundary``.
    """

    region: np.ndarray
    u1: np.ndarray
    u2: np.ndarray
    boundary: np.ndarray
    margin: np.ndarray
    exact_fallback: int = 0


@dataclass
class ImageStrategy:
    """Theorem 3 for all quadrants: the pursuer's wheel speeds from the evader's image point alone.

    Parameters
    ----------
    params : the game.
    camera : the :class:`Camera` whose image the law reads (its ``g`` defines the image boundaries).
    speed : the evader speed of the partition (default ``Ve_max``).
    table_size : nodes of the ``g(r_TS(phi))`` table (see the module docstring for its accuracy).
    allow_negative : accept a camera with ``xi + psi <= 0`` (the law is then wrong; for tests).
    seed : fixes the random choice between the two tied rotations on the DS (as ``PartitionStrategy``).
    """

    params: GameParameters
    camera: Camera
    speed: float | None = None
    table_size: int = 16385
    allow_negative: bool = False
    seed: int = 0
    _rng: np.random.Generator = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if self.camera.k <= 0 and not self.allow_negative:
            raise ValueError(f"camera: xi + psi = {self.camera.k} <= 0: g is not increasing (Lemma 3), the law does not apply")
        self.partition = Partition.from_params(self.params, self.speed)
        self.surfaces = self.partition.surfaces
        self._rng = np.random.default_rng(self.seed)
        S = self.surfaces
        self.phi_TS, self.S = S.phi_TS, S.usable_part_angle
        cam = self.camera
        self.g_l, self.g_yc = float(cam.g(S.l)), float(cam.g(S.y_c))
        ph = np.linspace(0.0, self.phi_TS, self.table_size)
        self._tab_phi = ph
        self._tab_g = cam.g(S.ts_radius(ph))
        mid = 0.5 * (ph[1:] + ph[:-1])
        err = np.abs(np.interp(mid, ph, self._tab_g) - cam.g(S.ts_radius(mid)))
        self.table_error = float(np.max(err))
        self.table_band = 4.0 * self.table_error + 1e-13 * float(np.max(np.abs(self._tab_g)))

    # ----- the boundaries in the image -------------------------------------------------------------------
    def ts_image_radius(self, phi_, exact: bool = True):
        """``g(r_TS(phi))`` for ``phi`` in ``[0, phi_TS]``: exact (bisection) or from the table."""
        phi_ = np.asarray(phi_, float)
        if exact:
            return self.camera.g(self.surfaces.ts_radius(phi_))
        return np.interp(phi_, self._tab_phi, self._tab_g)

    def bs_image_radius(self, phi_):
        """``g(r_B(phi))`` for ``phi`` in ``[phi_TS, S]`` (closed form, Eq. (A.3))."""
        return self.camera.g(self.surfaces.barrier_radius(np.asarray(phi_, float)))

    # ----- the decision -------------------------------------------------------------------------------------
    def decide(self, xb, yb, exact: bool = False) -> ImageDecision:
        """Decide at image points ``(x_bar, y_bar)`` (arrays) without reconstructing the state.

        ``exact=True`` evaluates ``g(r_TS(phi_bar))`` by bisection for every point instead of the table
        with its exact fallback (same answers; slower).
        """
        xb, yb = np.broadcast_arrays(np.asarray(xb, float), np.asarray(yb, float))
        X, Y = np.abs(xb), np.abs(yb)
        rb = np.hypot(X, Y)
        ph = np.arctan2(X, Y)                                  # phi_bar in [0, pi/2]
        Vp = self.surfaces.Vp
        bound = np.full(xb.shape, self.g_l)
        ts = ph <= self.phi_TS
        bs = (ph > self.phi_TS) & (ph <= self.S)
        fallback = 0
        if ts.any():
            pt = ph[ts]
            gt = self.ts_image_radius(pt, exact=exact)
            if not exact:
                close = np.abs(rb[ts] - gt) <= self.table_band
                if close.any():
                    gt[close] = self.ts_image_radius(pt[close], exact=True)
                    fallback = int(close.sum())
            bound[ts] = gt
        if bs.any():
            bound[bs] = self.bs_image_radius(ph[bs])
        straight = np.where(ts, rb < bound, bs & (rb <= bound))
        reg = regions_of_quadrant_one(straight, X, Y, rb <= self.g_l, self.g_yc)
        u1, u2 = table1_controls(reg, xb, yb, Vp)
        bound = np.where(ts | bs, bound, self.g_l)
        return ImageDecision(reg, u1, u2, bound, rb - bound, fallback)

    def reconstruct_and_classify(self, xb, yb):
        """The baseline the paper compares against: invert ``g`` to recover ``(x, y)``, then classify the state."""
        xb, yb = np.asarray(xb, float), np.asarray(yb, float)
        rb = np.hypot(xb, yb)
        r_ = self.camera.radius_from_image(rb)
        with np.errstate(invalid="ignore", divide="ignore"):
            s_ = np.where(rb > 0, r_ / rb, 0.0)
        return self.partition.classify(xb * s_, yb * s_)

    # ----- as a pursuer in the simulator ------------------------------------------------------------------
    def _ds(self, xb, d: ImageDecision):
        return self.partition.choose_on_ds(xb, d.region, d.u1, d.u2, self._rng)

    def controls(self, x, y, t=None, speed=None) -> tuple[np.ndarray, np.ndarray]:
        """``(u1, u2)`` at reduced states seen through the camera: project, then decide on the image (closed loop)."""
        xb, yb = self.camera.project_state(x, y)
        return self._ds(xb, self.decide(xb, yb))

    def name(self) -> str:
        """``Pi_Im`` with the camera."""
        c = self.camera
        return f"Pi_Im(xi={c.xi:.4g}, psi={c.psi:.4g}, z0={c.z0:.4g})"


# ----- pixel noise ---------------------------------------------------------------------------------------
def _splitmix(z: np.ndarray) -> np.ndarray:
    z = (z + np.uint64(0x9E3779B97F4A7C15)).astype(np.uint64)
    z = ((z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)).astype(np.uint64)
    z = ((z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)).astype(np.uint64)
    return z ^ (z >> np.uint64(31))


def frame_noise(seed: int, frame) -> tuple[np.ndarray, np.ndarray]:
    """Two independent standard normal numbers per camera frame index: a seeded hash (splitmix64) and Box-Muller.

    Deterministic in ``(seed, frame)``, so the event search of the simulator sees one well-defined
    detection per frame (the detection is the exact projection plus this frame's offset).
    """
    f = np.asarray(frame, dtype=np.int64).astype(np.uint64)
    with np.errstate(over="ignore"):
        base = _splitmix(np.full(f.shape, np.uint64(seed & 0xFFFFFFFF)) * np.uint64(0x100000001B3) + f * np.uint64(2))
        h1, h2 = _splitmix(base), _splitmix(base + np.uint64(1))
    u1 = ((h1 >> np.uint64(11)).astype(np.float64) + 0.5) / 2.0 ** 53
    u2 = ((h2 >> np.uint64(11)).astype(np.float64) + 0.5) / 2.0 ** 53
    rad = np.sqrt(-2.0 * np.log(u1))
    return rad * np.cos(2 * math.pi * u2), rad * np.sin(2 * math.pi * u2)


#: what :func:`image_law_controls` does with a state: the law on the detection, the law with a hysteresis band,
#: or the hysteresis band with straight driving in the band of the US (a modification, not the paper's law)
LAW, HYSTERESIS, HYSTERESIS_US = 0, 1, 2


def image_law_controls(strategy: ImageStrategy, x, y, t, sigma, fps: float, seed: int, band=0.0, kind=LAW,
                       memory=None) -> tuple[np.ndarray, np.ndarray]:
    """The image law on noisy detections, with or without a hysteresis band, for states with their own parameters.

    One vectorized evaluation of what :class:`NoisyImagePursuer` (``kind = LAW``) and
    :class:`HysteresisImagePursuer` (``HYSTERESIS``, ``HYSTERESIS_US``) decide, so that games of
    different noise levels and pursuers can be stepped together (:func:`fixed_step_play_many`).

    Parameters
    ----------
    strategy : ImageStrategy
        The law (its camera makes the detection).
    x, y, t : array_like
        Reduced states and times, shape ``(n,)``.
    sigma : float or array_like
        Gaussian pixel noise in image units, per state (``0``: the exact projection).
    fps, seed : float, int
        The camera's frame rate and the noise seed (:func:`frame_noise` of ``floor(t fps)``), shared by all states.
    band : float or array_like
        The hysteresis band in image units, per state (ignored for ``LAW``).
    kind : int or array_like
        ``LAW``, ``HYSTERESIS`` or ``HYSTERESIS_US``, per state.
    memory : array_like or None
        The previous controls, one row ``(u1, u2)`` per state (``nan``: none), or ``None`` (no memory).

    Returns
    -------
    tuple of numpy.ndarray
        ``(u1, u2)``. A detection inside the capture disc's image drives straight on (``sign(y_bar) Vp``).
        With ``HYSTERESIS`` the previous control is kept within ``band`` of the radial boundary image on the
        detection's ray or of an axis; with ``HYSTERESIS_US`` the pursuer drives straight within ``band`` of
        the US and keeps the previous control within ``band`` of the radial boundary image elsewhere.
    """
    x, y = np.asarray(x, float), np.asarray(y, float)
    t = np.zeros(x.shape) if t is None else np.broadcast_to(np.asarray(t, float), x.shape)
    sigma = np.broadcast_to(np.asarray(sigma, float), x.shape)
    xb, yb = strategy.camera.project_state(x, y)
    noisy = sigma != 0
    if noisy.any():
        n1, n2 = frame_noise(seed, np.floor(t * fps))
        xb, yb = np.where(noisy, xb + sigma * n1, xb), np.where(noisy, yb + sigma * n2, yb)
    d = strategy.decide(xb, yb)
    u1, u2 = strategy._ds(xb, d)
    bad = ~np.isfinite(u1)
    if bad.any():
        sy = np.where(yb[bad] < 0, -1.0, 1.0) * strategy.surfaces.Vp
        u1[bad], u2[bad] = sy, sy
    kind = np.broadcast_to(np.asarray(kind), x.shape)
    if not np.any(kind != LAW):
        return u1, u2
    band = np.broadcast_to(np.asarray(band, float), x.shape)
    us = kind == HYSTERESIS_US
    on = us & (np.abs(xb) < band) & (np.abs(yb) >= strategy.g_yc)
    if on.any():
        sy = np.where(yb < 0, -1.0, 1.0) * strategy.surfaces.Vp
        u1, u2 = np.where(on, sy, u1), np.where(on, sy, u2)
    if memory is None:
        return u1, u2
    m = np.asarray(memory, float).reshape(-1, 2)
    near = np.abs(d.margin) < band
    hold = ((kind == HYSTERESIS) & (near | (np.abs(xb) < band) | (np.abs(yb) < band))) | (us & near & ~on)
    hold &= (band > 0) & (d.region != Region.CAPTURED) & np.isfinite(m[:, 0])
    return np.where(hold, m[:, 0], u1), np.where(hold, m[:, 1], u2)


@dataclass
class NoisyImagePursuer:
    """The image law on noisy detections: Gaussian pixel noise ``sigma`` (image units), one draw per camera frame.

    The noise is a deterministic function of ``(seed, floor(t * fps))`` (:func:`frame_noise`): within a
    frame the detection moves with the state, at a frame boundary the offset jumps. Re-drawing per call is
    not possible in the event-driven simulator (its event search re-evaluates the law at the same time).
    """

    strategy: ImageStrategy
    sigma: float
    fps: float = 30.0
    seed: int = 0

    def detect(self, x, y, t):
        """The noisy image point of reduced states at times ``t``."""
        xb, yb = self.strategy.camera.project_state(x, y)
        if self.sigma == 0:
            return xb, yb
        n1, n2 = frame_noise(self.seed, np.floor(np.asarray(t, float) * self.fps))
        return xb + self.sigma * n1, yb + self.sigma * n2

    def law_parameters(self) -> tuple:
        """``(strategy, fps, seed, sigma, band, kind)``: this pursuer as arguments of :func:`image_law_controls`."""
        return self.strategy, self.fps, self.seed, self.sigma, 0.0, LAW

    def controls(self, x, y, t=None, speed=None) -> tuple[np.ndarray, np.ndarray]:
        """``(u1, u2)`` from the noisy detection (a detection inside the capture disc's image: drive straight on)."""
        return image_law_controls(self.strategy, x, y, t, self.sigma, self.fps, self.seed)


@dataclass
class HysteresisImagePursuer:
    """The image law with a hysteresis band (Sec. 7's future work): keep the previous control near a boundary.

    Within ``band`` (image units) of the radial boundary image on the detection's ray (``|margin| < band``),
    or within ``band`` of an axis (``|x_bar| < band`` or ``|y_bar| < band``, the US/DS side changes), the
    control is the previous one; elsewhere it is the law's. In the engine's sampled-data mode the memory is the
    previous hold's controls (:meth:`hold_controls`, a :class:`~verify.paper.game.play.HoldPursuer`); a direct
    :meth:`controls` call reads ``memory_array`` (one row ``(u1, u2)`` per state). ``nan`` memory (no previous
    control) means the law.
    ``us_layer=True`` (a modification, not the paper's law) drives straight within ``band`` of the US instead.
    """

    noisy: NoisyImagePursuer
    band: float
    memory_array: np.ndarray | None = None
    us_layer: bool = False

    def law_parameters(self) -> tuple:
        """``(strategy, fps, seed, sigma, band, kind)``: this pursuer as arguments of :func:`image_law_controls`."""
        n = self.noisy
        return n.strategy, n.fps, n.seed, n.sigma, self.band, HYSTERESIS_US if self.us_layer else HYSTERESIS

    def controls(self, x, y, t=None, speed=None) -> tuple[np.ndarray, np.ndarray]:
        """``(u1, u2)``: the law outside the band, ``memory`` inside it."""
        st, fps, seed, sigma, band, kind = self.law_parameters()
        return image_law_controls(st, x, y, t, sigma, fps, seed, band, kind, self.memory_array)

    def hold_controls(self, x, y, t, speed, last, games=None) -> tuple[np.ndarray, np.ndarray]:
        """``(u1, u2)`` for one hold of the sampled-data mode, ``last`` the previous hold's controls (or ``None``)."""
        st, fps, seed, sigma, band, kind = self.law_parameters()
        return image_law_controls(st, x, y, t, sigma, fps, seed, band, kind, last)


def fixed_step_play(params: GameParameters, pursuer, evader, x0, y0, dt: float, t_max: float = 30.0,
                    memory: bool = False):
    """FIXED-STEP loop (not the exact simulator): the engine's sampled-data mode with its RK4 integration.

    At every step ``k dt`` the pursuer decides once (a :class:`HysteresisImagePursuer` with ``memory=True``
    receives the previous step's controls of each game); Eq. (1) is integrated by one RK4 step with the
    evader's feedback ``direction_at`` evaluated at each stage at speed ``Ve_max``
    (:func:`verify.paper.game.play.play_sampled_matches`, ``integrator="rk4"``). Capture is detected at step
    ends (capture time interpolated linearly in ``|x|``). This is the loop used for pursuers with memory,
    because the exact simulator evaluates the law on trial states during its event search and a restart per
    segment (one simulator call per segment) is exact but far too slow (about 0.1 s per segment).

    Parameters
    ----------
    params : GameParameters
        The game.
    pursuer : object
        A pursuer (``controls``, or ``hold_controls`` for memory).
    evader : FeedbackEvader
        The evader (``direction_at``).
    x0, y0 : array_like
        Initial reduced states, shape ``(n,)``.
    dt, t_max : float
        The step and the time bound.
    memory : bool
        Give the pursuer its games' previous controls.

    Returns
    -------
    tuple of numpy.ndarray
        ``(capture_time, captured, switches)``; ``capture_time`` is ``nan`` where not captured, ``switches``
        counts control changes per game.
    """
    T, c, sw = fixed_step_play_many(params, [pursuer], evader, x0, y0, dt, t_max=t_max, memory=memory)
    return T[0], c[0], sw[0]


@dataclass(eq=False)
class _FusedLaw:
    """The image law of several pursuers on one strategy, frame rate and seed, as one hold pursuer of the engine:
    per-game noise, band and kind (indexed by the games of its match)."""

    strategy: ImageStrategy
    fps: float
    seed: int
    sigma: np.ndarray
    band: np.ndarray
    kind: np.ndarray

    def hold_controls(self, x, y, t, speed, last, games) -> tuple[np.ndarray, np.ndarray]:
        """:func:`image_law_controls` of the games' pursuers, ``last`` their memory."""
        return image_law_controls(self.strategy, x, y, t, self.sigma[games], self.fps, self.seed, self.band[games],
                                  self.kind[games], last)


def fixed_step_play_many(params: GameParameters, pursuers, evader, x0, y0, dt: float, t_max: float = 30.0,
                         memory: bool = False, detected=None, fps: float | None = None):
    """:func:`fixed_step_play` of every pursuer of ``pursuers`` from the same starts, all games in one lockstep loop.

    Each game is stepped exactly as by :func:`fixed_step_play` (the arithmetic is per game), but the
    evader's feedback is evaluated once per RK4 stage for the games of all pursuers, and pursuers that
    are the image law on one :class:`ImageStrategy`, frame rate and noise seed
    (:class:`NoisyImagePursuer`, :class:`HysteresisImagePursuer`) decide in one call of
    :func:`image_law_controls`; other pursuers are called on their own games. One difference from
    separate runs: a detection exactly on the DS image (``y_bar == 0``) draws its tied rotation from the
    strategy's generator, and those draws come in another order when the games are interleaved.

    Parameters
    ----------
    params : GameParameters
        The game.
    pursuers : sequence
        Pursuers with ``controls(x, y, t, speed)`` (or ``hold_controls``, for memory).
    evader : FeedbackEvader
        An evader with a feedback ``direction_at(x, y, t, speed)``.
    x0, y0 : array_like
        Initial reduced states, shape ``(n,)``, played by every pursuer.
    dt, t_max : float
        The step and the time bound.
    memory : bool
        Give each pursuer its games' previous controls (see :func:`fixed_step_play`).
    detected : array_like or None
        Missed detections (occlusion): ``(n, n_frames)`` booleans, row ``j`` for start ``j`` (shared by
        every pursuer; :func:`verify.paper.image.occlusion.detection_schedule`), or ``(len(pursuers), n, n_frames)``
        (one schedule per pursuer), frame ``floor(t fps)``; frames
        beyond the last column count as detected. At a step in a missed frame the pursuer is not called
        and HOLDS the previous step's controls (before any control: stands still, ``u1 = u2 = 0``).
        ``None``: every frame detected (the loop is then unchanged).
    fps : float or None
        The frame rate of ``detected`` (needed with it).

    Returns
    -------
    tuple of numpy.ndarray
        ``(capture_time, captured, switches)``, each of shape ``(len(pursuers), n)``, row ``i`` for ``pursuers[i]``.
    """
    pursuers = list(pursuers)
    X0 = np.atleast_1d(np.asarray(x0, float)).ravel()
    Y0 = np.atleast_1d(np.asarray(y0, float)).ravel()
    n, k = X0.size, len(pursuers)
    specs = [q.law_parameters() if hasattr(q, "law_parameters") else None for q in pursuers]
    fused = all(s is not None for s in specs) and all(s[0] is specs[0][0] and s[1:3] == specs[0][1:3] for s in specs)
    if fused:
        block = np.repeat(np.arange(k), n)                       # the pursuer of every game
        st, fps_law, seed = specs[0][:3]
        sigma, band, kind = (np.array([s[j] for s in specs])[block] for j in (3, 4, 5))
        matches = [Match(_FusedLaw(st, fps_law, seed, sigma, band, kind), evader, np.tile(X0, k), np.tile(Y0, k))]
    else:
        matches = [Match(q, evader, X0, Y0) for q in pursuers]
    seen = None
    if detected is not None:
        det = np.asarray(detected, bool)
        seen = det.reshape(k * n, -1) if det.ndim == 3 else np.tile(det.reshape(n, -1), (k, 1))
    plays = play_sampled_matches(params, matches, params.Ve_max, dt, t_max, integrator="rk4", memory=memory,
                                 detected=seen, fps=fps)
    T = np.concatenate([pl.capture_time for pl in plays])
    sw = np.concatenate([pl.switches for pl in plays])
    T = np.where(np.isfinite(T), T, np.nan)
    return T.reshape(k, n), np.isfinite(T).reshape(k, n), sw.reshape(k, n)
