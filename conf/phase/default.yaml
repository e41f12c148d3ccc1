# phase: defaults of the schema (obstacle_phase.config.Config.phase).
# Regenerate with `python -m obstacle_phase.config --write-defaults` after changing the schema;
# tests/test_config.py checks that this file and the schema agree.
# CS resampled to this many points (n)
n: 50
# length of the transition prepended to RS and CS (l1), samples
l1: 10
# Case 1 sinusoid amplitude A, degrees
sin_amplitude_deg: 2.0
# Case 1 decay factor k (per unit of t)
sin_decay_k: 3.0
# Case 1 number of oscillation cycles (t runs over [0, num_cycles])
sin_num_cycles: 1.0
# Case 2 decay factor c (per extension sample)
lin_decay_c: 0.1
# progress above which the long extension may take over (30 %)
long_progress_threshold: 0.3
# consecutive updates above the threshold before switching to the long extension (5)
long_consecutive_updates: 5
# first updates of a swing that always use the short extension (3)
short_first_updates: 3
# Case 2: the admissible match ends lie within this many RS samples of the end predicted from the last best
# match (METHOD: "the extension of RS is then taken around the last best match's position")
long_window_samples: 15
# local cost of the DTW: segment (absolute difference to the piecewise-linear reference), abs (paper: absolute
# difference to the reference's samples) or squared (tslearn's)
local_cost: segment
# how a prefix end's accumulated cost is normalised: path (mean cost per warping-path cell), sum (divided by N
# + e + 1) or none
normalisation: path
# the warping path is kept within a band around the line of slope s_x (RS samples per CS sample): half width =
# max(band_min_samples, band_fraction * matched length), in RS samples; <= 0 fraction and a huge minimum
# switch the band off
band_min_samples: 2.0
# see band_min_samples: the band's half width as a share of the matched length
band_fraction: 0.05
# soft band: degrees added to a cell's cost per RS sample it lies off the band's centre line
warp_penalty_deg: 1.0
# t_y: aligned sets t_y so that f(RS_1) = CS_1 (METHOD: t_y from the aligned start values); search also
# searches an offset of up to ty_range_deg around it; none keeps the reference's own start (t_y = 0 at s_y =
# 1: no translation, for comparison)
ty_mode: search
# ty_mode=search: the offset searched either side of the aligned t_y, degrees
ty_range_deg: 3.0
# start differences well below this (deg) are shrunk toward no translation: d -> d^3 / (d^2 + ty_shrink^2)
ty_shrink_deg: 0.5
# how many raw samples after onset are averaged for the start value used by the t_y alignment
align_samples: 3
# ... counted after the swing's first sample (the running minimum, biased low by the search with noise)
align_skip_first: false
# heuristic or grid: how (t_y, s_y, s_x) are searched
search: heuristic
# lower bound of the vertical scale s_y
sy_min: 0.8
# upper bound of the vertical scale s_y
sy_max: 1.25
# prior on s_y: degrees added to the normalised cost per unit of |s_y - 1| (an amplitude change must be paid
# for by a better fit, so that s_y stays 1 while the swing has not yet shown its amplitude)
sy_prior_deg: 1.0
# grid step of s_y (search=grid)
sy_grid_step: 0.025
# heuristic: s_y step on the first short_first_updates updates (0: s_y held at 1 while CS is too short to show
# an amplitude), and the finest step of its compass search
sy_step: 0.0
# heuristic: the finest s_y step while tracking (0.02 = sy_track_step: the compass runs one level; a second
# one at 0.01 cost 30 % more DTW passes per update for no accuracy on the default trials, against the 150 Hz
# latency goal)
sy_min_step: 0.02
# heuristic: s_y values of the global scan run on every update after the first ones (0: none)
sy_scan_points: 4
# ... of which this many are tried per update, rotating (every value is visited every few updates)
sy_scan_per_update: 1
# heuristic: first s_y step while tracking (after the first updates)
sy_track_step: 0.02
# grid step of s_x in matched RS samples (s_x n)
sx_grid_step_samples: 2.0
# heuristic: windows this many RS samples either side of the predicted one are tried on every update
sx_probe_samples: 4.0
# heuristic: how many times the window n' = s_x n is moved to the end its match found (s_x tied to the match)
# per candidate s_y
tie_iterations: 1
# number of t_y offsets on the grid when ty_mode = search
ty_grid_points: 7
# heuristic: s_x values of the coarse global scan run on the first updates and when the match degrades
coarse_points: 12
# heuristic: a match whose normalised cost exceeds this (deg per path cell) triggers the coarse scan on the
# next update
rescan_cost_deg: 1.0
# heuristic: at most this many DTW evaluations per update
max_evaluations: 80
onset:
  # onset (obstacle_phase.phase.onset) = the smoothed thigh has stayed this much above the running minimum of
  # the smoothed thigh, and rising, for confirm_s seconds
  rise_deg: 0.2
  # ... and at least this many times the standard deviation of the smoothed level (noise estimated from the
  # pre-onset samples)
  noise_factor: 2.0
  # the onset condition must hold this long, seconds (one sample suffices at rates below 1 / this)
  confirm_s: 0.01
  # time constant of the causal exponentially weighted local linear fit the detector smooths with, s
  smooth_s: 0.015
  # the fitted slope must exceed this (deg/s) ...
  min_slope_deg_s: 0.0
  # ... and this many standard deviations of the fitted slope (0: no noise term)
  slope_noise_factor: 3.0
  # a second, faster fit (time constant, s) whose slope counts when it exceeds fast_slope_noise_factor of its
  # own standard deviations: the slow fit's slope lags a curved rise by 2 smooth_s
  fast_smooth_s: 0.005
  # see fast_smooth_s
  fast_slope_noise_factor: 4.0
