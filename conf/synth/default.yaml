# synth: defaults of the schema (obstacle_phase.config.Config.synth).
# Regenerate with `python -m obstacle_phase.config --write-defaults` after changing the schema;
# tests/test_config.py checks that this file and the schema agree.
# trials generated per subject
trials_per_subject: 24
# obstacle height, drawn uniformly per trial between min and max, mm
obstacle_height_mm_min: 150.0
# see obstacle_height_mm_min
obstacle_height_mm_max: 300.0
# obstacle length along the walking direction, drawn uniformly per trial, mm
obstacle_length_mm_min: 140.0
# see obstacle_length_mm_min
obstacle_length_mm_max: 270.0
# approach distance from the trailing toe to the obstacle, drawn uniformly per trial, mm
obstacle_distance_mm_min: 100.0
# see obstacle_distance_mm_min
obstacle_distance_mm_max: 300.0
# motion-capture frame rate, Hz
mocap_rate_hz: 120.0
# IMU sample rate, Hz
imu_rate_hz: 100.0
# Gaussian noise on every marker coordinate, SD, mm
marker_noise_mm: 1.0
# occlusion gaps (NaN runs) per marker per trial: Poisson mean, and gap length range in frames
occlusion_gaps_per_marker: 0.5
# shortest occlusion gap, frames
occlusion_min_frames: 2
# longest occlusion gap, frames
occlusion_max_frames: 8
# IMU clock offset (imu_time - mocap_time) drawn uniformly per trial; >= 0 keeps IMU stamps >= 0
imu_clock_offset_s_min: 0.2
# see imu_clock_offset_s_min
imu_clock_offset_s_max: 3.0
# Xsens MTw Awinda sensor specifications (user manual MW0502P; see generator docstring)
acc_noise_density_ug_per_rthz: 200.0
# accelerometer bias, SD per axis and trial, mg (MTw Awinda specification)
acc_bias_sd_mg: 0.1
# gyroscope noise density, deg/s per sqrt(Hz) (MTw Awinda specification)
gyro_noise_density_degps_per_rthz: 0.01
# gyroscope bias, SD per axis and trial, deg/h (MTw Awinda in-run bias stability)
gyro_bias_sd_deg_per_h: 10.0
# gyro bias random walk (drift) in deg/s per sqrt(s); modelling choice, 0 disables
gyro_drift_degps_per_rts: 0.002
# sensor-on-shank mounting misalignment, SD per axis (modelling choice)
imu_mount_misalignment_sd_deg: 3.0
# thigh length as a share of the leg length (Winter 2009)
thigh_share_of_leg: 0.499
# foot length as a share of body height (Winter 2009)
foot_length_share_of_height: 0.152
# ankle (malleolus) height above the sole as a share of body height (Winter 2009)
ankle_height_share_of_height: 0.039
# lateral malleolus position along the foot from the heel (modelling choice)
ankle_from_heel_share_of_foot: 0.25
# distance between the two ASIS markers as a share of body height
inter_asis_share_of_height: 0.14
# lateral distance of each hip joint centre from the pelvis midline, mm
hip_joint_half_width_mm: 85.0
# lateral distance between the feet, mm
step_width_mm: 100.0
# lateral offset of the femoral epicondyle marker from the knee joint centre, mm
epicondyle_lateral_mm: 50.0
# lateral offset of the malleolus marker from the ankle joint centre, mm
malleolus_lateral_mm: 35.0
# obstacle heights (share of leg length) of the crossing-speed table (Sci Rep 2022), strictly increasing
speed_table_height_share:
- 0.1
- 0.2
- 0.3
# walking speed at each height of speed_table_height_share, m/s
speed_table_mps:
- 0.8
- 0.7
- 0.64
# leg length at which the tabled speeds are taken as measured, for the Froude scaling (modelling choice)
speed_ref_leg_length_mm: 870.0
# trial-to-trial coefficient of variation of the walking speed
speed_cv: 0.05
# gait initiation / termination steps are slower than the crossing (modelling choice)
start_stop_speed_share: 0.7
# swing as a share of the gait cycle in level walking (Perry & Burnfield 2010)
swing_share_of_cycle: 0.4
# each double support as a share of the gait cycle (Perry & Burnfield 2010)
double_support_share_of_cycle: 0.1
# between-trial coefficient of variation of the trailing swing's duration beyond speed and travel (a factor 1
# + cv z drawn per trial, clipped to 0.5-1.5): speed and travel alone gave 7.2 %; 0.09 gives 14.7 % (120
# trials), calibrated on the Awinda laps' right-leg crossing swings (CV 15.7 %, n = 6), lead-type swings (the
# laps hold no trailing crossing: docs/notes/realism.md); against all 11 Awinda crossing swings (12.6 %) 1.17
# x. Larger values widened the trailing swing's shape envelope past the Xu SD target (SD ratio 1.45-1.87 at
# 0.14)
trail_swing_duration_cv: 0.09
# standing still before the first step, s
stand_before_s: 1.0
# standing still after the last step, s
stand_after_s: 1.0
# trial-to-trial jitter of the standing times, SD, s
stand_jitter_s: 0.1
# time for the body to settle at the start and end of a trial, s
settle_s: 0.3
# the pelvis speeds up from standing and slows to standing over this time (modelling choice)
gait_ramp_s: 0.8
# shortest double support of any step, s
min_double_support_s: 0.05
# the trailing foot stays this share of its cycle on the ground after the lead landing (modelling choice;
# level walking: double_support_share_of_cycle)
trail_double_support_share_of_cycle: 0.07
# the closing step lands when the pelvis still has this share of the step to go (modelling choice)
close_land_before_stop_share: 0.1
# lead stride (ankle travel of the sound leg over the obstacle) as share of leg length (Sci Rep 2022: 135-140
# %); the first step from standing takes up the rest, at least the minimum (modelling choice)
lead_stride_share_of_leg: 1.375
# shortest first step from standing, share of leg length
approach_step_min_share_of_leg: 0.2
# lead heel lands this far past the obstacle (J Sports Sci Med 2014;13:724)
lead_heel_past_obstacle_mm: 280.0
# trial-to-trial SD of the lead heel's landing distance past the obstacle, mm
lead_heel_past_obstacle_sd_mm: 30.0
# the lead heel lands at least this far past the obstacle, mm
lead_heel_past_obstacle_min_mm: 150.0
# largest drop of the pelvis below standing at the lead landing (see the generator docstring)
pelvis_max_drop_mm: 50.0
# trailing ankle travel over the obstacle as share of leg length (Sci Rep 2022: lead stride 135-140 %)
trail_stride_share_of_leg: 1.375
# the trailing foot lands at least this far past the lead foot, mm
trail_min_step_past_lead_mm: 300.0
# obstacle heights (share of leg length) of the toe-clearance tables (Sci Rep 2022), strictly increasing
clearance_table_height_share:
- 0.1
- 0.2
- 0.3
# trailing toe clearance at each height of clearance_table_height_share, mm
trail_clearance_table_mm:
- 129.0
- 134.0
- 149.0
# lead toe clearance at each height of clearance_table_height_share, mm
lead_clearance_table_mm:
- 148.0
- 169.0
- 184.0
# the tables are older adults'; young adults clear somewhat less (BIOMECH.md; share: modelling choice)
young_adult_clearance_share: 0.85
# trial-to-trial SD of the toe clearance, mm
clearance_sd_mm: 8.0
# the trailing toe clearance is kept within [min, max], mm
trail_clearance_mm_min: 100.0
# see trail_clearance_mm_min
trail_clearance_mm_max: 150.0
# the lead toe clearance is kept within [min, max], mm
lead_clearance_mm_min: 100.0
# see lead_clearance_mm_min
lead_clearance_mm_max: 200.0
# trailing clearance change per mm of extra foot-obstacle distance (sign: Chou & Draganich 1998; magnitude:
# modelling choice)
trail_clearance_per_distance_mm_per_mm: 0.1
# level-walking minimum toe clearance (Moosabhoy & Gard 2006), the target of the non-crossing steps
level_min_toe_clearance_mm: 19.0
# timing keyframes as shares of the swing: the knee-flexion peak of level walking (Perry & Burnfield 2010) and
# of the crossing swings (modelling choice), which starts the ankle's held swing value in level steps and sets
# the malleolus height peak of level steps; the thigh-flexion peak, where the ankle's held value ends
level_knee_peak_share: 0.33
# thigh-flexion peak of level steps, share of the swing
level_thigh_peak_share: 0.65
# knee-flexion peak of the trailing crossing swing, share of the swing
trail_knee_peak_share: 0.42
# thigh-flexion peak of the trailing crossing swing, share of the swing
trail_thigh_peak_share: 0.65
# knee-flexion peak of the lead crossing swing, share of the swing
lead_knee_peak_share: 0.45
# thigh-flexion peak of the lead crossing swing, share of the swing
lead_thigh_peak_share: 0.65
# keyframe jitter, trial to trial (modelling choice)
keyframe_share_sd: 0.02
# ankle dorsiflexion (+) held in swing: level steps neutral from mid-swing on (Perry & Burnfield 2010);
# crossing swings dorsiflex to about 10-20 deg (Perry & Burnfield 2010 level peak ~10 deg; crossing studies
# report more; mid-band value, see the generator docstring), reached by dorsiflexed_by_share
swing_ankle_deg: 0.0
# ankle dorsiflexion held in crossing swings, degrees (see swing_ankle_deg)
crossing_ankle_deg: 15.0
# the swing foot's toe never goes below the floor: where the ankle profile would put it there (late in a
# swing, the shank still behind the knee while the ankle already heads for the flat landing), the ankle
# dorsiflexes by the smoothed (Gaussian, this SD, seconds) upper envelope of the missing pitch; a modelling
# choice
swing_sole_smoothing_s: 0.02
# share of the swing at each end over which that dorsiflexion fades (C2) to zero, so the ankle joins its toe-
# off and landing stance states; a modelling choice
swing_sole_taper_share: 0.04
# the swing's ankle value is reached by this share of the swing
dorsiflexed_by_share: 0.3
# the malleolus height of a crossing swing peaks when the foot's middle is over this share of the obstacle's
# length, kept within [ankle_peak_share_min, ankle_peak_share_max] of the swing; the solved peak is searched
# up to ankle_peak_above_max_mm above the obstacle (modelling choices)
ankle_peak_over_obstacle_share: 0.5
# see ankle_peak_over_obstacle_share
ankle_peak_share_min: 0.2
# see ankle_peak_over_obstacle_share
ankle_peak_share_max: 0.7
# see ankle_peak_over_obstacle_share, mm
ankle_peak_above_max_mm: 500.0
# a crossing foot has made this share of its forward travel by mid-swing (hip-led, ahead of the body when it
# passes the obstacle; modelling choice)
crossing_travel_share_at_mid_swing: 0.6
# hip and knee are the path's inverse kinematics between these shares of the swing, C2 joint-space quintics
# from the toe-off stance state and to the landing stance state outside (modelling choice)
ik_start_share_of_swing: 0.15
# see ik_start_share_of_swing
ik_end_share_of_swing: 0.8
# the trailing crossing swing follows real joint curves: thigh and knee over the swing (toe-off to landing)
# are the mean Xu 2025 crossing curves (Huang et al. 2025, arXiv 2504.19149; subjects AB01-AB06, both limbs
# pooled, hip minimum to knee minimum, resampled to shares of the swing) at the knots crossing_template_knots
# (11, step 0.1), per obstacle height crossing_template_heights_mm (linear in between); thigh as flexion
# gained since the swing's start (Xu's hip angle is relative to the pelvis)
crossing_template_heights_mm:
- 150.0
- 225.0
- 300.0
# mean Xu 2025 trailing crossing knee at the knots, 150 mm obstacle, degrees
crossing_knee_deg_h150:
- 18.8
- 32.3
- 55.4
- 80.9
- 98.7
- 105.8
- 100.9
- 84.2
- 57.8
- 27.5
- 9.3
# mean Xu 2025 trailing crossing knee at the knots, 225 mm obstacle, degrees
crossing_knee_deg_h225:
- 18.5
- 32.3
- 57.5
- 86.7
- 108.6
- 118.1
- 112.8
- 93.8
- 64.9
- 31.9
- 10.5
# mean Xu 2025 trailing crossing knee at the knots, 300 mm obstacle, degrees
crossing_knee_deg_h300:
- 17.8
- 32.1
- 59.4
- 91.8
- 117.0
- 127.1
- 119.0
- 96.8
- 66.2
- 32.0
- 10.7
# mean Xu 2025 trailing crossing thigh flexion gained since the swing's start at the knots, 150 mm obstacle,
# degrees
crossing_thigh_gain_deg_h150:
- 0.0
- 3.1
- 13.6
- 27.6
- 40.3
- 51.0
- 58.2
- 59.6
- 54.7
- 44.7
- 34.9
# as crossing_thigh_gain_deg_h150, 225 mm obstacle, degrees
crossing_thigh_gain_deg_h225:
- 0.0
- 3.7
- 15.7
- 31.8
- 46.3
- 58.3
- 65.8
- 66.2
- 59.3
- 47.2
- 35.0
# as crossing_thigh_gain_deg_h150, 300 mm obstacle, degrees
crossing_thigh_gain_deg_h300:
- 0.0
- 4.1
- 17.7
- 35.3
- 51.7
- 65.3
- 72.8
- 71.4
- 61.8
- 47.5
- 34.2
# trial-to-trial variation of the trailing swing (calibrated on the same subjects' between-trial SD envelopes,
# see the generator docstring): relative SD of the knee's and the thigh's excursion from the template's end-
# to-end blend, and SD of a timing shift (share of the swing, peaks move by it)
crossing_knee_gain_sd: 0.07
# see crossing_knee_gain_sd: the thigh's relative SD
crossing_thigh_gain_sd: 0.13
# the trailing swing's gains also grow with the foot-obstacle distance (sign: Chou & Draganich 1998;
# magnitude: modelling choice, per mm from the middle of the configured distance range); with the residual SDs
# above the trailing gains' total spread is about 0.10 (knee) and 0.15 (thigh)
trail_gain_per_distance_per_mm: 0.0012
# as crossing_knee_gain_sd for the lead swing, which has no distance term: calibrated on the same between-
# trial SD envelopes (see the generator docstring)
lead_knee_gain_sd: 0.12
# as crossing_thigh_gain_sd for the lead swing (see lead_knee_gain_sd)
lead_thigh_gain_sd: 0.16
# the pelvis lags its path by this much at the lead toe-off (a C2 smoothstep of the distance walked from the
# start; caught up, C2, by the lead landing, so every placement, swing time and the landing state are
# unchanged; the first step's landing bounds the pelvis height, see the generator): the gait initiation from
# standing is slower over the first step and the lead leg leaves with the pelvis less far ahead of it.
# Calibrated on the Xu 2025 crossings (AB01-AB06; AB07-AB08 held out): the lead thigh's minimum (median of the
# default trials -10.8 deg; -20.2 without the lag) is the real hip minimum, mean -12.0 / -11.0 / -10.1 deg at
# 150 / 225 / 300 mm (docs/notes/realism.md, 'Lead swing placement')
lead_pelvis_lag_mm: 80.0
# posterior pelvic tilt at mid lead swing (C2 bump over the swing; the Kiel crossing: 6.8 deg, the segment
# ends' mean minus the swing's minimum): the thigh against the vertical is the template's hip angle plus it
lead_pelvic_tilt_deg: 6.8
# as lead_pelvic_tilt_deg for the trailing swing (the Kiel crossing: 4.1 deg)
trail_pelvic_tilt_deg: 4.1
# loading-response knee flexion of the lead limb after its crossing landing, which holds the pelvis while the
# trailing foot crosses (the Kiel crossing: 8.1 deg, the knee's maximum within 0.3 s of the landing's knee
# minimum less that minimum; its trailing limb after its landing: 18.1 deg, for which the level value
# loading_knee_flexion_deg is kept)
lead_loading_knee_flexion_deg: 8.1
# SD of the trailing swing's timing shift, share of the swing (see crossing_knee_gain_sd)
crossing_timing_sd_share: 0.025
# mean of the crossing swings' timing shift, share of the swing (negative: peaks later). The real swings' per-
# trial peaks come later than their mean curve's (median thigh peak 0.65-0.68 of the swing, mean curve
# 0.63-0.67, Xu 2025 AB01-AB06) and the synthetic segment starts at the thigh minimum, 10-15 ms after toe-off:
# unshifted, the synthetic peaks came 0.01-0.03 early
crossing_timing_shift_mean_share: -0.015
# the template joins the stance states at toe-off and landing by C2 quintics over this share of the swing at
# each end (modelling choice)
crossing_blend_share_of_swing: 0.05
# the stance states at toe-off and landing differ from the template's ends: each difference fades out over
# this share of the swing from its end (modelling choice)
crossing_end_share_of_swing: 0.2
# latest share of the template at which a swing may take it up (the toe-off knee flexion decides; modelling
# choice)
crossing_toe_off_share_max: 0.3
# heel rise (terminal stance + pre-swing) as share of the cycle (Perry & Burnfield 2010: 31 -> 62 %)
heel_rise_share_of_cycle: 0.31
# heel rise of the lead leg before its crossing swing, share of the cycle: that leg starts from standing (gait
# initiation), so its pre-swing is the heel rise alone; calibrated on the Xu 2025 crossings (AB01-AB06: knee
# 18 deg at the hip minimum, toe-off at 0.16 of the swing, thigh rising from its minimum at once); 0.31
# (heel_rise_share_of_cycle) left the thigh flat while the knee flexed to 45 deg
lead_heel_rise_share_of_cycle: 0.12
# the lead thigh rises from its minimum already in its heel rise (by 20-25 deg, the real swings 9-10 deg to
# toe-off); this share of that rise is counted against the template's thigh gain when the swing takes the
# template up (1: the gain from the minimum is the template's; 0: the template's remaining excursion
# unscaled). Modelling choice calibrated on the Xu 2025 AB01-AB06 lead rows: 0.89 keeps both the offset-free
# thigh RMSE (<= 4 deg) and the thigh peak above the swing's start (+-4 deg) within target at 150 mm, where
# they pull in opposite directions
lead_stance_rise_counted_share: 0.89
# foot pitch at toe-off (heel raised about the toe during pre-swing; negative = heel up)
toe_off_foot_pitch_deg: -55.0
# knee flexion of the straight stance leg: the Xu 2025 crossings' knee at heel strike (mean 9.3-10.7 deg at
# 150-300 mm, AB01-AB06; see the generator docstring)
stance_knee_min_deg: 10.0
# loading-response knee flexion after each landing (Perry & Burnfield 2010: about 15-20 deg)
loading_knee_flexion_deg: 15.0
# share of the gait cycle over which the loading-response knee flexion comes and goes
loading_share_of_cycle: 0.35
# the pelvis path is smoothed over this window, s
pelvis_smoothing_s: 0.04
# the pelvis passes from the stance leg's height to the landing leg's over this last share of a swing
# (modelling choice: the body stays up while the foot crosses, then lowers onto the landing leg)
support_transfer_share_of_swing: 0.3
# time step of the internal simulation grid (markers and IMU are sampled from it)
sim_dt_s: 0.001
solve:
  # solve each crossing swing for clearance (refusing a trial it cannot clear, which is drawn again); off: the
  # drawn curves on the planned pelvis, whose feet pass through the obstacle in most trials
  enabled: true
  # the toe passes at least this far above the obstacle's top (a hard constraint); the drawn clearance is the
  # target, its shortfall charged by clearance_cost_deg2
  toe_clearance_min_mm: 20.0
  # cost of each 10 mm the toe falls short of the drawn clearance (squared), in the objective's units
  clearance_cost_deg2: 4.0
  # the lead foot lands this much further ahead of the pelvis, tried in turn until both crossing swings clear,
  # mm
  lead_offset_changes_mm:
  - 0.0
  - 50.0
  - -50.0
  - 100.0
  - -100.0
  - 150.0
  # the whole sole (heel-toe line) passes at least this far above the obstacle's top, mm
  sole_clearance_min_mm: 20.0
  # toe, heel and malleolus stay at least this far outside the obstacle's side-view box at every instant, mm
  outside_margin_mm: 10.0
  # cost of a 50 mm pelvis shift (or a tilt change of tilt_scale_share) in the objective's units: mean squared
  # change of hip and knee curves, deg^2
  pelvis_cost_deg2: 1.0
  # the pelvic tilt's amplitude change that costs pelvis_cost_deg2, share of the configured tilt
  tilt_scale_share: 0.5
  # bound of the mid-swing hip-angle offset, deg
  thigh_offset_max_deg: 15.0
  # bound of the mid-swing knee-angle offset, deg
  knee_offset_max_deg: 20.0
  # bound of each of the pelvis's forward shifts over the swing (symmetric and antisymmetric), mm
  pelvis_shift_max_mm: 150.0
  # the pelvis keeps moving forward at least this fast over the swing, m/s
  pelvis_min_speed_mps: 0.1
  # the solve evaluates every grid_step-th sample of the simulation grid (checked on all of them)
  grid_step: 8
  # on the full grid the toe clearance may fall this much short of the target the coarse solve met, mm
  full_grid_tolerance_mm: 2.0
  # a trial whose crossing the solve cannot clear is refused and drawn again (its own seed keys) up to this
  # many times
  max_redraws: 5
  # a solution that changes the curves by more than this (mean squared change of hip and knee plus the charged
  # parts, deg^2; 400 = 20 deg RMS) is refused: the crossing is no longer the drawn real one (the next lead
  # placement is tried, then the trial drawn again)
  max_cost_deg2: 400.0
  # a start whose solution costs less than this ends the search over starts, deg^2
  good_enough_cost_deg2: 25.0
  # iterations of each SLSQP start
  max_iterations: 40
coupling:
  # weight of the lead thigh's gain draw in the lead knee's
  lead_knee_on_lead_thigh: 0.95
  # weight of the lead thigh's gain draw in the trailing knee's
  trail_knee_on_lead_thigh: 0.97
  # weight of the lead thigh's gain draw in the trailing thigh's
  trail_thigh_on_lead_thigh: 0.45
