"""Configuration of the synthetic obstacle-crossing generator. Owned by ``obstacle_phase.synth``.

Every number the generator uses is a field here, with its unit in the name; the sources of the published
values are listed in :mod:`obstacle_phase.synth.generator` (module docstring) next to what each is used for.
Fields marked "modelling choice" are not from a publication: they set the shape of the model and are
documented as such.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from itertools import pairwise
from typing import ClassVar

from obstacle_phase.config_base import check, param, validate


@dataclass
class SolveConfig:
    """The crossing swing's clearance solve (``obstacle_phase.synth.swing_solve``): its constraints, the
    costs of its free parts and their bounds. Every value here is a modelling choice."""

    enabled: bool = param(
        True, doc="solve each crossing swing for clearance (refusing a trial it cannot clear, which is drawn "
                  "again); off: the drawn curves on the planned pelvis, whose feet pass through the obstacle in "
                  "most trials")
    toe_clearance_min_mm: float = param(
        20.0, ge=0.0, le=1000.0,
        doc="the toe passes at least this far above the obstacle's top (a hard constraint); the drawn "
            "clearance is the target, its shortfall charged by clearance_cost_deg2")
    clearance_cost_deg2: float = param(
        4.0, ge=0.0, le=1e6,
        doc="cost of each 10 mm the toe falls short of the drawn clearance (squared), in the objective's units")
    lead_offset_changes_mm: list[float] = param(
        factory=lambda: [0.0, 50.0, -50.0, 100.0, -100.0, 150.0], ge=-1000.0, le=1000.0, min_items=1, max_items=20,
        doc="the lead foot lands this much further ahead of the pelvis, tried in turn until both crossing "
            "swings clear, mm")
    sole_clearance_min_mm: float = param(
        20.0, ge=0.0, le=1000.0,
        doc="the whole sole (heel-toe line) passes at least this far above the obstacle's top, mm")
    outside_margin_mm: float = param(
        10.0, ge=0.0, le=1000.0,
        doc="toe, heel and malleolus stay at least this far outside the obstacle's side-view box at every "
            "instant, mm")
    pelvis_cost_deg2: float = param(
        1.0, gt=0.0, le=1e6,
        doc="cost of a 50 mm pelvis shift (or a tilt change of tilt_scale_share) in the objective's units: "
            "mean squared change of hip and knee curves, deg^2")
    tilt_scale_share: float = param(
        0.5, gt=0.0, le=10.0,
        doc="the pelvic tilt's amplitude change that costs pelvis_cost_deg2, share of the configured tilt")
    thigh_offset_max_deg: float = param(
        15.0, ge=0.0, le=90.0,
        doc="bound of the mid-swing hip-angle offset, deg")
    knee_offset_max_deg: float = param(
        20.0, ge=0.0, le=90.0,
        doc="bound of the mid-swing knee-angle offset, deg")
    pelvis_shift_max_mm: float = param(
        150.0, ge=0.0, le=1000.0,
        doc="bound of each of the pelvis's forward shifts over the swing (symmetric and antisymmetric), mm")
    pelvis_min_speed_mps: float = param(
        0.1, ge=0.0, le=10.0,
        doc="the pelvis keeps moving forward at least this fast over the swing, m/s")
    grid_step: int = param(
        8, ge=1, le=100,
        doc="the solve evaluates every grid_step-th sample of the simulation grid (checked on all of them)")
    full_grid_tolerance_mm: float = param(
        2.0, ge=0.0, le=100.0,
        doc="on the full grid the toe clearance may fall this much short of the target the coarse solve met, mm")
    max_redraws: int = param(
        5, ge=0, le=100,
        doc="a trial whose crossing the solve cannot clear is refused and drawn again (its own seed keys) up "
            "to this many times")
    max_cost_deg2: float = param(
        400.0, gt=0.0, le=1e6,
        doc="a solution that changes the curves by more than this (mean squared change of hip and knee plus the "
            "charged parts, deg^2; 400 = 20 deg RMS) is refused: the crossing is no longer the drawn real one "
            "(the next lead placement is tried, then the trial drawn again)")
    good_enough_cost_deg2: float = param(
        25.0, ge=0.0, le=1e6,
        doc="a start whose solution costs less than this ends the search over starts, deg^2")
    max_iterations: int = param(
        40, ge=1, le=10000,
        doc="iterations of each SLSQP start")

    def __post_init__(self) -> None:
        validate(self, "synth.solve")


@dataclass
class CouplingConfig:
    """How the two crossing swings of a trial go together: one factor, the lead thigh's gain draw (unit
    normal), carried into the lead knee's and the trailing knee's and thigh's gain draws with these weights,
    the rest of each one's unit variance drawn on its own (so every gain keeps its SD). The real lead -> trail
    pairs (the Awinda laps' calibration recordings) show one such factor: the lead thigh, lead knee and
    trailing knee peaks correlate 0.76-0.88 within a recording (docs/synth.md). The weights were chosen on
    those recordings only (the held-out ones reported apart): the synthetic within-height correlations come
    out at or below the real within-recording ones, never above."""

    lead_knee_on_lead_thigh: float = param(
        0.95, ge=-1.0, le=1.0,
        doc="weight of the lead thigh's gain draw in the lead knee's")
    trail_knee_on_lead_thigh: float = param(
        0.97, ge=-1.0, le=1.0,
        doc="weight of the lead thigh's gain draw in the trailing knee's")
    trail_thigh_on_lead_thigh: float = param(
        0.45, ge=-1.0, le=1.0,
        doc="weight of the lead thigh's gain draw in the trailing thigh's")

    def __post_init__(self) -> None:
        validate(self, "synth.coupling")


@dataclass
class SynthConfig:
    trials_per_subject: int = param(
        24, ge=1, le=10000,
        doc="trials generated per subject")
    # --- obstacle and approach (paper Table I / section II; METHOD section 1), drawn uniformly per trial
    obstacle_height_mm_min: float = param(
        150.0, gt=0.0, le=10000.0,
        doc="obstacle height, drawn uniformly per trial between min and max, mm")
    obstacle_height_mm_max: float = param(
        300.0, ge=0.0, le=10000.0,
        doc="see obstacle_height_mm_min")
    obstacle_length_mm_min: float = param(
        140.0, gt=0.0, le=10000.0,
        doc="obstacle length along the walking direction, drawn uniformly per trial, mm")
    obstacle_length_mm_max: float = param(
        270.0, ge=0.0, le=10000.0,
        doc="see obstacle_length_mm_min")
    obstacle_distance_mm_min: float = param(
        100.0, ge=0.0, le=10000.0,
        doc="approach distance from the trailing toe to the obstacle, drawn uniformly per trial, mm")
    obstacle_distance_mm_max: float = param(
        300.0, ge=0.0, le=10000.0,
        doc="see obstacle_distance_mm_min")
    # --- sensors
    mocap_rate_hz: float = param(
        120.0, gt=0.0, le=10000.0,
        doc="motion-capture frame rate, Hz")
    imu_rate_hz: float = param(
        100.0, gt=0.0, le=10000.0,
        doc="IMU sample rate, Hz")
    marker_noise_mm: float = param(
        1.0, ge=0.0, le=10000.0,
        doc="Gaussian noise on every marker coordinate, SD, mm")
    occlusion_gaps_per_marker: float = param(
        0.5, ge=0.0, le=1e6,
        doc="occlusion gaps (NaN runs) per marker per trial: Poisson mean, and gap length range in frames")
    occlusion_min_frames: int = param(
        2, ge=1, le=10000,
        doc="shortest occlusion gap, frames")
    occlusion_max_frames: int = param(
        8, ge=1, le=10000,
        doc="longest occlusion gap, frames")
    imu_clock_offset_s_min: float = param(
        0.2, ge=0.0, le=600.0,
        doc="IMU clock offset (imu_time - mocap_time) drawn uniformly per trial; >= 0 keeps IMU stamps >= 0")
    imu_clock_offset_s_max: float = param(
        3.0, ge=0.0, le=600.0,
        doc="see imu_clock_offset_s_min")
    acc_noise_density_ug_per_rthz: float = param(
        200.0, ge=0.0, le=1e6,
        doc="Xsens MTw Awinda sensor specifications (user manual MW0502P; see generator docstring)")
    acc_bias_sd_mg: float = param(
        0.1, ge=0.0, le=1e6,
        doc="accelerometer bias, SD per axis and trial, mg (MTw Awinda specification)")
    gyro_noise_density_degps_per_rthz: float = param(
        0.01, ge=0.0, le=180.0,
        doc="gyroscope noise density, deg/s per sqrt(Hz) (MTw Awinda specification)")
    gyro_bias_sd_deg_per_h: float = param(
        10.0, ge=0.0, le=180.0,
        doc="gyroscope bias, SD per axis and trial, deg/h (MTw Awinda in-run bias stability)")
    gyro_drift_degps_per_rts: float = param(
        0.002, ge=0.0, le=180.0,
        doc="gyro bias random walk (drift) in deg/s per sqrt(s); modelling choice, 0 disables")
    imu_mount_misalignment_sd_deg: float = param(
        3.0, ge=0.0, le=180.0,
        doc="sensor-on-shank mounting misalignment, SD per axis (modelling choice)")
    # --- anthropometry (Winter 2009, Table 4.1: segment lengths as a share of body height)
    thigh_share_of_leg: float = param(
        0.499, gt=0.0, lt=1.0,
        doc="thigh length as a share of the leg length (Winter 2009)")
    foot_length_share_of_height: float = param(
        0.152, gt=0.0, le=1e6,
        doc="foot length as a share of body height (Winter 2009)")
    ankle_height_share_of_height: float = param(
        0.039, gt=0.0, le=1e6,
        doc="ankle (malleolus) height above the sole as a share of body height (Winter 2009)")
    ankle_from_heel_share_of_foot: float = param(
        0.25, gt=0.0, lt=1.0,
        doc="lateral malleolus position along the foot from the heel (modelling choice)")
    inter_asis_share_of_height: float = param(
        0.14, gt=0.0, le=1e6,
        doc="distance between the two ASIS markers as a share of body height")
    hip_joint_half_width_mm: float = param(
        85.0, gt=0.0, le=10000.0,
        doc="lateral distance of each hip joint centre from the pelvis midline, mm")
    step_width_mm: float = param(
        100.0, ge=0.0, le=10000.0,
        doc="lateral distance between the feet, mm")
    epicondyle_lateral_mm: float = param(
        50.0, ge=0.0, le=10000.0,
        doc="lateral offset of the femoral epicondyle marker from the knee joint centre, mm")
    malleolus_lateral_mm: float = param(
        35.0, ge=0.0, le=10000.0,
        doc="lateral offset of the malleolus marker from the ankle joint centre, mm")
    # --- timing (Froude / dynamic similarity; Sci Rep 2022 crossing speeds; Perry & Burnfield 2010)
    speed_table_height_share: list[float] = param(
        factory=lambda: [0.10, 0.20, 0.30], ge=0.0, le=10.0, min_items=2, max_items=100,
        doc="obstacle heights (share of leg length) of the crossing-speed table (Sci Rep 2022), strictly "
            "increasing")
    speed_table_mps: list[float] = param(
        factory=lambda: [0.80, 0.70, 0.64], gt=0.0, le=100.0, min_items=2, max_items=100,
        doc="walking speed at each height of speed_table_height_share, m/s")
    speed_ref_leg_length_mm: float = param(
        870.0, gt=0.0, le=10000.0,
        doc="leg length at which the tabled speeds are taken as measured, for the Froude scaling (modelling "
            "choice)")
    speed_cv: float = param(
        0.05, gt=0.0, le=1e6,
        doc="trial-to-trial coefficient of variation of the walking speed")
    start_stop_speed_share: float = param(
        0.7, gt=0.0, le=1e6,
        doc="gait initiation / termination steps are slower than the crossing (modelling choice)")
    swing_share_of_cycle: float = param(
        0.40, gt=0.0, lt=1.0,
        doc="swing as a share of the gait cycle in level walking (Perry & Burnfield 2010)")
    double_support_share_of_cycle: float = param(
        0.10, gt=0.0, lt=1.0,
        doc="each double support as a share of the gait cycle (Perry & Burnfield 2010)")
    trail_swing_duration_cv: float = param(
        0.09, ge=0.0, le=0.5,
        doc="between-trial coefficient of variation of the trailing swing's duration beyond speed and travel "
            "(a factor 1 + cv z drawn per trial, clipped to 0.5-1.5): speed and travel alone gave 7.2 %; 0.09 "
            "gives 14.7 % (120 trials), calibrated on the Awinda laps' right-leg crossing swings (CV 15.7 %, n = "
            "6), lead-type swings (the laps hold no trailing crossing: docs/notes/realism.md); against all 11 Awinda "
            "crossing swings (12.6 %) 1.17 x. Larger values widened the trailing swing's shape envelope past the "
            "Xu SD target (SD ratio 1.45-1.87 at 0.14)")
    stand_before_s: float = param(
        1.0, gt=0.0, le=600.0,
        doc="standing still before the first step, s")
    stand_after_s: float = param(
        1.0, gt=0.0, le=600.0,
        doc="standing still after the last step, s")
    stand_jitter_s: float = param(
        0.1, ge=0.0, le=600.0,
        doc="trial-to-trial jitter of the standing times, SD, s")
    settle_s: float = param(
        0.3, gt=0.0, le=600.0,
        doc="time for the body to settle at the start and end of a trial, s")
    gait_ramp_s: float = param(
        0.8, gt=0.0, le=600.0,
        doc="the pelvis speeds up from standing and slows to standing over this time (modelling choice)")
    min_double_support_s: float = param(
        0.05, gt=0.0, le=600.0,
        doc="shortest double support of any step, s")
    trail_double_support_share_of_cycle: float = param(
        0.07, gt=0.0, lt=1.0,
        doc="the trailing foot stays this share of its cycle on the ground after the lead landing (modelling "
            "choice; level walking: double_support_share_of_cycle)")
    close_land_before_stop_share: float = param(
        0.1, gt=0.0, lt=1.0,
        doc="the closing step lands when the pelvis still has this share of the step to go (modelling choice)")
    # --- placement of the feet
    lead_stride_share_of_leg: float = param(
        1.375, gt=0.0, le=1e6,
        doc="lead stride (ankle travel of the sound leg over the obstacle) as share of leg length (Sci Rep "
            "2022: 135-140 %); the first step from standing takes up the rest, at least the minimum "
            "(modelling choice)")
    approach_step_min_share_of_leg: float = param(
        0.2, gt=0.0, le=1e6,
        doc="shortest first step from standing, share of leg length")
    lead_heel_past_obstacle_mm: float = param(
        280.0, ge=0.0, le=10000.0,
        doc="lead heel lands this far past the obstacle (J Sports Sci Med 2014;13:724)")
    lead_heel_past_obstacle_sd_mm: float = param(
        30.0, ge=0.0, le=10000.0,
        doc="trial-to-trial SD of the lead heel's landing distance past the obstacle, mm")
    lead_heel_past_obstacle_min_mm: float = param(
        150.0, ge=0.0, le=10000.0,
        doc="the lead heel lands at least this far past the obstacle, mm")
    pelvis_max_drop_mm: float = param(
        50.0, gt=0.0, le=10000.0,
        doc="largest drop of the pelvis below standing at the lead landing (see the generator docstring)")
    trail_stride_share_of_leg: float = param(
        1.375, gt=0.0, le=1e6,
        doc="trailing ankle travel over the obstacle as share of leg length (Sci Rep 2022: lead stride "
            "135-140 %)")
    trail_min_step_past_lead_mm: float = param(
        300.0, ge=0.0, le=10000.0,
        doc="the trailing foot lands at least this far past the lead foot, mm")
    # --- toe clearance targets (Sci Rep 2022 at obstacles of 10/20/30 % of leg length)
    clearance_table_height_share: list[float] = param(
        factory=lambda: [0.10, 0.20, 0.30], ge=0.0, le=10.0, min_items=2, max_items=100,
        doc="obstacle heights (share of leg length) of the toe-clearance tables (Sci Rep 2022), strictly "
            "increasing")
    trail_clearance_table_mm: list[float] = param(
        factory=lambda: [129.0, 134.0, 149.0], gt=0.0, le=10000.0, min_items=2, max_items=100,
        doc="trailing toe clearance at each height of clearance_table_height_share, mm")
    lead_clearance_table_mm: list[float] = param(
        factory=lambda: [148.0, 169.0, 184.0], gt=0.0, le=10000.0, min_items=2, max_items=100,
        doc="lead toe clearance at each height of clearance_table_height_share, mm")
    young_adult_clearance_share: float = param(
        0.85, gt=0.0, lt=1.0,
        doc="the tables are older adults'; young adults clear somewhat less (BIOMECH.md; share: modelling "
            "choice)")
    clearance_sd_mm: float = param(
        8.0, ge=0.0, le=10000.0,
        doc="trial-to-trial SD of the toe clearance, mm")
    trail_clearance_mm_min: float = param(
        100.0, ge=0.0, le=10000.0,
        doc="the trailing toe clearance is kept within [min, max], mm")
    trail_clearance_mm_max: float = param(
        150.0, ge=0.0, le=10000.0,
        doc="see trail_clearance_mm_min")
    lead_clearance_mm_min: float = param(
        100.0, ge=0.0, le=10000.0,
        doc="the lead toe clearance is kept within [min, max], mm")
    lead_clearance_mm_max: float = param(
        200.0, ge=0.0, le=10000.0,
        doc="see lead_clearance_mm_min")
    trail_clearance_per_distance_mm_per_mm: float = param(
        0.1, ge=-10.0, le=10.0,
        doc="trailing clearance change per mm of extra foot-obstacle distance (sign: Chou & Draganich 1998; "
            "magnitude: modelling choice)")
    level_min_toe_clearance_mm: float = param(
        19.0, ge=0.0, le=10000.0,
        doc="level-walking minimum toe clearance (Moosabhoy & Gard 2006), the target of the non-crossing "
            "steps")
    # --- swing (see the generator docstring, "Swing"): the malleolus follows a planned path, the ankle
    # joint its swing profile, hip and knee are the inverse kinematics
    level_knee_peak_share: float = param(
        0.33, gt=0.0, lt=1.0,
        doc="timing keyframes as shares of the swing: the knee-flexion peak of level walking (Perry & "
            "Burnfield 2010) and of the crossing swings (modelling choice), which starts the ankle's held "
            "swing value in level steps and sets the malleolus height peak of level steps; the thigh-flexion "
            "peak, where the ankle's held value ends")
    level_thigh_peak_share: float = param(
        0.65, gt=0.0, lt=1.0,
        doc="thigh-flexion peak of level steps, share of the swing")
    trail_knee_peak_share: float = param(
        0.42, gt=0.0, lt=1.0,
        doc="knee-flexion peak of the trailing crossing swing, share of the swing")
    trail_thigh_peak_share: float = param(
        0.65, gt=0.0, lt=1.0,
        doc="thigh-flexion peak of the trailing crossing swing, share of the swing")
    lead_knee_peak_share: float = param(
        0.45, gt=0.0, lt=1.0,
        doc="knee-flexion peak of the lead crossing swing, share of the swing")
    lead_thigh_peak_share: float = param(
        0.65, gt=0.0, lt=1.0,
        doc="thigh-flexion peak of the lead crossing swing, share of the swing")
    keyframe_share_sd: float = param(
        0.02, ge=0.0, le=1e6,
        doc="keyframe jitter, trial to trial (modelling choice)")
    swing_ankle_deg: float = param(
        0.0, ge=-30.0, le=30.0,
        doc="ankle dorsiflexion (+) held in swing: level steps neutral from mid-swing on (Perry & Burnfield "
            "2010); crossing swings dorsiflex to about 10-20 deg (Perry & Burnfield 2010 level peak ~10 deg; "
            "crossing studies report more; mid-band value, see the generator docstring), reached by "
            "dorsiflexed_by_share")
    crossing_ankle_deg: float = param(
        15.0, ge=-30.0, le=30.0,
        doc="ankle dorsiflexion held in crossing swings, degrees (see swing_ankle_deg)")
    swing_sole_smoothing_s: float = param(
        0.02, gt=0.0, le=0.2,
        doc="the swing foot's toe never goes below the floor: where the ankle profile would put it there (late "
            "in a swing, the shank still behind the knee while the ankle already heads for the flat landing), "
            "the ankle dorsiflexes by the smoothed (Gaussian, this SD, seconds) upper envelope of the missing "
            "pitch; a modelling choice")
    swing_sole_taper_share: float = param(
        0.04, gt=0.0, lt=0.5,
        doc="share of the swing at each end over which that dorsiflexion fades (C2) to zero, so the ankle "
            "joins its toe-off and landing stance states; a modelling choice")
    dorsiflexed_by_share: float = param(
        0.3, gt=0.0, lt=1.0,
        doc="the swing's ankle value is reached by this share of the swing")
    ankle_peak_over_obstacle_share: float = param(
        0.5, gt=0.0, lt=1.0,
        doc="the malleolus height of a crossing swing peaks when the foot's middle is over this share of the "
            "obstacle's length, kept within [ankle_peak_share_min, ankle_peak_share_max] of the swing; the "
            "solved peak is searched up to ankle_peak_above_max_mm above the obstacle (modelling choices)")
    ankle_peak_share_min: float = param(
        0.2, gt=0.0, lt=1.0,
        doc="see ankle_peak_over_obstacle_share")
    ankle_peak_share_max: float = param(
        0.7, gt=0.0, lt=1.0,
        doc="see ankle_peak_over_obstacle_share")
    ankle_peak_above_max_mm: float = param(
        500.0, gt=0.0, le=10000.0,
        doc="see ankle_peak_over_obstacle_share, mm")
    crossing_travel_share_at_mid_swing: float = param(
        0.6, gt=0.0, lt=1.0,
        doc="a crossing foot has made this share of its forward travel by mid-swing (hip-led, ahead of the "
            "body when it passes the obstacle; modelling choice)")
    ik_start_share_of_swing: float = param(
        0.15, gt=0.0, lt=1.0,
        doc="hip and knee are the path's inverse kinematics between these shares of the swing, C2 joint-space "
            "quintics from the toe-off stance state and to the landing stance state outside (modelling "
            "choice)")
    ik_end_share_of_swing: float = param(
        0.8, gt=0.0, lt=1.0,
        doc="see ik_start_share_of_swing")
    crossing_template_heights_mm: list[float] = param(
        factory=lambda: [150.0, 225.0, 300.0], gt=0.0, le=10000.0, min_items=3, max_items=3,
        doc="the trailing crossing swing follows real joint curves: thigh and knee over the swing (toe-off to "
            "landing) are the mean Xu 2025 crossing curves (Huang et al. 2025, arXiv 2504.19149; subjects "
            "AB01-AB06, both limbs pooled, hip minimum to knee minimum, resampled to shares of the swing) at "
            "the knots crossing_template_knots (11, step 0.1), per obstacle height "
            "crossing_template_heights_mm (linear in between); thigh as flexion gained since the swing's "
            "start (Xu's hip angle is relative to the pelvis)")
    crossing_knee_deg_h150: list[float] = param(
        factory=lambda: [
                18.8, 32.3, 55.4, 80.9, 98.7, 105.8, 100.9, 84.2, 57.8, 27.5, 9.3],
        ge=-180.0, le=180.0, min_items=11, max_items=11,
        doc="mean Xu 2025 trailing crossing knee at the knots, 150 mm obstacle, degrees")
    crossing_knee_deg_h225: list[float] = param(
        factory=lambda: [
                18.5, 32.3, 57.5, 86.7, 108.6, 118.1, 112.8, 93.8, 64.9, 31.9, 10.5],
        ge=-180.0, le=180.0, min_items=11, max_items=11,
        doc="mean Xu 2025 trailing crossing knee at the knots, 225 mm obstacle, degrees")
    crossing_knee_deg_h300: list[float] = param(
        factory=lambda: [
                17.8, 32.1, 59.4, 91.8, 117.0, 127.1, 119.0, 96.8, 66.2, 32.0, 10.7],
        ge=-180.0, le=180.0, min_items=11, max_items=11,
        doc="mean Xu 2025 trailing crossing knee at the knots, 300 mm obstacle, degrees")
    crossing_thigh_gain_deg_h150: list[float] = param(
        factory=lambda: [
                0.0, 3.1, 13.6, 27.6, 40.3, 51.0, 58.2, 59.6, 54.7, 44.7, 34.9],
        ge=-180.0, le=180.0, min_items=11, max_items=11,
        doc="mean Xu 2025 trailing crossing thigh flexion gained since the swing's start at the knots, 150 mm "
            "obstacle, degrees")
    crossing_thigh_gain_deg_h225: list[float] = param(
        factory=lambda: [
                0.0, 3.7, 15.7, 31.8, 46.3, 58.3, 65.8, 66.2, 59.3, 47.2, 35.0],
        ge=-180.0, le=180.0, min_items=11, max_items=11,
        doc="as crossing_thigh_gain_deg_h150, 225 mm obstacle, degrees")
    crossing_thigh_gain_deg_h300: list[float] = param(
        factory=lambda: [
                0.0, 4.1, 17.7, 35.3, 51.7, 65.3, 72.8, 71.4, 61.8, 47.5, 34.2],
        ge=-180.0, le=180.0, min_items=11, max_items=11,
        doc="as crossing_thigh_gain_deg_h150, 300 mm obstacle, degrees")
    crossing_knee_gain_sd: float = param(
        0.07, ge=0.0, le=1e6,
        doc="trial-to-trial variation of the trailing swing (calibrated on the same subjects' between-trial "
            "SD envelopes, see the generator docstring): relative SD of the knee's and the thigh's excursion "
            "from the template's end-to-end blend, and SD of a timing shift (share of the swing, peaks move "
            "by it)")
    crossing_thigh_gain_sd: float = param(
        0.13, ge=0.0, le=1e6,
        doc="see crossing_knee_gain_sd: the thigh's relative SD")
    trail_gain_per_distance_per_mm: float = param(
        0.0012, ge=0.0, le=10000.0,
        doc="the trailing swing's gains also grow with the foot-obstacle distance (sign: Chou & Draganich "
            "1998; magnitude: modelling choice, per mm from the middle of the configured distance range); "
            "with the residual SDs above the trailing gains' total spread is about 0.10 (knee) and 0.15 "
            "(thigh)")
    lead_knee_gain_sd: float = param(
        0.12, ge=0.0, le=1e6,
        doc="as crossing_knee_gain_sd for the lead swing, which has no distance term: calibrated on the same "
            "between-trial SD envelopes (see the generator docstring)")
    lead_thigh_gain_sd: float = param(
        0.16, ge=0.0, le=1e6,
        doc="as crossing_thigh_gain_sd for the lead swing (see lead_knee_gain_sd)")
    # --- the pelvis over the lead swing
    lead_pelvis_lag_mm: float = param(
        80.0, ge=0.0, le=500.0,
        doc="the pelvis lags its path by this much at the lead toe-off (a C2 smoothstep of the distance walked "
            "from the start; caught up, C2, by the lead landing, so every placement, swing time and the landing "
            "state are unchanged; the first step's landing bounds the pelvis height, see the generator): the gait initiation from standing is slower over the first step and the lead "
            "leg leaves with the pelvis less far ahead of it. Calibrated on the Xu 2025 crossings (AB01-AB06; "
            "AB07-AB08 held out): the lead thigh's minimum (median of the default trials -10.8 deg; -20.2 "
            "without the lag) is the real hip minimum, mean -12.0 / -11.0 / -10.1 deg at 150 / 225 / 300 mm "
            "(docs/notes/realism.md, 'Lead swing placement')")
    # --- pelvis and feet over the obstacle, from the Kiel crossing
    lead_pelvic_tilt_deg: float = param(
        6.8, ge=-30.0, le=30.0,
        doc="posterior pelvic tilt at mid lead swing (C2 bump over the swing; the Kiel crossing: 6.8 deg, the "
            "segment ends' mean minus the swing's minimum): the thigh against the vertical is the template's hip "
            "angle plus it")
    trail_pelvic_tilt_deg: float = param(
        4.1, ge=-30.0, le=30.0,
        doc="as lead_pelvic_tilt_deg for the trailing swing (the Kiel crossing: 4.1 deg)")
    lead_loading_knee_flexion_deg: float = param(
        8.1, ge=0.0, le=90.0,
        doc="loading-response knee flexion of the lead limb after its crossing landing, which holds the pelvis "
            "while the trailing foot crosses (the Kiel crossing: 8.1 deg, the knee's maximum within 0.3 s of the "
            "landing's knee minimum less that minimum; its trailing limb after its landing: 18.1 deg, for which "
            "the level value loading_knee_flexion_deg is kept)")
    crossing_timing_sd_share: float = param(
        0.025, ge=0.0, le=1e6,
        doc="SD of the trailing swing's timing shift, share of the swing (see crossing_knee_gain_sd)")
    crossing_timing_shift_mean_share: float = param(
        -0.015, ge=-0.1, le=0.1,
        doc="mean of the crossing swings' timing shift, share of the swing (negative: peaks later). The real "
            "swings' per-trial peaks come later than their mean curve's (median thigh peak 0.65-0.68 of the "
            "swing, mean curve 0.63-0.67, Xu 2025 AB01-AB06) and the synthetic segment starts at the thigh "
            "minimum, 10-15 ms after toe-off: unshifted, the synthetic peaks came 0.01-0.03 early")
    crossing_blend_share_of_swing: float = param(
        0.05, gt=0.0, lt=0.5,
        doc="the template joins the stance states at toe-off and landing by C2 quintics over this share of "
            "the swing at each end (modelling choice)")
    crossing_end_share_of_swing: float = param(
        0.2, gt=0.0, le=0.5,
        doc="the stance states at toe-off and landing differ from the template's ends: each difference fades "
            "out over this share of the swing from its end (modelling choice)")
    crossing_toe_off_share_max: float = param(
        0.3, ge=0.0, le=0.5,
        doc="latest share of the template at which a swing may take it up (the toe-off knee flexion decides; "
            "modelling choice)")
    heel_rise_share_of_cycle: float = param(
        0.31, gt=0.0, lt=1.0,
        doc="heel rise (terminal stance + pre-swing) as share of the cycle (Perry & Burnfield 2010: 31 -> 62 "
            "%)")
    lead_heel_rise_share_of_cycle: float = param(
        0.12, gt=0.0, lt=1.0,
        doc="heel rise of the lead leg before its crossing swing, share of the cycle: that leg starts from "
            "standing (gait initiation), so its pre-swing is the heel rise alone; calibrated on the Xu 2025 "
            "crossings (AB01-AB06: knee 18 deg at the hip minimum, toe-off at 0.16 of the swing, thigh rising "
            "from its minimum at once); 0.31 (heel_rise_share_of_cycle) left the thigh flat while the knee "
            "flexed to 45 deg")
    lead_stance_rise_counted_share: float = param(
        0.89, ge=0.0, le=1.0,
        doc="the lead thigh rises from its minimum already in its heel rise (by 20-25 deg, the real swings 9-10 "
            "deg to toe-off); this share of that rise is counted against the template's thigh gain when the "
            "swing takes the template up (1: the gain from the minimum is the template's; 0: the template's "
            "remaining excursion unscaled). Modelling choice calibrated on the Xu 2025 AB01-AB06 lead rows: "
            "0.89 keeps both the offset-free thigh RMSE (<= 4 deg) and the thigh peak above the swing's start "
            "(+-4 deg) within target at 150 mm, where they pull in opposite directions")
    toe_off_foot_pitch_deg: float = param(
        -55.0, gt=-90.0, le=0.0,
        doc="foot pitch at toe-off (heel raised about the toe during pre-swing; negative = heel up)")
    # --- stance
    stance_knee_min_deg: float = param(
        10.0, ge=0.0, lt=30.0,
        doc="knee flexion of the straight stance leg: the Xu 2025 crossings' knee at heel strike (mean "
            "9.3-10.7 deg at 150-300 mm, AB01-AB06; see the generator docstring)")
    loading_knee_flexion_deg: float = param(
        15.0, ge=0.0, le=180.0,
        doc="loading-response knee flexion after each landing (Perry & Burnfield 2010: about 15-20 deg)")
    loading_share_of_cycle: float = param(
        0.35, gt=0.0, lt=1.0,
        doc="share of the gait cycle over which the loading-response knee flexion comes and goes")
    pelvis_smoothing_s: float = param(
        0.04, gt=0.0, le=600.0,
        doc="the pelvis path is smoothed over this window, s")
    support_transfer_share_of_swing: float = param(
        0.3, gt=0.0, lt=1.0,
        doc="the pelvis passes from the stance leg's height to the landing leg's over this last share of a "
            "swing (modelling choice: the body stays up while the foot crosses, then lowers onto the landing "
            "leg)")
    sim_dt_s: float = param(
        0.001, gt=0.0, le=600.0,
        doc="time step of the internal simulation grid (markers and IMU are sampled from it)")
    #: the crossing swing's clearance solve
    solve: SolveConfig = field(default_factory=SolveConfig)
    #: the trailing swing conditioned on the leading one
    coupling: CouplingConfig = field(default_factory=CouplingConfig)

    #: flat names a user may carry over (``synth.solve_enabled``, ``synth.coupling_lead_knee_on_lead_thigh``,
    #: ``synth.lead_knee_on_lead_thigh``) -> their nested place, refused with the new name (config_base.renamed)
    RENAMED_FIELDS: ClassVar[dict[str, str]] = {
        **{f"synth.{sec}_{f.name}": f"synth.{sec}.{f.name}"
           for sec, cls in (("solve", SolveConfig), ("coupling", CouplingConfig)) for f in fields(cls)},
        **{f"synth.{f.name}": f"synth.{sec}.{f.name}"
           for sec, cls in (("solve", SolveConfig), ("coupling", CouplingConfig)) for f in fields(cls)
           if f.name != "enabled"},
    }


    def __post_init__(self) -> None:
        s = "synth"
        validate(self, s)
        for lo, hi in (("obstacle_height_mm_min", "obstacle_height_mm_max"),
                       ("obstacle_length_mm_min", "obstacle_length_mm_max"),
                       ("obstacle_distance_mm_min", "obstacle_distance_mm_max"),
                       ("occlusion_min_frames", "occlusion_max_frames"),
                       ("imu_clock_offset_s_min", "imu_clock_offset_s_max"),
                       ("trail_clearance_mm_min", "trail_clearance_mm_max"),
                       ("lead_clearance_mm_min", "lead_clearance_mm_max"),
                       ("ankle_peak_share_min", "ankle_peak_share_max")):
            a, b = getattr(self, lo), getattr(self, hi)
            check(a <= b, s, lo, f"<= {hi} (= {b})", a)
        check(self.sim_dt_s <= 0.25 / max(self.mocap_rate_hz, self.imu_rate_hz), s, "sim_dt_s",
              "<= a quarter of the fastest sensor period", self.sim_dt_s)
        check(self.ik_start_share_of_swing < self.ik_end_share_of_swing, s, "ik_start_share_of_swing",
              f"< ik_end_share_of_swing (= {self.ik_end_share_of_swing})", self.ik_start_share_of_swing)
        for ref in ("speed_table_height_share", "clearance_table_height_share", "crossing_template_heights_mm"):
            xs = list(getattr(self, ref))
            check(all(b > a for a, b in pairwise(xs)), s, ref, "strictly increasing values", xs)
        for tab, ref in (("speed_table_mps", "speed_table_height_share"),
                         ("trail_clearance_table_mm", "clearance_table_height_share"),
                         ("lead_clearance_table_mm", "clearance_table_height_share")):
            xs, ys = list(getattr(self, ref)), list(getattr(self, tab))
            check(len(ys) == len(xs), s, tab, f"{len(xs)} positive values (one per {ref})", ys)
