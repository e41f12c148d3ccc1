"""Progress tracker: the reference trajectory as the measurement model of a grid filter over progress, rate and
amplitude (METHOD section 9). ``phase.method=tracker``.

Method
------
The paper's estimator decides every update from its latest DTW match alone. This one keeps a belief and
updates it with every sample, so noise is averaged over time and the flat parts of the thigh trajectory (the
minimum, the peak), where a single match cannot tell progress, are bridged by a constant-rate motion model.

- **State.** A discrete posterior over (amplitude s, rate r, progress p) on a grid: p from 0 to
  ``tracker.progress_max`` in steps of ``tracker.progress_step`` (share of the swing), r = progress per second
  on ``tracker.rate_points`` log-spaced values from ``tracker.rate_min_factor`` to ``tracker.rate_max_factor``
  times the nominal rate 1 / expected swing duration (log-normal prior, sd ``tracker.rate_prior_sd``), s on
  ``tracker.amplitude_points`` values in [``tracker.amplitude_min``, ``tracker.amplitude_max``] plus the
  coarser ``tracker.amplitude_tails`` beyond them (the rise is s times the reference's; prior: normal about
  1 with sd ``tracker.amplitude_prior_sd``, a share ``tracker.amplitude_prior_floor`` of it spread evenly
  over the points, so a swing whose rise is far from the reference's, e.g. 1.6x, is still tracked where a
  grid ending at 1.15 pinned its progress at the reference's peak); plus one "not started" state, the
  reservoir.
- **Onset as a change point.** The shared onset detector's smoothed running minimum
  (:mod:`obstacle_phase.phase.onset`, an exponentially weighted local linear fit) marks where the swing would
  start: at each new minimum every hypothesis goes back to the reservoir and the start level v0 is set to the
  smoothed level there plus ``tracker.start_level_shift_sigma`` noise sigmas (the running minimum of a noisy
  level is biased low). From the reservoir the swing starts at a hazard of ``tracker.onset_hazard_per_s``
  per second, entering p = 0 with the priors of s and r (half of what leaves over an interval enters before
  the move and half after it, since it started on average mid-interval: at 25 Hz an entry at the end alone
  lags by half a period). The reservoir predicts the thigh flat at v0, a
  started hypothesis predicts the reference's own start shape (flat minimum, then the rise), so the
  change point is decided by the whole rise seen so far, not by a threshold on the latest samples. Once the
  probability that the swing has started exceeds ``tracker.onset_probability`` the rise is confirmed and
  progress is reported from the estimated minimum on (the hypotheses that started earlier already sit at
  their progress). A false onset (the recent samples fall back below v0 by more than the noise allows, while
  progress is below ``restart_max_progress``) re-arms the detector, as in the paper's estimator; so does a
  fall below v0 at any later progress where the reference (at the smallest amplitude) lies more than that
  margin above the start: a swing cannot be under way there (a false onset taken early in the stance's
  descent otherwise ran on the motion model to the end of the swing).
- **Prediction** (constant rate): over dt every cell moves by r dt (linear interpolation between cells), with a
  random walk of ``tracker.progress_diffusion_per_sqrt_s`` sqrt(dt) on p and of
  ``tracker.rate_diffusion_per_sqrt_s`` sqrt(dt) on log r (to the neighbouring rate rows; applied once the
  share it moves has accumulated to 4 %: at the defaults every update at 25-50 Hz, every second one at
  75-125 Hz, every third at 150 Hz; the same variance per second).
- **Measurement** (the reference as the measurement model). The thigh sample v is Gaussian about
  ``v0 + s (h(p) - h(0))``, h the reference thigh (linear between its samples, flat past 1), with variance
  sigma_noise^2 + k sigma_model^2: sigma_noise estimated online from the pre-onset samples, sigma_model =
  ``tracker.model_sd_deg`` plus ``tracker.model_slope_s`` times the reference's local slope in deg/s, and
  k = max(1, ``tracker.model_corr_s`` / dt): the reference's mismatch is not white (it persists over the
  swing), so samples closer than ``tracker.model_corr_s`` do not count as independent evidence against it
  (the belief then does not grow more confident with the rate alone). A share
  ``tracker.outlier_share`` of uniform likelihood keeps a surprising sample from emptying the grid;
  hypotheses (and the reservoir) whose weight falls below 1e-5 are dropped. Each (amplitude, rate) row
  keeps the range of progress cells it occupies, and the prediction and the measurement visit only those
  (a median 370 of the 27846 cells in a swing at the defaults), in one compiled call per update.
- **Output.** Progress = the ``tracker.quantile`` quantile of the posterior progress given the swing started
  (0: the posterior mean), clipped to [0, 1] and never below the previous update's within a swing (never a
  jump backwards); knee command = the reference knee at that progress.

Same interface as :class:`obstacle_phase.phase.PhaseEstimator`: ``reset()``, ``update(t_s, thigh_deg) ->
Estimate``, never raises, a bad sample (:class:`obstacle_phase.phase.stream.SampleGate`) holds the last good
estimate. NumPy and numba only. The design measurements are in ``docs/notes/tracker.md``.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba as nb
import numpy as np

from obstacle_phase.phase.config import PhaseConfig
from obstacle_phase.phase.method import Estimate, GatedMethod, checked_reference
from obstacle_phase.phase.onset import NEW_MIN, OnsetDetector
from obstacle_phase.phase.stream import SwingBuffer

__all__ = ["ProgressTracker"]

#: a hypothesis (cell or reservoir) whose posterior weight falls below this is dropped (docs/notes/tracker.md: 1e-12
#: to 1e-5 give the same tuning figures, 1e-4 starts to cost; 1e-5 visits a quarter of the cells 1e-12 does)
_DROP = 1e-5
#: the rate random walk's share per application (applied when the accumulated share reaches it)
_MIX_MIN = 0.04


class Belief(NamedTuple):
    """The posterior (the state one update changes)."""

    #: (S, R, P) weight of each (amplitude, rate, progress) cell
    bel: np.ndarray
    #: (S, R) int64: each row's occupied progress cells lo..hi (empty: lo > hi); every other cell is 0
    lo: np.ndarray
    hi: np.ndarray
    #: (1,) the reservoir's weight (the swing has not started)
    res: np.ndarray


class Model(NamedTuple):
    """The grid and the measurement model (constant over a tracker's life)."""

    #: (S, R) prior weight of a hypothesis entering from the reservoir
    entry: np.ndarray
    #: (R,) progress per second of each rate row
    rates: np.ndarray
    #: (P,) the reference thigh's rise above its start at each progress cell, deg
    h_rel: np.ndarray
    #: (P,) the model error's variance at each progress cell, deg^2
    var_model: np.ndarray
    #: (S,) the amplitude of each amplitude row
    amps: np.ndarray
    #: progress per cell (share of the swing)
    step: float
    #: the uniform likelihood mixed into every cell (an outlier sample cannot empty the grid)
    outlier: float
    #: the reported quantile of progress (0: the mean)
    quantile: float


class Scratch(NamedTuple):
    """Work arrays of one update, and its output."""

    #: (P,) the prediction's moved row
    tmp: np.ndarray
    #: (R,) int64: the rate random walk's new row ranges
    nlo: np.ndarray
    nhi: np.ndarray
    #: (P,) the progress marginal given the swing started
    marg: np.ndarray
    #: (P,) likelihood, 1 / variance and 1 / sd per progress cell
    likc: np.ndarray
    ivar: np.ndarray
    isd: np.ndarray
    #: (2,) the output: (progress quantile or mean, in cells; probability the swing has started)
    out: np.ndarray


class Sample(NamedTuple):
    """What one update brings (:func:`_update`)."""

    #: seconds since the last update (0: no prediction)
    dt: float
    #: the reservoir's share that starts the swing over dt
    share: float
    #: the progress random walk's share to each neighbouring cell
    q_p: float
    #: the rate random walk's share to each neighbouring row (0: not applied this update)
    mix: float
    #: the thigh sample minus the start level v0, deg
    v_rel: float
    #: the sample noise's variance, deg^2
    var_noise: float
    #: how many samples count as one independent measurement of the model error (>= 1)
    model_scale: float


# The Python-to-numba boundary: an update is ONE call of :func:`_step` on two arenas, a float64 one and an int64
# one (a call costs ~0.1 us per array argument and a NamedTuple crossing it microseconds; the bundles above are
# carved out of the arenas inside compiled code, for free). :func:`_carve` is the arenas' one layout, used by
# both sides (its Python run gives the tracker its views): each array starts on a multiple of _ALIGN slots.
#: the float arena's head: Model.step, Model.outlier, Model.quantile
_F_STEP, _F_OUTLIER, _F_QUANTILE = 0, 1, 2
#: the int arena's head: the grid's shape (amplitudes S, rates R, progress cells P)
_I_NS, _I_NR, _I_NP = 0, 1, 2
_ALIGN = 8


@nb.njit(cache=True, nogil=True, inline="always")
def _take(a, o, size):
    """(the view a[o:o + size], the next array's offset)."""
    return a[o:o + size], (o + size + _ALIGN - 1) // _ALIGN * _ALIGN


def _arena_sizes(n_s: int, n_r: int, n_p: int) -> tuple[int, int]:
    """(float slots, int slots) the arenas of an (S, R, P) grid need: :func:`_carve`'s layout (it returns where
    its last array ends; the tracker checks the two agree)."""
    def up(k):
        return (k + _ALIGN - 1) // _ALIGN * _ALIGN

    f = (_ALIGN + up(n_s * n_r * n_p) + up(1) + up(n_s * n_r) + up(n_r) + 2 * up(n_p) + up(n_s) + 5 * up(n_p)
         + up(2))
    i = _ALIGN + 2 * up(n_s * n_r) + 2 * up(n_r)
    return f, i


@nb.njit(cache=True, nogil=True, inline="always")
def _carve(f, i):
    """The (:class:`Belief`, :class:`Model`, :class:`Scratch`) views of the arenas ``f`` (float64) and ``i``
    (int64), in the order they are laid out, and where the last array of each ends."""
    n_s, n_r, n_p = i[_I_NS], i[_I_NR], i[_I_NP]
    sr = n_s * n_r
    o = _ALIGN
    bel, o = _take(f, o, sr * n_p)
    res, o = _take(f, o, 1)
    entry, o = _take(f, o, sr)
    rates, o = _take(f, o, n_r)
    h_rel, o = _take(f, o, n_p)
    var_model, o = _take(f, o, n_p)
    amps, o = _take(f, o, n_s)
    tmp, o = _take(f, o, n_p)
    marg, o = _take(f, o, n_p)
    likc, o = _take(f, o, n_p)
    ivar, o = _take(f, o, n_p)
    isd, o = _take(f, o, n_p)
    out, o = _take(f, o, 2)
    q = _ALIGN
    lo, q = _take(i, q, sr)
    hi, q = _take(i, q, sr)
    nlo, q = _take(i, q, n_r)
    nhi, q = _take(i, q, n_r)
    return (Belief(bel.reshape(n_s, n_r, n_p), lo.reshape(n_s, n_r), hi.reshape(n_s, n_r), res),
            Model(entry.reshape(n_s, n_r), rates, h_rel, var_model, amps, f[_F_STEP], f[_F_OUTLIER], f[_F_QUANTILE]),
            Scratch(tmp, nlo, nhi, marg, likc, ivar, isd, out), o, q)


@nb.njit(cache=True, nogil=True)
def _span(lo, hi):
    """The progress cells any of the rows ``lo[i]..hi[i]`` (1-D, empty: lo > hi) occupies: (first, last),
    first > last when every row is empty."""
    c0 = np.iinfo(np.int64).max
    c1 = -1
    for i in range(lo.shape[0]):
        if hi[i] >= lo[i]:
            c0 = min(c0, lo[i])
            c1 = max(c1, hi[i])
    return c0, c1


@nb.njit(cache=True, nogil=True)
def _leak(b, entry, share):
    """Move ``share`` of the reservoir of the :class:`Belief` ``b`` into cell 0 of every row with the prior
    weights ``entry`` (S, R); the rows' occupied ranges now start at 0."""
    bel, lo, hi, res = b
    moved = res[0] * share
    if not moved > 0.0:
        return
    res[0] -= moved
    n_s, n_r, _ = bel.shape
    for si in range(n_s):
        for ri in range(n_r):
            bel[si, ri, 0] += moved * entry[si, ri]
            lo[si, ri] = 0
            hi[si, ri] = max(hi[si, ri], 0)


@nb.njit(cache=True, nogil=True)
def _predict(b, mo, sc, dt, q_p, mix):
    """Constant-rate prediction of the :class:`Belief` ``b`` over dt seconds, in place, visiting only each row's
    occupied range ``lo[s, r]..hi[s, r]`` (empty: lo > hi; every cell outside it is 0); ``q_p``, ``mix``: the
    progress and rate random walks' shares (:class:`Sample`). ``mo``: :class:`Model`; ``sc``: :class:`Scratch`
    (``tmp``, ``nlo``, ``nhi``)."""
    bel, lo, hi, _res = b
    rates, step = mo.rates, mo.step
    tmp, nlo, nhi = sc.tmp, sc.nlo, sc.nhi
    n_s, n_r, n_p = bel.shape
    last = n_p - 1
    for si in range(n_s):
        for ri in range(n_r):
            a0 = lo[si, ri]
            a1 = hi[si, ri]
            if a1 < a0:
                continue
            row = bel[si, ri]
            shift = rates[ri] * dt / step
            k = math.floor(shift)
            f = shift - k
            d0 = min(a0 + k, last)
            d1 = min(a1 + k + 1, last)
            for j in range(d0, d1 + 1):
                tmp[j] = 0.0
            for j in range(a0, a1 + 1):
                w = row[j]
                if w == 0.0:
                    continue
                row[j] = 0.0
                a = j + k
                if a >= last:
                    tmp[last] += w
                else:
                    tmp[a] += w * (1.0 - f)
                    tmp[a + 1] += w * f
            if q_p > 0.0:
                # random walk on p: one step of a [q, 1 - 2q, q] kernel, mass kept at the ends
                e0 = max(d0 - 1, 0)
                e1 = min(d1 + 1, last)
                for j in range(e0, e1 + 1):
                    c = tmp[j] if j >= d0 and j <= d1 else 0.0
                    left = tmp[j - 1] if j - 1 >= d0 and j - 1 <= d1 else 0.0
                    right = tmp[j + 1] if j + 1 >= d0 and j + 1 <= d1 else 0.0
                    if j == 0:
                        row[j] = (1.0 - q_p) * c + q_p * right
                    elif j == last:
                        row[j] = q_p * left + (1.0 - q_p) * c
                    else:
                        row[j] = q_p * left + (1.0 - 2.0 * q_p) * c + q_p * right
                lo[si, ri] = e0
                hi[si, ri] = e1
            else:
                for j in range(d0, d1 + 1):
                    row[j] = tmp[j]
                lo[si, ri] = d0
                hi[si, ri] = d1
    if mix > 0.0 and n_r > 1:
        # random walk on log rate: a share mix of each row moves to each neighbour (kept at the ends), over
        # the columns any row of the amplitude occupies; each row's range grows to its neighbours'
        for si in range(n_s):
            c0, c1 = _span(lo[si], hi[si])
            for ri in range(n_r):
                b0 = lo[si, ri]
                b1 = hi[si, ri]
                if ri > 0:
                    b0 = min(b0, lo[si, ri - 1])
                    b1 = max(b1, hi[si, ri - 1])
                if ri < n_r - 1:
                    b0 = min(b0, lo[si, ri + 1])
                    b1 = max(b1, hi[si, ri + 1])
                nlo[ri] = b0
                nhi[ri] = b1
            if c1 < c0:
                continue
            for j in range(c0, c1 + 1):
                prev = bel[si, 0, j]
                first = (1.0 - mix) * prev + mix * bel[si, 1, j]
                for ri in range(1, n_r - 1):
                    cur = bel[si, ri, j]
                    bel[si, ri, j] = mix * prev + (1.0 - 2.0 * mix) * cur + mix * bel[si, ri + 1, j]
                    prev = cur
                bel[si, n_r - 1, j] = mix * prev + (1.0 - mix) * bel[si, n_r - 1, j]
                bel[si, 0, j] = first
            for ri in range(n_r):
                lo[si, ri] = nlo[ri]
                hi[si, ri] = nhi[ri]


@nb.njit(cache=True, nogil=True)
def _measure(b, mo, sc, v_rel, var_noise, model_scale):
    """Multiply the :class:`Belief` ``b`` (cells and reservoir) by the likelihood of a sample ``v_rel = v - v0``
    and normalise, over the occupied ranges (which shrink to the cells kept); ``var_noise``, ``model_scale`` as
    :class:`Sample`'s. ``sc.out`` (:class:`Scratch`) gets (the ``mo.quantile`` quantile of the progress cell
    given the swing started, or its mean when it is 0; the probability it started); returns False when the
    belief is empty."""
    bel, lo, hi, res = b
    h_rel, var_model, amps, outlier, quantile = mo.h_rel, mo.var_model, mo.amps, mo.outlier, mo.quantile
    out, marg, likc, ivar, isd = sc.out, sc.marg, sc.likc, sc.ivar, sc.isd
    n_s, n_r, n_p = bel.shape
    var0 = var_noise + model_scale * var_model[0]
    z0 = v_rel * v_rel / var0
    lik0 = (math.exp(-0.5 * z0) if z0 < 1400.0 else 0.0) / math.sqrt(var0) + outlier
    r0 = res[0] * lik0
    total = 0.0
    mean = 0.0
    for j in range(n_p):
        marg[j] = 0.0
    # 1 / sd per progress cell (the model error depends on the cell, not on the amplitude)
    g0, g1 = _span(lo.ravel(), hi.ravel())
    for j in range(g0, g1 + 1):
        ivar[j] = 1.0 / (var_noise + model_scale * var_model[j])
        isd[j] = math.sqrt(ivar[j])
    for si in range(n_s):
        s = amps[si]
        c0, c1 = _span(lo[si], hi[si])
        for j in range(c0, c1 + 1):
            d = v_rel - s * h_rel[j]
            z = d * d * ivar[j]
            likc[j] = (math.exp(-0.5 * z) if z < 1400.0 else 0.0) * isd[j] + outlier
        for ri in range(n_r):
            row = bel[si, ri]
            for j in range(lo[si, ri], hi[si, ri] + 1):
                w = row[j]
                if w == 0.0:
                    continue
                w *= likc[j]
                row[j] = w
                total += w
                mean += w * j
                marg[j] += w
    grand = total + r0
    if not grand > 0.0 or not math.isfinite(grand):
        return False
    inv = 1.0 / grand
    for si in range(n_s):
        for ri in range(n_r):
            a0 = lo[si, ri]
            a1 = hi[si, ri]
            k0 = n_p
            k1 = -1
            row = bel[si, ri]
            for j in range(a0, a1 + 1):
                w = row[j] * inv
                # hypotheses below _DROP are dropped (they cost work every update and do not move the output)
                if w > _DROP:
                    row[j] = w
                    if k0 == n_p:
                        k0 = j
                    k1 = j
                else:
                    row[j] = 0.0
            lo[si, ri] = k0
            hi[si, ri] = k1
    r = r0 * inv
    res[0] = r if r > _DROP else 0.0  # the reservoir is dropped below the same weight as a cell
    out[0] = mean / total if total > 0.0 else 0.0
    if quantile > 0.0 and total > 0.0:
        # the quantile of the progress marginal (given the swing started), linear within a cell
        target = quantile * total
        acc = 0.0
        for j in range(n_p):
            w = marg[j]
            if acc + w >= target:
                out[0] = max(j - 0.5 + (target - acc) / w if w > 0.0 else float(j), 0.0)
                break
            acc += w
    out[1] = total * inv
    return True


@nb.njit(cache=True, nogil=True)
def _update(b, mo, sc, x):
    """One update of the :class:`Belief` ``b`` with the :class:`Sample` ``x``: what leaves the reservoir over dt
    (``x.share`` of it) enters half before the constant-rate prediction and half after it, then the sample's
    likelihood (:func:`_measure`, its result)."""
    if x.dt > 0.0:
        _leak(b, mo.entry, 0.5 * x.share)
        _predict(b, mo, sc, x.dt, x.q_p, x.mix)
        _leak(b, mo.entry, 0.5 * x.share / (1.0 - 0.5 * x.share))
    return _measure(b, mo, sc, x.v_rel, x.var_noise, x.model_scale)


@nb.njit(cache=True, nogil=True)
def _step(f, i, dt, share, q_p, mix, v_rel, var_noise, model_scale):
    """One update in one compiled call on the arenas ``f``, ``i`` (:func:`_carve`); the scalars are
    :class:`Sample`'s fields."""
    b, mo, sc, _, _ = _carve(f, i)
    return _update(b, mo, sc, Sample(dt, share, q_p, mix, v_rel, var_noise, model_scale))


def _interp_ref(ref: np.ndarray, p: np.ndarray) -> np.ndarray:
    m = ref.size
    x = np.linspace(0.0, 1.0, m)
    q = np.where(p < 0.0, -p, p)  # mirrored about the minimum below 0
    return np.interp(np.clip(q, 0.0, 1.0), x, ref)


_warmed = False


class ProgressTracker(GatedMethod):
    """Grid-filter progress tracker of the crossing swing (see module).

    Parameters
    ----------
    reference_thigh_deg : (m,) predicted thigh over the swing (thigh minimum to knee minimum), degrees, m >= 8.
    reference_knee_deg : (m_knee,) predicted knee over the same segment, degrees, m_knee >= 2.
    expected_swing_s : expected swing duration, s (the rate prior's centre); None: ``tracker.expected_swing_s``.
    config : :class:`PhaseConfig` (None: defaults); its ``tracker`` section (``phase.tracker.*``), the onset and
        sample fields.
    """

    name = "tracker"

    def __init__(self, *, reference_thigh_deg, reference_knee_deg, expected_swing_s: float | None = None,
                 config: PhaseConfig | None = None):
        c = self.config = config or PhaseConfig()
        rs = self.reference_thigh_deg = checked_reference(reference_thigh_deg, "reference_thigh_deg", 8, c)
        self.reference_knee_deg = checked_reference(reference_knee_deg, "reference_knee_deg", 2, c)
        d = float(c.tracker.expected_swing_s if expected_swing_s is None else expected_swing_s)
        if not (math.isfinite(d) and d > 0):
            raise ValueError(f"expected_swing_s: expected a finite duration > 0 s, got {expected_swing_s!r}")
        self.expected_swing_s = d
        step = float(c.tracker.progress_step)
        n_p = math.floor(float(c.tracker.progress_max) / step + 1e-9) + 1
        self._step = step
        self._p = step * np.arange(n_p)
        h = _interp_ref(rs, self._p)
        self._h_rel = np.ascontiguousarray(h - rs[0])
        #: the smallest rise above the start the amplitude grid allows at each progress cell, deg
        self._rise_min = np.minimum(self._h_rel * float(c.tracker.amplitude_min),
                                    self._h_rel * float(c.tracker.amplitude_max))
        # the reference's local slope in deg/s at the nominal rate (for the timing part of the model error)
        slope = np.gradient(h, self._p) / d
        sd_model = float(c.tracker.model_sd_deg) + float(c.tracker.model_slope_s) * np.abs(slope)
        self._var_model = np.ascontiguousarray(sd_model * sd_model)
        nominal = 1.0 / d
        n_r = int(c.tracker.rate_points)
        lo, hi = math.log(float(c.tracker.rate_min_factor)), math.log(float(c.tracker.rate_max_factor))
        logs = np.linspace(lo, hi, n_r) if n_r > 1 else np.zeros(1)
        self._rates = nominal * np.exp(logs)
        self._log_step = (hi - lo) / (n_r - 1) if n_r > 1 else 1.0
        rp = np.exp(-0.5 * (logs / float(c.tracker.rate_prior_sd)) ** 2)
        self._rate_prior = rp / rp.sum()
        n_s = int(c.tracker.amplitude_points)
        core = (np.linspace(float(c.tracker.amplitude_min), float(c.tracker.amplitude_max), n_s)
                if n_s > 1 else np.ones(1))
        tails = [float(a) for a in c.tracker.amplitude_tails if not core[0] <= float(a) <= core[-1]]
        self._amps = np.array(sorted([*core, *tails]))
        n_s = self._amps.size
        ap = np.exp(-0.5 * ((self._amps - 1.0) / float(c.tracker.amplitude_prior_sd)) ** 2)
        ap = ap / ap.sum()
        floor = float(c.tracker.amplitude_prior_floor)
        self._amp_prior = (1.0 - floor) * ap + floor / n_s
        self._q_p_per_s = (float(c.tracker.progress_diffusion_per_sqrt_s) / step) ** 2 / 2.0
        self._mix_per_s = (float(c.tracker.rate_diffusion_per_sqrt_s) / self._log_step) ** 2 / 2.0
        self._mix_acc = 0.0
        self._model_corr_s = float(c.tracker.model_corr_s)
        # the kernel's arenas (:func:`_carve`), allocated once; the tracker keeps views of every array in them
        f_size, i_size = _arena_sizes(n_s, n_r, n_p)
        self._f = np.zeros(f_size)
        self._i = np.zeros(i_size, dtype=np.int64)
        self._i[[_I_NS, _I_NR, _I_NP]] = n_s, n_r, n_p
        self._f[[_F_STEP, _F_OUTLIER, _F_QUANTILE]] = step, float(c.tracker.outlier_share), float(c.tracker.quantile)
        b, mo, sc, f_end, i_end = _carve.py_func(self._f, self._i)
        if (f_end, i_end) != (f_size, i_size):
            raise AssertionError(f"tracker arenas: _carve lays out {(f_end, i_end)} slots, "
                                 f"_arena_sizes {(f_size, i_size)}")
        mo.entry[:] = np.outer(self._amp_prior, self._rate_prior)
        mo.rates[:], mo.h_rel[:], mo.var_model[:], mo.amps[:] = self._rates, self._h_rel, self._var_model, self._amps
        self._bel, self._lo, self._hi, self._res = b
        self._entry, self._rates, self._h_rel, self._var_model, self._amps = mo[:5]
        self._out = sc.out
        self._lo[:] = n_p
        self._hi[:] = -1
        self._hazard = float(c.tracker.onset_hazard_per_s)
        self._onset_prob = float(c.tracker.onset_probability)
        self._v0_shift = float(c.tracker.start_level_shift_sigma)
        self._v0 = 0.0
        self._onset = OnsetDetector.from_config(c)
        self._init_gate(c)
        self._buf = SwingBuffer(int(c.max_swing_samples))
        self._recent_q = int(c.restart_mean_samples) - 1
        self.reset()
        _warm_up(self)

    # ------------------------------------------------------------------ state
    def reset(self) -> None:
        """Forget the current swing and the noise estimate: the next samples are searched for a new onset."""
        self._onset.reset()
        self._reset_stream()
        self._buf.clear()
        self._progress = 0.0

    def noise_sigma_deg(self) -> float:
        return self._onset.noise_sigma_deg()

    # ----------------------------------------------------------------- update (GatedMethod.update)
    def _on_gap(self) -> None:
        self._in_swing = False
        self._onset.rearm()
        self._buf.clear()

    def _advance(self, t: float, v: float, prev_t: float) -> Estimate:
        return self._in_swing_update(t, v, prev_t) if self._in_swing else self._pre_onset(t, v, prev_t)

    def _to_reservoir(self, t: float, v: float) -> None:
        """A new minimum: the swing, if it starts, starts here; every hypothesis back in the reservoir."""
        self._bel[:] = 0.0
        self._mix_acc = 0.0
        self._lo[:] = self._bel.shape[2]
        self._hi[:] = -1
        self._res[0] = 1.0
        self._buf.start(t, v)
        self._v0 = self._onset.level_deg + self._v0_shift * self._onset.noise_sigma_deg()

    def _filter(self, dt: float, v: float) -> bool:
        # what leaves the reservoir over dt started on average mid-interval: half of it enters before the move
        # (and so travels r dt), half after (at p = 0); all after would lag a low rate by dt / 2
        share = 1.0 - math.exp(-self._hazard * dt) if dt > 0.0 else 0.0
        sig = self._onset.noise_sigma_deg()
        var_noise = max(sig * sig, 1e-6)
        scale = max(1.0, self._model_corr_s / dt) if dt > 0.0 else 1.0
        # the rate random walk is applied once its accumulated share reaches _MIX_MIN (module docstring): the
        # same variance per second for a half or a third of the work at high rates
        self._mix_acc += self._mix_per_s * dt
        mix = 0.0
        if self._mix_acc >= _MIX_MIN:
            mix, self._mix_acc = min(self._mix_acc, 0.25), 0.0
        return _step(self._f, self._i, dt, share, min(self._q_p_per_s * dt, 0.25), mix, v - self._v0, var_noise,
                     scale)

    def _pre_onset(self, t: float, v: float, prev_t: float) -> Estimate:
        code = self._onset.step(t, v)
        if code == NEW_MIN or self._buf.k == 0:
            self._to_reservoir(t, v)
            return self._idle()
        self._buf.append(t, v)
        if not self._filter(t - prev_t, v):
            self._to_reservoir(t, v)
            return self._idle()
        if self._out[1] < self._onset_prob:
            return self._idle()
        self._in_swing = True  # the rise is confirmed: progress from the estimated minimum on
        self._swing_index += 1
        self._progress = 0.0
        return self._output()

    def _in_swing_update(self, t: float, v: float, prev_t: float) -> Estimate:
        c = self.config
        k = self._buf.k
        q = min(k, self._recent_q)
        recent = (v + float(np.sum(self._buf.v[k - q:k]))) / (q + 1)
        drop = max(c.restart_drop_deg, self._onset.noise_sigma_deg())
        # below the start level: a false onset early in the swing (the paper's rule), or later wherever the
        # reference at the reported progress lies well above the start (the swing cannot be under way there)
        if recent < self._v0 - drop and (self._progress < c.restart_max_progress
                                         or self._rise_min[round(self._progress / self._step)] > drop):
            self._in_swing = False  # a false onset: look for the swing again
            self._onset.rearm()
            self._buf.clear()
            return self._pre_onset(t, v, prev_t)
        self._buf.append(t, v)
        if not self._filter(t - prev_t, v):
            return self._last._replace(valid=True, reason="")
        return self._output()

    def _output(self) -> Estimate:
        p = self._out[0] * self._step
        p = 0.0 if p < 0.0 else min(p, 1.0)
        if self.config.monotone and p < self._progress:
            p = self._progress
        self._progress = p
        mk = self.reference_knee_deg.size
        knee = float(self.reference_knee_deg[round(p * (mk - 1))])
        return Estimate(p, knee, True, -1, (0.0, 1.0, 0.0), "none", "", True, self._swing_index)


def _warm_up(tr: ProgressTracker) -> None:
    """Compile (or load from numba's cache) the kernels with the argument types used per update."""
    global _warmed
    if _warmed:
        return
    _warmed = True
    t = 0.0
    for v in np.concatenate([np.linspace(0.0, -10.0, 20), np.linspace(-10.0, 50.0, 30)]):
        tr.update(t, float(v))
        t += 1.0 / 150.0
    tr.reset()