# a new lower minimum this far below the swing's start before restart_max_progress restarts the swing (a false
# onset), degrees
restart_drop_deg: 0.5
# see restart_drop_deg: the false-onset check runs up to this progress
restart_max_progress: 0.15
# the false-onset check compares the mean of this many recent raw samples (the newest included) with the
# swing's start
restart_mean_samples: 3
# samples with |thigh| above this are rejected as implausible, degrees
max_abs_thigh_deg: 180.0
# references outside these physical ranges are refused at construction, degrees: the thigh (hip) moves in
# about [-30, 125] and the knee in [-10, 150] (passive flexion to ~160); the thigh bounds (horizontal
# backwards, 25 deg past the hip's end of range) leave room for sensor offsets and pelvis tilt
reference_thigh_min_deg: -90.0
# see reference_thigh_min_deg
reference_thigh_max_deg: 150.0
# see reference_thigh_min_deg
reference_knee_min_deg: -20.0
# see reference_thigh_min_deg
reference_knee_max_deg: 160.0
# a sample more than this after the previous one ends the swing (no crossing has such a gap), s
max_gap_s: 1.0
# timestamps (obstacle_phase.phase.stream.SampleGate): a sample more than this after the last accepted one is
# rejected as a bad time (5 periods at 25 Hz, a third of a crossing swing), s
max_forward_gap_s: 0.2
# a rejected time is one rejected sample; this many rejected samples that follow each other plausibly (each 0
# < dt <= max_forward_gap_s after the one before) are a clock that restarted or jumped: the newest starts a
# new stream
timing_confirm_samples: 2
# raw samples kept per swing (preallocated; when full, every other sample is dropped)
max_swing_samples: 2048
# progress never decreases within a swing
monotone: true
# paper (the paper's DTW feature match, PhaseEstimator) or tracker (obstacle_phase.phase.tracker)
method: paper
tracker:
  # expected swing duration when the caller gives none (the rate prior's centre), s
  expected_swing_s: 0.5
  # progress grid: from 0 to this, in steps of progress_step (share of the swing)
  progress_max: 1.1
  # see progress_max
  progress_step: 0.005
  # rate grid: this many log-spaced values between the factors times 1 / expected swing duration
  rate_points: 9
  # see rate_points
  rate_min_factor: 0.6
  # see rate_points
  rate_max_factor: 1.6
  # log-normal rate prior: sd of log(rate / nominal)
  rate_prior_sd: 0.12
  # random walk of progress (share of the swing), per sqrt(second)
  progress_diffusion_per_sqrt_s: 0.02
  # random walk of log rate, per sqrt(second)
  rate_diffusion_per_sqrt_s: 0.3
  # amplitude grid (the rise is this times the reference's)
  amplitude_points: 9
  # see amplitude_points
  amplitude_min: 0.85
  # see amplitude_points
  amplitude_max: 1.15
  # sd of the amplitude prior
  amplitude_prior_sd: 0.08
  # amplitudes added beyond the grid's [amplitude_min, amplitude_max] (coarser tails: a swing far from the
  # reference's rise)
  amplitude_tails:
  - 0.625
  - 0.75
  - 1.3
  - 1.5
  - 1.75
  # share of the amplitude prior spread evenly over the grid (a heavy tail: a swing far from the reference's
  # rise is still tracked)
  amplitude_prior_floor: 0.02
  # reference mismatch: sd of a value error, deg ...
  model_sd_deg: 1.5
  # ... plus this times the reference's slope (deg/s), s
  model_slope_s: 0.0
  # ... and its correlation time, s: samples closer than this are not independent evidence against it
  model_corr_s: 0.03
  # share of uniform likelihood (a surprising sample cannot empty the belief)
  outlier_share: 0.001
  # onset as a change point: after the last minimum, the swing starts at this rate (per second) ...
  onset_hazard_per_s: 20.0
  # ... and is confirmed (progress reported) once its posterior probability exceeds this
  onset_probability: 0.3
  # the swing's start level = the smoothed level at the minimum plus this many noise sigmas (the running
  # minimum of a noisy level is biased low)
  start_level_shift_sigma: 1.0
  # progress reported = this quantile of the posterior progress (0: the posterior mean)
  quantile: 0.5
