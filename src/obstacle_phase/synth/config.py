"""Configuration of the synthetic obstacle-crossing generator. Owned by ``obstacle_phase.synth``.

Every number the generator uses is a field here, with its unit in the name; the sources of the published
values are listed in :mod:`obstacle_phase.synth.generator` (module docstring) next to what each is used for.
Fields marked "modelling choice" are not from a publication: they set the shape of the model and are
documented as such.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from itertools import pairwise

from obstacle_phase.config_base import check


@dataclass
class SynthConfig:
    trials_per_subject: int = 24
    # --- obstacle and approach (paper Table I / section II; METHOD section 1), drawn uniformly per trial
    obstacle_height_mm_min: float = 150.0
    obstacle_height_mm_max: float = 300.0
    obstacle_length_mm_min: float = 140.0
    obstacle_length_mm_max: float = 270.0
    obstacle_distance_mm_min: float = 100.0
    obstacle_distance_mm_max: float = 300.0
    # --- sensors
    mocap_rate_hz: float = 120.0
    imu_rate_hz: float = 100.0
    marker_noise_mm: float = 1.0
    #: occlusion gaps (NaN runs) per marker per trial: Poisson mean, and gap length range in frames
    occlusion_gaps_per_marker: float = 0.5
    occlusion_min_frames: int = 2
    occlusion_max_frames: int = 8
    #: IMU clock offset (imu_time - mocap_time) drawn uniformly per trial; >= 0 keeps IMU stamps >= 0
    imu_clock_offset_s_min: float = 0.2
    imu_clock_offset_s_max: float = 3.0
    #: Xsens MTw Awinda sensor specifications (user manual MW0502P; see generator docstring)
    acc_noise_density_ug_per_rthz: float = 200.0
    acc_bias_sd_mg: float = 0.1
    gyro_noise_density_degps_per_rthz: float = 0.01
    gyro_bias_sd_deg_per_h: float = 10.0
    #: gyro bias random walk (drift) in deg/s per sqrt(s); modelling choice, 0 disables
    gyro_drift_degps_per_rts: float = 0.002
    #: sensor-on-shank mounting misalignment, SD per axis (modelling choice)
    imu_mount_misalignment_sd_deg: float = 3.0
    # --- anthropometry (Winter 2009, Table 4.1: segment lengths as a share of body height)
    thigh_share_of_leg: float = 0.499
    foot_length_share_of_height: float = 0.152
    ankle_height_share_of_height: float = 0.039
    #: lateral malleolus position along the foot from the heel (modelling choice)
    ankle_from_heel_share_of_foot: float = 0.25
    inter_asis_share_of_height: float = 0.14
    hip_joint_half_width_mm: float = 85.0
    step_width_mm: float = 100.0
    epicondyle_lateral_mm: float = 50.0
    malleolus_lateral_mm: float = 35.0
    # --- timing (Froude / dynamic similarity; Sci Rep 2022 crossing speeds; Perry & Burnfield 2010)
    speed_table_height_share: list[float] = field(default_factory=lambda: [0.10, 0.20, 0.30])
    speed_table_mps: list[float] = field(default_factory=lambda: [0.80, 0.70, 0.64])
    #: leg length at which the tabled speeds are taken as measured, for the Froude scaling (modelling choice)
    speed_ref_leg_length_mm: float = 870.0
    speed_cv: float = 0.05
    #: gait initiation / termination steps are slower than the crossing (modelling choice)
    start_stop_speed_share: float = 0.7
    swing_share_of_cycle: float = 0.40
    double_support_share_of_cycle: float = 0.10
    stand_before_s: float = 1.0
    stand_after_s: float = 1.0
    stand_jitter_s: float = 0.1
    settle_s: float = 0.3
    #: the pelvis speeds up from standing and slows to standing over this time (modelling choice)
    gait_ramp_s: float = 0.8
    min_double_support_s: float = 0.05
    #: the trailing foot stays this share of its cycle on the ground after the lead landing (modelling
    #: choice; level walking: double_support_share_of_cycle)
    trail_double_support_share_of_cycle: float = 0.07
    #: the closing step lands when the pelvis still has this share of the step to go (modelling choice)
    close_land_before_stop_share: float = 0.1
    # --- placement of the feet
    #: lead stride (ankle travel of the sound leg over the obstacle) as share of leg length (Sci Rep 2022:
    #: 135-140 %); the first step from standing takes up the rest, at least the minimum (modelling choice)
    lead_stride_share_of_leg: float = 1.375
    approach_step_min_share_of_leg: float = 0.2
    #: lead heel lands this far past the obstacle (J Sports Sci Med 2014;13:724)
    lead_heel_past_obstacle_mm: float = 280.0
    lead_heel_past_obstacle_sd_mm: float = 30.0
    lead_heel_past_obstacle_min_mm: float = 150.0
    #: largest drop of the pelvis below standing at the lead landing (see the generator docstring)
    pelvis_max_drop_mm: float = 50.0
    #: trailing ankle travel over the obstacle as share of leg length (Sci Rep 2022: lead stride 135-140 %)
    trail_stride_share_of_leg: float = 1.375
    trail_min_step_past_lead_mm: float = 300.0
    # --- toe clearance targets (Sci Rep 2022 at obstacles of 10/20/30 % of leg length)
    clearance_table_height_share: list[float] = field(default_factory=lambda: [0.10, 0.20, 0.30])
    trail_clearance_table_mm: list[float] = field(default_factory=lambda: [129.0, 134.0, 149.0])
    lead_clearance_table_mm: list[float] = field(default_factory=lambda: [148.0, 169.0, 184.0])
    #: the tables are older adults'; young adults clear somewhat less (BIOMECH.md; share: modelling choice)
    young_adult_clearance_share: float = 0.85
    clearance_sd_mm: float = 8.0
    trail_clearance_mm_min: float = 100.0
    trail_clearance_mm_max: float = 150.0
    lead_clearance_mm_min: float = 100.0
    lead_clearance_mm_max: float = 200.0
    #: trailing clearance change per mm of extra foot-obstacle distance (sign: Chou & Draganich 1998;
    #: magnitude: modelling choice)
    trail_clearance_per_distance_mm_per_mm: float = 0.1
    #: level-walking minimum toe clearance (Moosabhoy & Gard 2006), the target of the non-crossing steps
    level_min_toe_clearance_mm: float = 19.0
    # --- swing (see the generator docstring, "Swing"): the malleolus follows a planned path, the ankle
    # joint its swing profile, hip and knee are the inverse kinematics
    #: timing keyframes as shares of the swing: the knee-flexion peak of level walking (Perry & Burnfield
    #: 2010) and of the crossing swings (modelling choice), which starts the ankle's held swing value in level
    #: steps and sets the malleolus height peak of level steps; the thigh-flexion peak, where the ankle's held
    #: value ends
    level_knee_peak_share: float = 0.33
    level_thigh_peak_share: float = 0.65
    trail_knee_peak_share: float = 0.42
    trail_thigh_peak_share: float = 0.65
    lead_knee_peak_share: float = 0.45
    lead_thigh_peak_share: float = 0.65
    #: keyframe jitter, trial to trial (modelling choice)
    keyframe_share_sd: float = 0.02
    #: ankle dorsiflexion (+) held in swing: level steps neutral from mid-swing on (Perry & Burnfield 2010);
    #: crossing swings dorsiflex to about 10-20 deg (Perry & Burnfield 2010 level peak ~10 deg; crossing
    #: studies report more; mid-band value, see the generator docstring), reached by dorsiflexed_by_share
    swing_ankle_deg: float = 0.0
    crossing_ankle_deg: float = 15.0
    dorsiflexed_by_share: float = 0.3
    #: the malleolus height of a crossing swing peaks when the foot's middle is over this share of the
    #: obstacle's length, kept within [ankle_peak_share_min, ankle_peak_share_max] of the swing; the solved
    #: peak is searched up to ankle_peak_above_max_mm above the obstacle (modelling choices)
    ankle_peak_over_obstacle_share: float = 0.5
    ankle_peak_share_min: float = 0.2
    ankle_peak_share_max: float = 0.7
    ankle_peak_above_max_mm: float = 500.0
    #: a crossing foot has made this share of its forward travel by mid-swing (hip-led, ahead of the body
    #: when it passes the obstacle; modelling choice)
    crossing_travel_share_at_mid_swing: float = 0.6
    #: hip and knee are the path's inverse kinematics between these shares of the swing, C2 joint-space
    #: quintics from the toe-off stance state and to the landing stance state outside (modelling choice)
    ik_start_share_of_swing: float = 0.15
    ik_end_share_of_swing: float = 0.8
    #: the trailing crossing swing follows real joint curves: thigh and knee over the swing (toe-off to
    #: landing) are the mean Xu 2025 crossing curves (Huang et al. 2025, arXiv 2504.19149; subjects AB01-AB06,
    #: both limbs pooled, hip minimum to knee minimum, resampled to shares of the swing) at the knots
    #: crossing_template_knots (11, step 0.1), per obstacle height crossing_template_heights_mm (linear in
    #: between); thigh as flexion gained since the swing's start (Xu's hip angle is relative to the pelvis)
    crossing_template_heights_mm: list[float] = field(default_factory=lambda: [150.0, 225.0, 300.0])
    crossing_knee_deg_h150: list[float] = field(default_factory=lambda: [
        18.8, 32.3, 55.4, 80.9, 98.7, 105.8, 100.9, 84.2, 57.8, 27.5, 9.3])
    crossing_knee_deg_h225: list[float] = field(default_factory=lambda: [
        18.5, 32.3, 57.5, 86.7, 108.6, 118.1, 112.8, 93.8, 64.9, 31.9, 10.5])
    crossing_knee_deg_h300: list[float] = field(default_factory=lambda: [
        17.8, 32.1, 59.4, 91.8, 117.0, 127.1, 119.0, 96.8, 66.2, 32.0, 10.7])
    crossing_thigh_gain_deg_h150: list[float] = field(default_factory=lambda: [
        0.0, 3.1, 13.6, 27.6, 40.3, 51.0, 58.2, 59.6, 54.7, 44.7, 34.9])
    crossing_thigh_gain_deg_h225: list[float] = field(default_factory=lambda: [
        0.0, 3.7, 15.7, 31.8, 46.3, 58.3, 65.8, 66.2, 59.3, 47.2, 35.0])
    crossing_thigh_gain_deg_h300: list[float] = field(default_factory=lambda: [
        0.0, 4.1, 17.7, 35.3, 51.7, 65.3, 72.8, 71.4, 61.8, 47.5, 34.2])
    #: trial-to-trial variation of the trailing swing (calibrated on the same subjects' between-trial SD
    #: envelopes, see the generator docstring): relative SD of the knee's and the thigh's excursion from the
    #: template's end-to-end blend, and SD of a timing shift (share of the swing, peaks move by it)
    crossing_knee_gain_sd: float = 0.07
    crossing_thigh_gain_sd: float = 0.13
    #: the trailing swing's gains also grow with the foot-obstacle distance (sign: Chou & Draganich 1998;
    #: magnitude: modelling choice, per mm from the middle of the configured distance range); with the
    #: residual SDs above the trailing gains' total spread is about 0.10 (knee) and 0.15 (thigh)
    trail_gain_per_distance_per_mm: float = 0.0012
    crossing_timing_sd_share: float = 0.025
    #: the template joins the stance states at toe-off and landing by C2 quintics over this share of the
    #: swing at each end (modelling choice)
    crossing_blend_share_of_swing: float = 0.05
    #: the stance states at toe-off and landing differ from the template's ends: each difference fades out
    #: over this share of the swing from its end (modelling choice)
    crossing_end_share_of_swing: float = 0.2
    #: latest share of the template at which a swing may take it up (the toe-off knee flexion decides;
    #: modelling choice)
    crossing_toe_off_share_max: float = 0.3
    #: heel rise (terminal stance + pre-swing) as share of the cycle (Perry & Burnfield 2010: 31 -> 62 %)
    heel_rise_share_of_cycle: float = 0.31
    #: foot pitch at toe-off (heel raised about the toe during pre-swing; negative = heel up)
    toe_off_foot_pitch_deg: float = -55.0
    # --- stance
    #: knee flexion of the straight stance leg: the Xu 2025 crossings' knee at heel strike (mean 9.3-10.7 deg
    #: at 150-300 mm, AB01-AB06; see the generator docstring)
    stance_knee_min_deg: float = 10.0
    #: loading-response knee flexion after each landing (Perry & Burnfield 2010: about 15-20 deg)
    loading_knee_flexion_deg: float = 15.0
    loading_share_of_cycle: float = 0.35
    pelvis_smoothing_s: float = 0.04
    #: the pelvis passes from the stance leg's height to the landing leg's over this last share of a swing
    #: (modelling choice: the body stays up while the foot crosses, then lowers onto the landing leg)
    support_transfer_share_of_swing: float = 0.3
    #: time step of the internal simulation grid (markers and IMU are sampled from it)
    sim_dt_s: float = 0.001

    def __post_init__(self) -> None:
        s = "synth"

        def pos(name: str) -> None:
            v = getattr(self, name)
            check(v > 0, s, name, "> 0", v)

        def nonneg(name: str) -> None:
            v = getattr(self, name)
            check(v >= 0, s, name, ">= 0", v)

        def share(name: str) -> None:
            v = getattr(self, name)
            check(0 < v < 1, s, name, "in (0, 1)", v)

        def span(lo: str, hi: str, minimum: float = 0.0) -> None:
            a, b = getattr(self, lo), getattr(self, hi)
            check(minimum <= a <= b, s, lo, f"{minimum} <= {lo} <= {hi} (= {b})", a)

        check(self.trials_per_subject >= 1, s, "trials_per_subject", "int >= 1", self.trials_per_subject)
        check(self.obstacle_height_mm_min > 0, s, "obstacle_height_mm_min", "> 0", self.obstacle_height_mm_min)
        span("obstacle_height_mm_min", "obstacle_height_mm_max")
        check(self.obstacle_length_mm_min > 0, s, "obstacle_length_mm_min", "> 0", self.obstacle_length_mm_min)
        span("obstacle_length_mm_min", "obstacle_length_mm_max")
        span("obstacle_distance_mm_min", "obstacle_distance_mm_max")
        for name in ("mocap_rate_hz", "imu_rate_hz", "speed_ref_leg_length_mm", "sim_dt_s", "speed_cv",
                     "start_stop_speed_share", "stand_before_s", "stand_after_s", "settle_s", "gait_ramp_s", "min_double_support_s",
                     "lead_stride_share_of_leg", "approach_step_min_share_of_leg", "trail_stride_share_of_leg", "pelvis_smoothing_s",
                     "inter_asis_share_of_height", "foot_length_share_of_height",
                     "ankle_height_share_of_height", "hip_joint_half_width_mm", "ankle_peak_above_max_mm",
                     "pelvis_max_drop_mm"):
            pos(name)
        for name in ("marker_noise_mm", "occlusion_gaps_per_marker", "acc_noise_density_ug_per_rthz",
                     "acc_bias_sd_mg", "gyro_noise_density_degps_per_rthz", "gyro_bias_sd_deg_per_h",
                     "gyro_drift_degps_per_rts", "imu_mount_misalignment_sd_deg", "stand_jitter_s",
                     "lead_heel_past_obstacle_mm", "lead_heel_past_obstacle_sd_mm", "clearance_sd_mm",
                     "trail_min_step_past_lead_mm", "step_width_mm", "epicondyle_lateral_mm",
                     "malleolus_lateral_mm", "level_min_toe_clearance_mm", "keyframe_share_sd",
                     "loading_knee_flexion_deg", "stance_knee_min_deg", "crossing_knee_gain_sd",
                     "crossing_thigh_gain_sd", "crossing_timing_sd_share",
                     "trail_gain_per_distance_per_mm"):
            nonneg(name)
        check(0 <= self.crossing_toe_off_share_max <= 0.5, s, "crossing_toe_off_share_max", "in [0, 0.5]",
              self.crossing_toe_off_share_max)
        check(0 < self.crossing_end_share_of_swing <= 0.5, s, "crossing_end_share_of_swing", "in (0, 0.5]",
              self.crossing_end_share_of_swing)
        check(0 < self.crossing_blend_share_of_swing < 0.5, s, "crossing_blend_share_of_swing", "in (0, 0.5)",
              self.crossing_blend_share_of_swing)
        hs = list(self.crossing_template_heights_mm)
        check(len(hs) == 3 and all(b > a for a, b in pairwise(hs)), s, "crossing_template_heights_mm",
              "3 strictly increasing heights (one per crossing_*_h150/h225/h300 field)", hs)
        for joint in ("knee_deg", "thigh_gain_deg"):
            for tag in ("h150", "h225", "h300"):
                name = f"crossing_{joint}_{tag}"
                v = list(getattr(self, name))
                check(len(v) == 11, s, name, "11 values (shares 0, 0.1, ..., 1 of the swing)", v)
        for name in ("thigh_share_of_leg", "ankle_from_heel_share_of_foot", "swing_share_of_cycle",
                     "double_support_share_of_cycle", "loading_share_of_cycle", "heel_rise_share_of_cycle", "level_knee_peak_share",
                     "level_thigh_peak_share", "trail_knee_peak_share", "trail_thigh_peak_share",
                     "lead_knee_peak_share", "lead_thigh_peak_share", "close_land_before_stop_share",
                     "ankle_peak_share_min", "ankle_peak_share_max",
                     "support_transfer_share_of_swing", "young_adult_clearance_share",
                     "crossing_travel_share_at_mid_swing", "ik_end_share_of_swing", "ik_start_share_of_swing",
                     "trail_double_support_share_of_cycle",
                     "ankle_peak_over_obstacle_share", "dorsiflexed_by_share"):
            share(name)
        check(self.occlusion_min_frames >= 1, s, "occlusion_min_frames", "int >= 1", self.occlusion_min_frames)
        span("occlusion_min_frames", "occlusion_max_frames", 1)
        span("imu_clock_offset_s_min", "imu_clock_offset_s_max", 0.0)
        span("trail_clearance_mm_min", "trail_clearance_mm_max")
        span("lead_clearance_mm_min", "lead_clearance_mm_max")
        check(self.sim_dt_s <= 0.25 / max(self.mocap_rate_hz, self.imu_rate_hz), s, "sim_dt_s",
              "<= a quarter of the fastest sensor period", self.sim_dt_s)
        check(-90.0 < self.toe_off_foot_pitch_deg <= 0.0, s, "toe_off_foot_pitch_deg", "in (-90, 0]",
              self.toe_off_foot_pitch_deg)
        check(-30.0 <= self.swing_ankle_deg <= 30.0, s, "swing_ankle_deg", "in [-30, 30]", self.swing_ankle_deg)
        check(-30.0 <= self.crossing_ankle_deg <= 30.0, s, "crossing_ankle_deg", "in [-30, 30]",
              self.crossing_ankle_deg)
        span("ankle_peak_share_min", "ankle_peak_share_max")
        check(self.ik_start_share_of_swing < self.ik_end_share_of_swing, s, "ik_start_share_of_swing",
              f"< ik_end_share_of_swing (= {self.ik_end_share_of_swing})", self.ik_start_share_of_swing)
        check(self.lead_heel_past_obstacle_min_mm >= 0, s, "lead_heel_past_obstacle_min_mm", ">= 0",
              self.lead_heel_past_obstacle_min_mm)
        check(self.stance_knee_min_deg < 30, s, "stance_knee_min_deg", "< 30", self.stance_knee_min_deg)
        for tab, ref in (("speed_table_mps", "speed_table_height_share"),
                         ("trail_clearance_table_mm", "clearance_table_height_share"),
                         ("lead_clearance_table_mm", "clearance_table_height_share")):
            xs, ys = list(getattr(self, ref)), list(getattr(self, tab))
            check(len(xs) >= 2 and all(b > a for a, b in pairwise(xs)), s, ref,
                  "at least 2 strictly increasing values", xs)
            check(len(ys) == len(xs) and all(y > 0 for y in ys), s, tab,
                  f"{len(xs)} positive values (one per {ref})", ys)
