# awinda: defaults of the schema (obstacle_phase.config.Config.awinda).
# Regenerate with `python -m obstacle_phase.config --write-defaults` after changing the schema;
# tests/test_config.py checks that this file and the schema agree.
# upstream folders (Data/Awinda IMUs/<name>) the GA, training and every tuning choice see
train_tests:
- Test 4
- Test 6
- Test 7
- Test 8
# upstream folders held out and scored (never seen by a decision)
test_tests:
- Test 9
- Test 10
# a swing's bounds are searched this far either side of its thigh peak, s
window_s: 0.8
# a swing is a thigh peak standing out by this much, degrees
swing_prominence_deg: 10.0
# a leading (first-over) swing's thigh peaks above this (train tests: lead peaks 64-109 deg, trailing 37-64),
# degrees
lead_thigh_peak_min_deg: 60.0
# ... and its knee above this, degrees
lead_knee_peak_min_deg: 85.0
# the trailing swing (the other leg's next swing) flexes its knee above this (level swings: 60-72 deg),
# degrees
trail_knee_peak_min_deg: 95.0
# the trailing thigh peak follows the leading one by at least this, s
trail_delay_s_min: 0.4
# ... and at most this (train tests: 0.8-1.1 s), s
trail_delay_s_max: 1.4
# a level stride's thigh peak stays below this, degrees
level_thigh_peak_max_deg: 45.0
# ... and its knee below this, degrees
level_knee_peak_max_deg: 85.0
# foot stance: angular rate (from the quaternions) below this over zupt_window_s, rad/s
zupt_gyro_threshold_radps: 1.0
# ... and free acceleration below this, m/s^2
zupt_acc_threshold_mps2: 2.0
# stance test window, s (6 samples at 40 Hz)
zupt_window_s: 0.15
# shorter stance runs are dropped, s
zupt_min_stance_s: 0.05
# leg length given to the network (not measured in these laps: one constant, so it carries no information)
leg_length_mm: 900.0
# points of the sound foot's height window (its lift, ~1 s at 40 Hz)
ankle_length: 40
# points of the trailing thigh's pre-swing window
pre_length: 8
# points of the predicted trailing thigh / knee (the phase reference)
out_length: 100
# pre-swing window as a share of the train tests' median trailing swing duration (the paper's 20 %)
pre_fraction: 0.2
# networks trained (seeds 0..n-1); every table reports their mean
n_model_seeds: 3
# GA population on the train tests (a small budget)
ga_population: 6
# GA generations on the train tests
ga_generations: 3
# stream rates: 40 Hz native, lower rates down-sampled (never up-sampled), Hz
rates_hz:
- 40.0
- 25.0
- 20.0
# added thigh noise on top of the sensors' own, degrees (at 40 Hz)
sigmas_deg:
- 0.0
- 0.05
- 0.5
- 1.0
- 2.0
- 3.0
# noise draws per level and crossing
noise_seeds: 2
# progress methods streamed (must include estimator)
methods:
- estimator
- tracker
- time_based
- piecewise_linear
- phase_portrait
# accuracy tolerance, share of the swing
tolerance: 0.05
# latency of every update (fixed: tables independent of the machine's load), s
fixed_latency_s: 0.0005
# controller trigger replayed over the test sessions (control.trigger)
trigger: thigh
