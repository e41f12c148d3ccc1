# real: defaults of the schema (obstacle_phase.config.Config.real).
# Regenerate with `python -m obstacle_phase.config --write-defaults` after changing the schema;
# tests/test_config.py checks that this file and the schema agree.
# the Xu obstacle heights streamed (h0 is level walking, not a crossing), mm
heights_mm:
- 75
- 150
- 225
- 300
# each trial's gait-cycle duration is drawn uniformly from this range, seconds (see the class docstring)
cycle_duration_s_min: 1.1
# see cycle_duration_s_min
cycle_duration_s_max: 1.6
# sensor rates, each streamed at every noise level of rate_sigmas_deg, Hz
rates_hz:
- 25.0
- 40.0
- 50.0
- 75.0
- 100.0
- 125.0
- 150.0
# noise levels streamed at every rate of rates_hz, degrees
rate_sigmas_deg:
- 0.0
- 1.0
- 3.0
# noise levels on the streamed thigh at noise_rate_hz (the noise sweep's range 0-3 deg and rate, coarser
# steps), degrees
sigmas_deg:
- 0.0
- 0.5
- 1.0
- 1.5
- 2.0
- 2.5
- 3.0
# sampling rate of the noise levels' streams, Hz
noise_rate_hz: 150.0
# streamed trials per (subject, limb, height), drawn with the seed; the reference uses all the others
trials_per_group: 1
# noise seeds per level and trial (the noise sweep's seeds_per_level, fewer allowed)
seeds_per_level: 1
# reference kinds: loo_mean (leave-one-out mean of the same subject, limb and height) and loo_perturbed (that
# mean perturbed as the network errs)
references:
- loo_mean
- loo_perturbed
# perturbation of the reference, one draw per trial and joint: amplitude factor about the start value N(1, sd)
perturb_amplitude_sd: 0.077
# ... constant offset N(0, sd), degrees
perturb_offset_sd_deg: 2.9
# ... timing warp of the peak N(0, sd), share of the swing (< 0.2: a monotone warp)
perturb_timing_sd: 0.038
# reference length (points over the swing), as segment.out_length
reference_length: 100
# subjects held out of every tuning decision and reported separately
held_out_subjects:
- AB07
- AB08
# progress methods streamed (must include estimator)
methods:
- estimator
- tracker
- time_based
- piecewise_linear
- phase_portrait
# accuracy tolerance, share of the cycle
tolerance: 0.05
# latency as in the rate simulation (measured: the paper's method; fixed: fixed_latency_s per update). Fixed
# by default, as the noise sweep: on a loaded machine the measured mode let the load skip up to 10 % of the
# estimator's 150 Hz samples (load 7.6 on 2 cores), so the table would depend on what else ran; the measured
# latency is still recorded
latency_mode: fixed
# latency of every update when latency_mode=fixed, seconds
fixed_latency_s: 0.0005
# the noise levels are split into this many jobs
n_chunks: 4
# Awinda laps: a crossing stride's thigh peak exceeds this (level walking peaks at 20-40 deg), degrees
awinda_thigh_peak_min_deg: 45.0
# ... and stays below this (larger peaks are artefacts), degrees
awinda_thigh_peak_max_deg: 100.0
# ... and its knee flexes at least this much (standing leg lifts keep the knee near 40 deg; level swings reach
# 60-66 deg in these laps), degrees
awinda_knee_peak_min_deg: 70.0
# swing bounds are searched this far either side of the thigh / knee peak, s
awinda_window_s: 0.8
# crossings whose thigh peaks are closer than this form one pass (numbered in the table's `pass` column), s
awinda_pass_gap_s: 2.5
# a crossing is trailing when the other leg's crossing thigh peak came at most this long before it (the next
# step: on the Awinda laps the other leg's next thigh peak follows a crossing by 0.77-0.95 s, the one after by
# 2.1-2.5 s); otherwise it leads, s
awinda_trail_max_delay_s: 1.2
