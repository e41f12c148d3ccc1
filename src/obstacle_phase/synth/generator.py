"""Synthetic obstacle crossing: a sagittal kinematic model of pelvis and both legs.

The paper's recordings are not public, so the default data are written by this model. It is built from
published values (BIOMECH.md), never tuned to make the later stages look good. One trial: standing ~1 s
(the IMU's zero-velocity updates need it), one step of the trailing LEFT leg from standing to its place in
front of the obstacle, the sound RIGHT leg crossing first and landing, the trailing LEFT leg swinging over,
a closing step of the right leg beside it, standing ~1 s (METHOD section 1).

Model
-----
- Segments: proximal point = anterior iliac crest marker, thigh = crest -> lateral epicondyle, shank =
  epicondyle -> lateral malleolus, so the model's joint angles *are* METHOD section 2's marker angles (the
  x-z projection: sagittal plane = walking direction and vertical). The crest-to-malleolus length is the
  hand-measured leg length (the clinical ASIS-malleolus measure); it is split into thigh and shank in Winter's
  ratio. The pelvis is one moving point shared by both legs; its only orientation is a posterior tilt over
  each crossing swing (below); rotation and obliquity are left out.
  Each foot is a rigid segment (heel, lateral malleolus, toe tip; Winter's foot length and ankle height)
  hinged at the malleolus by a sagittal ankle angle (the foot's pitch = shank angle + ankle angle).
- Stance: a foot stands flat, or in its heel rise (terminal stance + pre-swing, the last 31 % of the cycle
  before toe-off) rotates about its toe tip to ``toe_off_foot_pitch_deg``; the stance leg's angles follow by
  inverse kinematics from the pelvis to the ankle.
- Pelvis: it moves forward at the crossing speed (smooth start and stop ramps, ``gait_ramp_s``), except that
  it lags that path by ``lead_pelvis_lag_mm`` at the lead toe-off (a C2 smoothstep of the distance walked from
  the start, caught up by the lead landing: a slower first step of the gait initiation, a faster lead swing;
  placements, swing times and the landing state unchanged), so that the lead leg leaves with the pelvis less
  far ahead of it: the lead thigh's minimum is then the real crossings' hip minimum (below). The first step
  then lands with the pelvis further behind it: over its swing's last ``support_transfer_share_of_swing`` the
  pelvis is kept where that leg, knee at ``stance_knee_min_deg``, reaches the landing place. Its height
  rides on one support leg at a time, whose knee follows its stance prescription (``stance_knee_min_deg``
  plus a loading-response bump after its landing); over the last ``support_transfer_share_of_swing`` of each
  swing it passes smoothly (C2) to the height the landing leg holds it at when the foot lands (never below
  it before the landing), so the body stays up while the foot crosses. A stance leg that the blend would
  overstretch lowers the pelvis by the smoothed excess. Its vertical excursion is kept to a few centimetres
  (``pelvis_max_drop_mm`` at the lead landing): the pelvis lands the lead foot where both legs reach from the
  highest pelvis (the trailing foot, in its heel rise, reaches further back than a flat foot), not half-way,
  and a crossing step longer than that allows is shortened at the landing (below).
- Placement: the lead stride is the published share of leg length; the first step of the trailing foot
  from standing takes up what obstacle length, approach distance and lead landing distance leave of it; the
  lead heel lands the published distance past the obstacle unless both legs could not then reach from the
  capped pelvis height, in which case it lands closer (not below ``lead_heel_past_obstacle_min_mm``). The
  trailing foot leaves ``trail_double_support_share_of_cycle`` after the lead landing and lands a trailing
  stride later (at least ``trail_min_step_past_lead_mm`` past the lead foot); the sound foot closes beside it.
- Crossing swings (trailing, the one the method estimates, and lead): thigh and knee follow real crossing
  curves in joint space (``crossing_*_deg_h150/h225/h300``: the mean Xu 2025 curves, below), from the toe-off
  stance state to the landing stance state, each end's difference from the template fading out over
  ``crossing_end_share_of_swing`` and C2 quintics joining the stance states over
  ``crossing_blend_share_of_swing``; per trial the knee's and the thigh's excursions are scaled by drawn gains
  (``crossing_*_gain_sd``, plus, trailing only, ``trail_gain_per_distance_per_mm`` times the foot-obstacle
  distance) and the time is warped by a drawn shift (``crossing_timing_shift_mean_share`` +-
  ``crossing_timing_sd_share``). The lead leg starts from standing (gait initiation): its pre-swing is a
  heel rise of ``lead_heel_rise_share_of_cycle`` (0.12 of the cycle, not 0.31: with the longer one its thigh
  stayed flat while its knee flexed to 45 deg, the real swings' knee is at 18 deg at the hip minimum and the
  thigh rises at once); it reaches toe-off with its thigh already rising and its knee at 50-55 deg, takes the
  template up where the template's knee has that flexion, and gains the template's thigh flexion from its
  stance minimum (``lead_stance_rise_counted_share`` of the stance rise counted); its gains have their own
  SDs (``lead_*_gain_sd``, no distance term). The templates are hip angles (relative to the pelvis): over
  each crossing swing the pelvis tilts posteriorly by a C2 bump peaking mid-swing (``lead_pelvic_tilt_deg``
  6.8, ``trail_pelvic_tilt_deg`` 4.1: the Kiel crossing's excursions), so the thigh against the vertical (what
  the markers and IMUs see) is the template's hip angle plus the tilt, and the realism table compares the
  hip angle (thigh less tilt) with Xu's. The foot follows by forward kinematics: both toe clearances are
  measured, not imposed (see Known limits).
- Level swings (approach and closing steps): the malleolus follows a planned path: forward, a C2 quintic
  from the toe-off state; up, C2 quintics through one height peak at the knee-peak share. The ankle
  joint follows its sagittal profile: push-off plantarflexion at toe-off (the stance state), dorsiflexion to
  ``crossing_ankle_deg`` (level: ``swing_ankle_deg``, neutral) by ``dorsiflexed_by_share`` of the swing, held
  to the thigh-flexion-peak share, then to the flat landing (the crossing swings' ankle too). Where that profile would put the toe below the floor
  (late in a swing the shank is still behind the knee while the ankle heads for the flat landing: before this
  bound the toe went through the floor in every closing step, median -27 mm, and in 18 lead / 23 trailing
  swings of the 48 default trials, down to -55 mm), the ankle dorsiflexes by the smoothed upper envelope of
  the missing pitch, no further than keeps the heel above it (``swing_sole_smoothing_s``,
  ``swing_sole_taper_share``; up to 24 deg of dorsiflexion in a lead swing). Only the foot's points see it:
  markers, IMU (on the shank) and truth angles are bit-identical with and without it. A crossing swing's
  joint-space blend to the landing state could pass the shank through the vertical while the pelvis is a
  little lower than at the landing (the lead malleolus 3-5 mm below its standing height 54-69 ms before the
  landing in 3 of the 48 default trials, the IMU's stance detection then ending the network's ankle window
  55-68 ms early): there the thigh flexes by what keeps the malleolus at its standing height
  (``_malleolus_above_floor``, the same envelope). Hip (thigh) and
  knee are the inverse kinematics of the path from the pelvis over the middle of the swing, with C2
  joint-space quintics from the toe-off stance state and to the landing stance state at its ends
  (``ik_start/end_share_of_swing``), so every joint curve is continuous with stance and the foot lands
  exactly where placed, flat. The one unknown, the malleolus peak height, is solved by bisection so that the
  toe tip clears the ground by the level-walking minimum toe clearance over mid-swing. (The crossing-path
  fields, ``crossing_travel_share_at_mid_swing``, ``ankle_peak_*``, ``lead_clearance_*``, are kept for it and
  for the drawn lead clearance target recorded in ``params``.)
- Timing: swing time = swing share of the gait cycle x ankle travel / walking speed (the trailing swing's
  times a drawn factor 1 +- ``trail_swing_duration_cv``; trailing swing 0.69 s against the Kiel crossing's
  0.645 s, lead 0.89 s against the Awinda crossing swings' 0.88 s and Kiel's 0.83 s); the walking speed
  falls with obstacle height as tabled (Sci Rep 2022), scaled between subjects by dynamic similarity
  (Froude: speed ~ sqrt(g * leg length); Hof 1996), with trial-to-trial variability ``speed_cv``. Higher and
  longer obstacles give longer swings; a closer trailing foot a shorter trailing swing (shorter travel).

Published values and what each is used for
------------------------------------------
- Paper Table I / METHOD section 1: subjects (height, leg length), obstacle height 150-300 mm, length
  140-270 mm, foot-obstacle distance 100-300 mm (uniform draws), sound right leg leads.
- Sci Rep 2022, doi 10.1038/s41598-022-06631-8: crossing speed 0.80/0.70/0.64 m/s at obstacles of
  10/20/30 % of leg length (``speed_table_*``: walking speed -> swing and double-support durations);
  trailing toe clearance 129/134/149 mm and lead toe clearance 148/169/184 mm (``*_clearance_table_mm``:
  the drawn clearance targets recorded in ``params`` (no longer solved for: both crossing swings follow real joint curves), times ``young_adult_clearance_share`` because these are older
  adults and young adults clear somewhat less, clipped to the issue's 10-15 cm band for the trailing toe);
  lead stride 135-140 % of leg length (``lead_stride_share_of_leg``, and the trailing limb's ankle travel
  ``trail_stride_share_of_leg``).
- J Sports Sci Med 2014;13:724: lead heel lands about 28 cm past the obstacle (``lead_heel_past_obstacle_mm``);
  minimum malleolus-to-obstacle distance lead 16-17 cm, trailing 8-11 cm (not imposed: measured on the
  model, ``params["lead/trail_malleolus_obstacle_mm"]``, and checked by the tests as bands).
- Orendurff et al. 2004, J Rehabil Res Dev 41:829 ("The effect of walking speed on center of mass
  displacement"): the body's vertical excursion in level walking is a few centimetres, with its minima at
  the foot contacts; Zijlstra & Hof 1997, Gait Posture 5:249: the pelvis' vertical amplitude grows with
  stride length, as an inverted pendulum predicts (so the long crossing step may lower it more than a level
  step, but not by the 12-22 cm a rigid two-segment leg would need): ``pelvis_max_drop_mm`` = 50 mm.
  (Titles and the length dependence were found with the project's search tool; the centimetre figures
  are quoted from memory.)
- Chou & Draganich 1998, J Biomech 31:685: a trailing foot closer to the obstacle lowers trailing flexion,
  toe clearance and swing time, roughly linearly (sign of ``trail_gain_per_distance_per_mm`` and of
  ``trail_clearance_per_distance_mm_per_mm``, which sets the drawn trailing clearance target recorded in
  ``params``, no longer solved for; the swing time follows from the shorter ankle travel). Chen et al. 1991 (J Gerontol 46:M196): clearance rises
  non-linearly with height (the tabled values are interpolated piecewise-linearly, not fitted by a line).
- Xu 2025 CROSS_OBSTACLE_DATASET (Huang et al. 2025, arXiv 2504.19149; github.com/Hanyang-Xu/
  CROSS_OBSTACLE_DATASET, the commit pinned in obstacle_phase.datasets.registry), calibration subjects AB01-AB06 only (AB07, AB08 held out of every
  choice), both limbs pooled (the data do not say which led), swing = hip minimum to knee minimum:
  ``crossing_knee_deg_h*`` are the mean knee curves at shares 0, 0.1, ..., 1 of the swing (peaks 105.8 /
  118.1 / 127.1 deg at 150 / 225 / 300 mm, at 0.50 of the swing), ``crossing_thigh_gain_deg_h*`` the mean
  hip flexion gained since the swing's start (peaks 59.6 / 66.2 / 72.8 deg at 0.65-0.70); the gain SDs
  (knee 0.07 + distance, thigh 0.13 + distance) and the timing SD (0.025 of the swing, the real knee-peak
  timing SD 0.023-0.034; mean shift ``crossing_timing_shift_mean_share`` -0.015: the real per-trial median
  peaks, knee 0.51-0.52, thigh 0.65-0.68 of the swing, come later than the mean curves') give between-trial SD envelopes 0.8-1.0 x the real ones (knee 7.3 / 7.8 / 8.4 deg,
  thigh minus its trial mean 3.0 / 4.1 / 5.1 deg; the lead swing, without the distance term: knee 0.12,
  thigh 0.16, SD ratios 0.80-0.92 / 0.87-1.25, the lead rows of the same table); ``stance_knee_min_deg`` = 10: the real knee flexion at
  heel strike (mean 9.3 / 10.5 / 10.7 deg); ``lead_pelvis_lag_mm`` = 80: the real hip minimum of the crossing
  swings, mean -12.0 / -11.0 / -10.1 deg (the model's lead thigh minimum, the tilt 0 there: median -10.8, was
  -20.2; the real hip at heel strike, 22.9 / 24.0 / 24.1 deg, against the model's lead thigh at its landing,
  24.6, says the two zeros agree). Measured against them: ``obstacle_phase.synth.validation``
  (``results/tables/realism.csv``). Huang et al. also report that the swing lengthens with height.
- Awinda laps (awinda-obstacle-laps, github.com/ehsansharafianm/imu-obstacle-crossing-analysis at its pinned commit,
  ``Data/Awinda IMUs/Test 4``: one subject, 11 crossing swings found by
  ``obstacle_phase.sim.real.detect_awinda_crossings``; nothing held out): one leg steps high per obstacle
  there, the other leg's next swing is a level one (thigh peak 34 deg, knee 63 deg, 0.61 s, as the level
  swings: ``obstacle_phase.synth.validation.awinda_swings``), so the laps hold no trailing crossing swing; the 11
  crossing swings (thigh minimum to knee minimum, both legs) last 0.882 s, SD 0.111 (CV 12.6 %): the model's
  lead swing matches the mean (0.886 s) but varies less (CV 7.1 %: a lead duration factor of CV 0.06-0.10
  broke the lead shape rows, docs/notes/realism.md). ``trail_swing_duration_cv`` (0.09) was calibrated on the
  right leg's 6 of them (CV 15.7 %), then taken for trailing swings; no real trailing population with a
  between-trial spread exists here (Kiel: one crossing), and the model's trailing CV (14.7 %) is 1.17 x the
  crossing swings' 12.6 %.
- Kiel recording (kiel2021-obstacle-bids, sub-pp003 obstacleHigh, the one two-limb crossing with absolute
  timing: ``obstacle_phase.synth.validation.kiel_swings``): trailing swing 0.645 s (model 0.692 +- 0.102), lead
  0.831 s (0.886 +- 0.063), ratio 0.78 (0.78); feet airborne 0.585 / 0.665 s (0.698 / 0.714); lead heel
  strike to trailing toe-off 0.195 s (model 0.130 +- 0.022: shorter); the pelvis does not slow while the
  trailing leg crosses (its speed 1.04 x that in the lead swing; model 0.975 x, its trial stops one step
  later). The model's timing is unchanged by them: its trailing swing is a plausible draw of this subject's
  (0.46 SD); the 0.90 s the Awinda "trailing" swings gave was a lead-type swing's. Measured: the ``swing``
  rows of ``results/tables/realism.csv``.
- The same Kiel crossing, feet and pelvis (one subject, one crossing, right leg leading;
  ``obstacle_phase.synth.validation.kiel_measures``, the ``toe`` / ``malleolus`` / ``pelvis`` / ``knee`` rows of ``results/tables/realism.csv``): posterior pelvic tilt at mid-swing (ASIS-PSIS line; the
  segment ends' mean less the swing's minimum) 6.8 deg lead, 4.1 deg trailing (``*_pelvic_tilt_deg``); knee
  flexion in the loading response after the lead landing 8.1 deg (``lead_loading_knee_flexion_deg``; the
  trailing limb's 18.1, the level ``loading_knee_flexion_deg`` 15 kept). Measured there and not met by the
  model (docs/notes/realism.md): each toe passes the obstacle with the pelvis over the other foot's malleolus.
- Moosabhoy & Gard 2006: level-walking minimum toe clearance 1.9 cm (``level_min_toe_clearance_mm``, the
  approach and closing steps).
- Perry & Burnfield 2010 (Gait Analysis, 2nd ed.): swing 40 % and each double support 10 % of the cycle
  (``swing_share_of_cycle``, ``double_support_share_of_cycle``), loading-response knee flexion about 15 deg
  over roughly the first third of the cycle (``loading_knee_flexion_deg``, ``loading_share_of_cycle``), the
  heel rise from 31 % of the cycle to toe-off (``heel_rise_share_of_cycle``), the timing of the swing knee
  peak (``level_knee_peak_share``), and the swing ankle: about 20 deg plantarflexion at toe-off (the stance
  state the swing starts from), neutral from mid-swing on in level walking (``swing_ankle_deg`` = 0).
  Obstacle crossing swings dorsiflex further, about 10-20 deg (the figure given in the task brief from the
  crossing literature; not checked against a source here): ``crossing_ankle_deg`` = 15, mid-band.
- Winter 2009 (Biomechanics and Motor Control of Human Movement, 4th ed., Table 4.1): thigh 0.245 H and
  shank 0.246 H (``thigh_share_of_leg`` = 0.245 / 0.491), foot length 0.152 H, ankle height 0.039 H.
- Hof 1996, Gait Posture 4:222 (and Alexander & Jayes 1983): dynamic similarity, speed scales with
  sqrt(g * leg length) between subjects (``speed_ref_leg_length_mm``).
- Sensors: Raptor-12 mocap about 1 mm marker noise with short occlusions (``marker_noise_mm``,
  ``occlusion_*``; gaps shorter than the 12-frame gap-fill limit by default). Xsens MTw Awinda: the MTw
  Awinda user manual (Xsens, document MW0502P; its SDI section, found with the project's search tool)
  states that the MTw computes velocity and orientation increments by strapdown integration (SDI) at a high
  internal rate and sends them, so each free-acceleration sample is the mean acceleration over its period.
  The four error figures (accelerometer noise density 200 ug/sqrt(Hz), accelerometer bias 0.1 mg,
  gyroscope noise density 0.01 deg/s/sqrt(Hz), gyroscope in-run bias stability 10 deg/h) are still TO
  VERIFY against that manual's sensor-specification table: the search tool found the manual but not that
  table. For scale, Movella's MTi-300 datasheet (2023) gives 10 deg/h and 0.01 deg/s/sqrt(Hz) for its
  gyroscope and 60 ug/sqrt(Hz) and 15 ug (in-run) for its accelerometer, and the MTi-1 (as tabled in a 2023
  paper, reference-global tar-2023-0022) 10 deg/h, 0.007 deg/s/sqrt(Hz), 120 ug/sqrt(Hz), 0.03 mg: the
  MTw figures used are of that order, the accelerometer ones on the noisy side. White noise per sample =
  density x sqrt(rate / 2) (the Nyquist bandwidth).

Not from publications (modelling choices, named so in the config): the template's end fades and joins,
the distance share of the trailing gains, the minimum first step, the slower
initiation/termination steps, the keyframe timing shares of the crossing swings and their jitter, the
malleolus path's shape (peak timing, forward-travel share at mid-swing), the inverse-kinematics span of the
swing, the foot pitch at toe-off, the young-adult clearance share, the support-transfer share, the trailing
double support after the lead landing, the lead landing floor, the mounting misalignment and the gyro
random-walk drift, the trailing clearance-per-distance magnitude.

Known limits of the drawn curves, the clearance solve off (``synth.solve.enabled=false``; the solve is on by
default and keeps toe, heel and malleolus of every default trial outside the obstacle: docs/synth.md), measured
over the default 48 trials with ``obstacle_phase.synth.validation.synthetic_crossing_measures``; see the tests,
the realism table and docs/notes/realism.md, "Toe clearance". Both crossing swings follow real joint
curves, but the sagittal model (no hip abduction, circumduction or pelvic obliquity; the pelvis's path set by
the placement and speed) does not carry the feet over the obstacle with them. The trailing toe passes below
the obstacle's top while over it in 38 of the 48 trials (median -74 mm, minimum -244 mm; 36 before the Kiel
tilt and loading response, which raise the pelvis over the lead leg but turn the trailing leg forward while
its toe is behind the hip): it passes the near edge at 0.23 of the swing (Kiel 0.35), having left the ground
at the segment's start (the real foot leaves at ~0.16). Nothing downstream reads the trailing foot, but it is
not a physical crossing. The lead toe passes below in 23 (34 before the pelvis lag at the lead toe-off, 43
before the tilt; median -14 / -33 / +40 mm at 150-200 / 200-250 / 250-300 mm, was -103 / -113 / -38) and its
malleolus (the network's input, the IMU on that ankle) enters the obstacle's side-view rectangle in 19 (was
33): in all but one of them the toe is lowest at the obstacle's far edge, descending after its highest point
short of the near edge (the default obstacles are 140-270 mm long; Kiel's 20 mm), with the pelvis 145 mm
behind the near edge and 31 mm below standing at the toe-over (Kiel: 409 behind, 12 above): with the Xu knee
(peaks 106-127 deg; Kiel 82) the foot hangs under the pelvis at the knee peak. The lag makes the pelvis faster
in the lead swing than in the trailing one (trailing / lead speed 0.875, was 0.975; Kiel 1.036: docs/notes/realism.md,
"Lead swing placement").
Timing the lead swing so that the pelvis is over the trailing malleolus at the toe-over (as in Kiel; with
the tilt) clears 34 of 48 lead toes but lands the lead foot 0.56 leg lengths ahead of the pelvis with a 151 mm pelvis drop
(Kiel 0.37, 63 mm) and puts 46 trailing toes through the obstacle: not landed. Its thigh rises 3.7-4.8 x as
fast as the real one over the first 10 % of its segment (a sharp minimum in the short heel rise). The real
swing starts at the hip minimum in pre-swing; the synthetic trailing thigh's minimum is at toe-off, so the
synthetic segment holds the template's pre-swing part in the air. Keeping the pelvis within a few
centimetres needs a shorter crossing step than the published placement for most trials (lead heel lands
about 15 cm past the obstacle, 28 cm published, 43 cm in Kiel). The trailing knee at
toe-off is 22.6 deg (SD 6.3, min 1: the leg stretched; Kiel 40 deg marker angle, Xu force plates 46 deg):
at that toe-off the Kiel pelvis is 0.59 leg lengths ahead of the trailing ankle (model 0.55) but 82 mm
below its highest (model 32 mm below standing), and a longer double support (Kiel's 0.195 s) with this
pelvis stretches it further (``trail_double_support_share_of_cycle`` 0.10: knee 5.8 deg, docs/notes/realism.md).
Three more trailing constructions were measured and not landed (docs/notes/realism.md: a pre-swing
with the toe on the ground to the Xu toe-off share 0.16, a trailing pelvis lag, the lead landing and the
trailing toe-off knee placed as Kiel's): in this model the trailing toe clears only when the leg leaves
straight and over-extended (double support 0.189 s: 5 of 48 below, knee 1 deg and thigh -36.5 deg at
toe-off, Kiel 40 / -17.8, four Xu rows fail); building Kiel's flexed toe-off knee in lowers the pelvis, and
that takes the toe down about as much as the knee raises it (knee 37 deg: 37 below). The lead lag follows
Xu's hip minimum; the Kiel subject's marker thigh (this model's convention) reaches -24.5 deg there, about
12 deg below Xu's hip angle at both ends of the swing: no realism row checks the thigh's absolute level.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from scipy.interpolate import CubicSpline
from scipy.ndimage import gaussian_filter1d, maximum_filter1d

from obstacle_phase.io.recording import MARKERS, Recording, TrialMeta
from obstacle_phase.synth.config import SynthConfig
from obstacle_phase.synth.foot_box import ClearanceError, clearance_mm, foot_box_distance_mm
from obstacle_phase.synth.kinematics import (
    extrapolated_interp,
    forward_kinematics,
    inverse_kinematics,
    peak_acceleration,
    quintic_hermite,
    rotate_xz,
)
from obstacle_phase.synth.swing_solve import solve_crossing

G_MPS2 = 9.80665
LEGS = ("L", "R")

#: columns of ``SynthTrial.truth`` (docs/ARCHITECTURE.md, "Manifests")
TRUTH_COLUMNS = ("t_s", "thigh_deg", "knee_deg", "ankle_height_mm", "lead_thigh_deg", "lead_knee_deg")
#: keys of ``SynthTrial.events`` (mocap clock, s)
EVENT_KEYS = ("trail_thigh_min_t_s", "trail_knee_min_t_s", "lead_ankle_lift_t_s", "lead_ankle_land_t_s")


@dataclass
class SynthTrial:
    """One generated trial.

    ``recording``: the sensor data as an importer would produce it (markers mm with noise and gaps, IMU on
    its own clock). ``truth``: noise-free ground truth at the mocap frames (:data:`TRUTH_COLUMNS`).
    ``events``: event times on the mocap clock (:data:`EVENT_KEYS`). ``params``: the drawn parameters and
    measured summaries (toe clearances, peak flexions, swing times) for tests and reports.
    ``kinematics``: the noise-free simulation on the internal grid (``t_s`` and per-leg arrays), for tests.
    """

    recording: Recording
    truth: pd.DataFrame
    events: dict
    params: dict = field(default_factory=dict)
    kinematics: dict = field(default_factory=dict, repr=False)


@dataclass
class _Body:
    leg_mm: float
    thigh_mm: float
    shank_mm: float
    foot_mm: float
    ankle_height_mm: float
    heel_back_mm: float  # heel behind the malleolus along the foot
    toe_ahead_mm: float  # toe tip ahead of the malleolus
    height_mm: float

    @classmethod
    def of(cls, subject, cfg: SynthConfig) -> _Body:
        height = float(subject.height_cm) * 10.0
        leg = float(subject.leg_length_mm)
        foot = cfg.foot_length_share_of_height * height
        heel = cfg.ankle_from_heel_share_of_foot * foot
        return cls(leg, cfg.thigh_share_of_leg * leg, (1 - cfg.thigh_share_of_leg) * leg, foot,
                   cfg.ankle_height_share_of_height * height, heel, foot - heel, height)

    def reach_mm(self, knee_rad: np.ndarray | float) -> np.ndarray | float:
        return np.sqrt(self.thigh_mm**2 + self.shank_mm**2 + 2 * self.thigh_mm * self.shank_mm * np.cos(knee_rad))

    def heel_local(self) -> np.ndarray:
        return np.array([-self.heel_back_mm, -self.ankle_height_mm])

    def toe_local(self) -> np.ndarray:
        return np.array([self.toe_ahead_mm, -self.ankle_height_mm])


@dataclass
class _Swing:
    leg: str
    kind: str  # "approach", "lead", "trail", "close"
    t_off_s: float
    t_land_s: float
    land_x_mm: float
    knee_share: float
    thigh_share: float
    clearance_target_mm: float
    box: tuple[float, float, float] | None  # obstacle (x_near, x_far, height) or None for level steps
    #: crossing swings: relative gains of the knee and thigh excursions, timing shift (share of the swing)
    knee_gain: float = 1.0
    thigh_gain: float = 1.0
    timing_shift: float = 0.0
    #: the trailing swing's drawn duration factor (its heel rise keeps the unscaled cycle's length)
    duration_factor: float = 1.0


def _snap(t: float, dt: float) -> float:
    return round(t / dt) * dt


def _smoothstep_bump(u: np.ndarray) -> np.ndarray:
    """64 u^3 (1-u)^3 on [0, 1] (peak 1 at u = 0.5, C2 at both ends), 0 outside."""
    u = np.clip(u, 0.0, 1.0)
    return 64.0 * u**3 * (1 - u) ** 3


def _heel_rise_profile(u):
    """Share of the toe-off foot pitch reached at share ``u`` (0..1) of the heel rise (zero rate at the
    heel's first lift, the fastest rotation at toe-off)."""
    return u**2 * (3 - u) / 2


def _crossing_step_mm(drop_mm: float, cfg: SynthConfig, body: _Body,
                      heel_rise_share: float | None = None) -> tuple[float, float]:
    """Longest ankle-to-ankle crossing step both legs reach with the pelvis ``drop_mm`` below standing.

    At the lead landing the lead foot is flat and the trailing foot is in its heel rise (the share of it
    left after the double support, foot rotated about its toe; ``heel_rise_share``: how far the heel rise
    is, default the gait cycle's shares), both knees at their stance minimum.
    Returns (step, horizontal pelvis-to-lead-ankle distance), mm.
    """
    reach = 0.999 * body.reach_mm(np.deg2rad(cfg.stance_knee_min_deg))
    z_pelvis = body.ankle_height_mm + body.reach_mm(np.deg2rad(cfg.stance_knee_min_deg)) - drop_mm
    u = (1.0 - cfg.double_support_share_of_cycle / cfg.heel_rise_share_of_cycle
         if heel_rise_share is None else heel_rise_share)
    psi = np.deg2rad(cfg.toe_off_foot_pitch_deg) * _heel_rise_profile(u)
    rel = rotate_xz(np.array([-body.toe_ahead_mm, body.ankle_height_mm]), psi)
    dx_lead = np.sqrt(max(reach**2 - (z_pelvis - body.ankle_height_mm) ** 2, 0.0))
    dx_trail = np.sqrt(max(reach**2 - (z_pelvis - rel[1]) ** 2, 0.0))
    return float(dx_lead + dx_trail + body.toe_ahead_mm + rel[0]), float(dx_lead)


def _lead_landing_offset_mm(step_mm: float, cfg: SynthConfig, body: _Body,
                            heel_rise_share: float | None = None) -> float:
    """Pelvis-to-lead-ankle distance at the lead landing: where both legs reach from the highest pelvis.

    The pelvis lands the lead foot where neither leg limits it more than the other (the trailing leg, on
    its toes, reaches further back than a flat foot would), not half-way: this is what keeps the drop of
    a long crossing step within a few centimetres (bisection on the drop, mm).
    """
    lo, hi = 0.0, 0.5 * body.leg_mm
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        if _crossing_step_mm(mid, cfg, body, heel_rise_share)[0] < step_mm:
            lo = mid
        else:
            hi = mid
    return _crossing_step_mm(hi, cfg, body, heel_rise_share)[1]


def _coupled_z(crossing_z: dict, c) -> dict:
    """The crossing swings' (knee gain, thigh gain, timing) draws with the coupling of ``c``
    (:class:`~obstacle_phase.synth.config.CouplingConfig`): the lead thigh's draw is the shared factor, each
    coupled draw its weight times that factor plus its own draw times what is left of a unit variance."""
    w = {("lead", 0): c.lead_knee_on_lead_thigh, ("trail", 0): c.trail_knee_on_lead_thigh,
         ("trail", 1): c.trail_thigh_on_lead_thigh}
    if not any(w.values()):
        return crossing_z
    factor = crossing_z["lead"][1]
    out = {k: v.copy() for k, v in crossing_z.items()}
    for (kind, j), a in w.items():
        out[kind][j] = a * factor + np.sqrt(1.0 - a * a) * crossing_z[kind][j]
    return out


def _plan(subject, cfg: SynthConfig, rng: np.random.Generator, body: _Body,
          lead_offset_change_mm: float = 0.0) -> dict:
    """Draw the trial's obstacle, placements and timing (all random choices of the model happen here).

    ``lead_offset_change_mm``: the lead foot lands this much further ahead of the pelvis than where both
    legs reach from the highest pelvis (a free part of the clearance solve: the lead swing earlier on the
    pelvis's path)."""
    dt = cfg.sim_dt_s
    height = rng.uniform(cfg.obstacle_height_mm_min, cfg.obstacle_height_mm_max)
    length = rng.uniform(cfg.obstacle_length_mm_min, cfg.obstacle_length_mm_max)
    dist = rng.uniform(cfg.obstacle_distance_mm_min, cfg.obstacle_distance_mm_max)
    speed_z, heel_z, trail_c_z, lead_c_z = rng.standard_normal(4)
    stand_pre, stand_post = rng.uniform(-1, 1, 2) * cfg.stand_jitter_s
    share_jitter = rng.standard_normal(8) * cfg.keyframe_share_sd
    # the trailing and the lead swing's knee gain, thigh gain, timing shift
    crossing_z = {"trail": rng.standard_normal(3), "lead": rng.standard_normal(3)}
    crossing_z = _coupled_z(crossing_z, cfg.coupling)
    # the trailing swing's duration factor (between-trial variability beyond speed and travel)
    trail_duration_z = float(rng.standard_normal())

    leg = body.leg_mm
    h_share = height / leg
    # Froude scaling: the table's dimensionless speed v / sqrt(g L_ref), applied at this subject's L
    v_table = extrapolated_interp(h_share, cfg.speed_table_height_share, cfg.speed_table_mps)
    speed = v_table * np.sqrt(leg / cfg.speed_ref_leg_length_mm) * max(0.5, 1 + cfg.speed_cv * speed_z)
    speed_ss = cfg.start_stop_speed_share * speed

    # placements (ankle x, mm): both ankles at 0 while standing
    # the lead stride (right ankle from standing to landing) is the published share of leg length; the
    # first step of the trailing foot takes up what the obstacle, the approach distance and the landing
    # distance leave of it (at least approach_step_min_share_of_leg)
    heel_past = max(0.0, cfg.lead_heel_past_obstacle_mm + cfg.lead_heel_past_obstacle_sd_mm * heel_z)
    # The pelvis may fall at most pelvis_max_drop_mm below standing when the lead foot lands: where the
    # published placement would need a longer crossing step than both legs reach from that height, the lead
    # heel lands closer to the obstacle (not below lead_heel_past_obstacle_min_mm).
    step_max = _crossing_step_mm(cfg.pelvis_max_drop_mm, cfg, body)[0]
    fixed_mm = body.toe_ahead_mm + dist + length + body.heel_back_mm
    heel_past = min(heel_past, max(cfg.lead_heel_past_obstacle_min_mm, step_max - fixed_mm))
    crossing_mm = fixed_mm + heel_past
    a_l1 = max(cfg.approach_step_min_share_of_leg * leg, cfg.lead_stride_share_of_leg * leg - crossing_mm)
    x_near = a_l1 + body.toe_ahead_mm + dist
    x_far = x_near + length
    a_r1 = x_far + heel_past + body.heel_back_mm
    a_l2 = max(a_l1 + cfg.trail_stride_share_of_leg * leg, a_r1 + cfg.trail_min_step_past_lead_mm)
    a_r2 = a_l2

    c_trail = cfg.young_adult_clearance_share * extrapolated_interp(
        h_share, cfg.clearance_table_height_share, cfg.trail_clearance_table_mm)
    c_trail += cfg.trail_clearance_per_distance_mm_per_mm * (
        dist - 0.5 * (cfg.obstacle_distance_mm_min + cfg.obstacle_distance_mm_max))
    c_trail = float(np.clip(c_trail + cfg.clearance_sd_mm * trail_c_z, cfg.trail_clearance_mm_min,
                            cfg.trail_clearance_mm_max))
    c_lead = cfg.young_adult_clearance_share * extrapolated_interp(
        h_share, cfg.clearance_table_height_share, cfg.lead_clearance_table_mm)
    c_lead = float(np.clip(c_lead + cfg.clearance_sd_mm * lead_c_z, cfg.lead_clearance_mm_min,
                           cfg.lead_clearance_mm_max))

    # Timing: the pelvis moves at the crossing speed (smooth start and stop ramps); each foot lands when the
    # pelvis is mid-way between the feet, its swing lasts swing_share x ankle travel / speed before that
    # (at least min_double_support_s after the previous landing).
    t_move = _snap(cfg.stand_before_s + stand_pre, dt)
    ramp = max(cfg.gait_ramp_s, 1e-3)
    v_ss = speed_ss
    cruise_mm = a_l2 - 1000.0 * speed * ramp  # smoothstep ramps cover half their duration at full speed each
    if cruise_mm <= 0:
        raise ValueError("synth: gait_ramp_s is too long for the walking distance")
    t_stop = t_move + 2 * ramp + cruise_mm / (1000.0 * speed)
    n = round((t_stop + cfg.settle_s + cfg.stand_after_s + abs(stand_post) + 1.0) / dt) + 1
    tg = np.arange(n) * dt
    u_up = np.clip((tg - t_move) / ramp, 0, 1)
    u_dn = np.clip((tg - (t_stop - ramp)) / ramp, 0, 1)
    def smooth(u):
        return 10 * u**3 - 15 * u**4 + 6 * u**5
    vel = 1000.0 * speed * (smooth(u_up) - smooth(u_dn))  # mm/s
    px = np.concatenate([[0.0], np.cumsum(0.5 * (vel[1:] + vel[:-1])) * dt])
    px *= a_l2 / px[-1]  # exact end position despite the discrete integral

    def time_at(x_mm: float) -> float:
        return _snap(float(np.interp(x_mm, px, tg)), dt)

    def timing(lead_offset_mm: float) -> tuple[list[_Swing], float]:
        steps = (("L", "approach", a_l1, a_l1, v_ss, None, cfg.level_min_toe_clearance_mm,
                  cfg.level_knee_peak_share, cfg.level_thigh_peak_share, 0.5 * a_l1),
                 ("R", "lead", a_r1, a_r1, speed, (x_near, x_far, height), c_lead,
                  cfg.lead_knee_peak_share, cfg.lead_thigh_peak_share, a_r1 - lead_offset_mm),
                 ("L", "trail", a_l2, a_l2 - a_l1, speed, (x_near, x_far, height), c_trail,
                  cfg.trail_knee_peak_share, cfg.trail_thigh_peak_share, 0.5 * (a_r1 + a_l2)),
                 ("R", "close", a_r2, a_r2 - a_r1, v_ss, None, cfg.level_min_toe_clearance_mm,
                  cfg.level_knee_peak_share, cfg.level_thigh_peak_share,
                  a_l2 - cfg.close_land_before_stop_share * (a_r2 - a_r1)))
        out: list[_Swing] = []
        t_prev = t_move
        for k, (leg_id, kind, land_x, travel, v, box, c, k_share, th_share, pelvis_at_land) in enumerate(steps):
            t_sw = cfg.swing_share_of_cycle * travel / 1000.0 / v
            factor = 1.0
            if kind == "trail":  # its CV: the Awinda crossing swings' (see the module docstring)
                factor = float(np.clip(1.0 + cfg.trail_swing_duration_cv * trail_duration_z, 0.5, 1.5))
                t_sw *= factor
            # the trailing foot leaves a full double support after the lead landing (the balanced lead
            # landing comes late in the step, so the trailing landing waits for it)
            ds_s = max(cfg.trail_double_support_share_of_cycle * t_sw / cfg.swing_share_of_cycle,
                       cfg.min_double_support_s) if kind == "trail" else cfg.min_double_support_s
            t_land = max(time_at(pelvis_at_land), _snap(t_prev + cfg.min_double_support_s + ds_s, dt),
                         _snap(t_prev + ds_s + t_sw, dt))
            t_off = _snap(max(t_land - t_sw, t_prev + ds_s), dt)
            k_share = float(np.clip(k_share + share_jitter[2 * k], 0.2, 0.6))
            th_share = float(np.clip(th_share + share_jitter[2 * k + 1], k_share + 0.1, 0.85))
            sw = _Swing(leg_id, kind, t_off, t_land, land_x, k_share, th_share, c, box, duration_factor=factor)
            if kind in crossing_z:
                zk, zt, zs = crossing_z[kind]
                # a closer trailing foot flexes less (Chou & Draganich 1998): part of the spread is distance
                d_gain = cfg.trail_gain_per_distance_per_mm * (
                    dist - 0.5 * (cfg.obstacle_distance_mm_min + cfg.obstacle_distance_mm_max)
                ) if kind == "trail" else 0.0
                sd_k, sd_t = ((cfg.crossing_knee_gain_sd, cfg.crossing_thigh_gain_sd) if kind == "trail"
                              else (cfg.lead_knee_gain_sd, cfg.lead_thigh_gain_sd))
                sw.knee_gain = max(0.5, 1.0 + d_gain + sd_k * zk)
                sw.thigh_gain = max(0.5, 1.0 + d_gain + sd_t * zt)
                # |shift| < 0.25 keeps the warped time monotone (see _crossing_joint_curves)
                sw.timing_shift = float(np.clip(cfg.crossing_timing_shift_mean_share
                                                   + cfg.crossing_timing_sd_share * zs, -0.15, 0.15))
            out.append(sw)
            t_prev = t_land
        return out, t_prev

    # the lead landing place of the pelvis balances both legs' reach (see _lead_landing_offset_mm)
    swings, t_prev = timing(_lead_landing_offset_mm(a_r1 - a_l1, cfg, body) + lead_offset_change_mm)
    t_end_move = _snap(max(t_stop, t_prev) + cfg.settle_s, dt)
    t_total = _snap(t_end_move + cfg.stand_after_s + stand_post, dt)
    return {"height": height, "length": length, "dist": dist, "speed": speed, "x_near": x_near, "x_far": x_far,
                "a_l1": a_l1, "a_r1": a_r1, "a_l2": a_l2, "a_r2": a_r2, "c_trail": c_trail, "c_lead": c_lead,
                "t_move": t_move, "t_end_move": t_end_move, "t_total": t_total, "swings": swings,
                "pelvis_x_of": (tg, px), "lead_offset_change_mm": float(lead_offset_change_mm)}


def _stance_feet(t: np.ndarray, plan: dict, cfg: SynthConfig, body: _Body) -> dict:
    """Per leg: ankle (N, 2), foot pitch (N,) rad where the foot is on the ground (NaN in swing)."""
    n = len(t)
    out = {}
    pitch_off = np.deg2rad(cfg.toe_off_foot_pitch_deg)
    for leg in LEGS:
        ankle = np.full((n, 2), np.nan)
        pitch = np.full(n, np.nan)
        x = 0.0
        t_prev_land = 0.0
        for sw in [s for s in plan["swings"] if s.leg == leg] + [None]:
            t_lift = sw.t_off_s if sw is not None else np.inf
            on = (t >= t_prev_land - 1e-9) & (t <= t_lift + 1e-9)
            ankle[on] = (x, body.ankle_height_mm)
            pitch[on] = 0.0
            if sw is not None:
                # heel rise (terminal stance + pre-swing): the foot rotates about its toe tip until toe-off
                rise = cfg.lead_heel_rise_share_of_cycle if sw.kind == "lead" else cfg.heel_rise_share_of_cycle
                cycle_s = (sw.t_land_s - sw.t_off_s) / sw.duration_factor / cfg.swing_share_of_cycle
                t_ds0 = max(t_prev_land + 1e-9, t_lift - rise * cycle_s)
                pre = on & (t >= t_ds0)
                u = (t[pre] - t_ds0) / (t_lift - t_ds0)
                psi = pitch_off * _heel_rise_profile(u)
                toe = np.array([x + body.toe_ahead_mm, 0.0])
                ankle[pre] = toe + rotate_xz(np.array([-body.toe_ahead_mm, body.ankle_height_mm]), psi)
                pitch[pre] = psi
                x, t_prev_land = sw.land_x_mm, sw.t_land_s
        out[leg] = (ankle, pitch)
    return out


def _pelvis(t: np.ndarray, plan: dict, feet: dict, cfg: SynthConfig, body: _Body) -> np.ndarray:
    """Pelvis (iliac crest) path (N, 2): forward keyframes, height bounded by every stance leg's reach."""
    tg, pxg = plan["pelvis_x_of"]
    px = np.interp(t, tg, pxg)
    dt = cfg.sim_dt_s
    sigma = cfg.pelvis_smoothing_s / dt
    px = gaussian_filter1d(px, sigma, mode="nearest")
    # the lead leg leaves with the pelvis lagging its path (slower gait initiation over the first step), which
    # it catches up by the lead landing (lead_pelvis_lag_mm): the lag is a C2 smoothstep of the distance walked
    # from the start to the lead toe-off, and one down from there to the lead landing, so the pelvis never
    # stops or goes back (its speed is scaled by at least 1 - 1.875 lag / distance) and the placements and the
    # landing state are unchanged
    lead = next(s for s in plan["swings"] if s.kind == "lead")
    x_a, x_b, x_c = px[0], float(np.interp(lead.t_off_s, t, px)), float(np.interp(lead.t_land_s, t, px))
    lag_mm = cfg.lead_pelvis_lag_mm
    if lag_mm > 0 and 1.875 * lag_mm >= x_b - x_a:
        if not plan.get("lead_offset_change_mm"):
            raise ValueError(f"synth: lead_pelvis_lag_mm {cfg.lead_pelvis_lag_mm:g} would stop the pelvis: expected "
                             f"below {(x_b - x_a) / 1.875:.0f} mm (the walk to the lead toe-off / 1.875)")
        # the solve moved the lead swing earlier: the lag shrinks to what keeps the pelvis moving
        lag_mm = 0.8 * (x_b - x_a) / 1.875
    lag = np.where(t <= lead.t_off_s, _smooth01((px - x_a) / max(x_b - x_a, 1e-9)),
                   1.0 - _smooth01((px - x_b) / max(x_c - x_b, 1e-9)))
    px = px - lag_mm * lag

    # Height: the pelvis rides on one support leg at a time, whose knee follows its stance prescription
    # (stance_knee_min_deg + a loading-response bump after its landing); over the last part of each swing
    # the support passes smoothly (C2 blend) to the landing leg's height at its coming foot placement, so at
    # landing the pelvis is exactly where the landing leg, knee nearly straight, puts it. Tracking one leg
    # exactly (rather than the lower envelope of both) keeps the near-straight knees' rates physiological.
    k_min = np.deg2rad(cfg.stance_knee_min_deg)
    k_load = np.deg2rad(cfg.loading_knee_flexion_deg)

    def support_height(leg: str, x_ankle: float, z_ankle: np.ndarray) -> np.ndarray:
        bump = np.zeros(len(t))
        for s in plan["swings"]:
            if s.leg == leg:
                dur = cfg.loading_share_of_cycle * (s.t_land_s - s.t_off_s) / cfg.swing_share_of_cycle
                # the lead limb's loading response after the crossing landing: the Kiel crossing's
                flex = (cfg.lead_loading_knee_flexion_deg / cfg.loading_knee_flexion_deg
                        if s.kind == "lead" and cfg.loading_knee_flexion_deg > 0 else 1.0)
                bump += flex * _smoothstep_bump((t - s.t_land_s) / dur)
        reach = body.reach_mm(k_min + k_load * bump)
        dx = np.minimum(np.abs(px - x_ankle), 0.999 * reach)
        return z_ankle + np.sqrt(reach**2 - dx**2)

    swings = plan["swings"]
    stand = np.full(len(t), body.ankle_height_mm)
    # the right leg supports the standing start (both ankles at x = 0, so either gives the same height)
    ankle_r = feet["R"][0][:, 1]
    pz = support_height("R", 0.0, np.where(np.isfinite(ankle_r), ankle_r, body.ankle_height_mm))
    for s in swings:
        ankle_z = feet[s.leg][0][:, 1]
        # after landing: the leg's own ankle height (it rises in its later heel rise); before: standing height
        z = np.where((t >= s.t_land_s) & np.isfinite(ankle_z), ankle_z, stand)
        h_new = support_height(s.leg, s.land_x_mm, z)
        i_land = min(int(np.searchsorted(t, s.t_land_s)), len(t) - 1)
        # before the landing the pelvis goes to the height the landing leg will hold it at, not below it
        h_new = np.where(t < s.t_land_s, h_new[i_land], h_new)
        t0 = s.t_land_s - cfg.support_transfer_share_of_swing * (s.t_land_s - s.t_off_s)
        u = np.clip((t - t0) / (s.t_land_s - t0), 0.0, 1.0)
        w = 10 * u**3 - 15 * u**4 + 6 * u**5
        pz = (1 - w) * pz + w * h_new
    # every stance leg must reach: where the blend would stretch a leg beyond its reach, lower the pelvis
    # by the (smoothed) excess
    viol = np.zeros(len(t))
    for leg in LEGS:
        ankle, _ = feet[leg]
        on = np.isfinite(ankle[:, 0])
        reach = body.reach_mm(np.deg2rad(1.0))
        dx = np.minimum(np.abs(px[on] - ankle[on, 0]), 0.999 * reach)
        viol[on] = np.maximum(viol[on], pz[on] - (ankle[on, 1] + np.sqrt(reach**2 - dx**2)))
    # the first step's foot must reach its landing place: over the last share of that swing the pelvis is
    # no higher than where that leg, knee at its stance minimum, reaches the place (the lagging pelvis is
    # further behind it; without the lag this never binds)
    app = next(s for s in plan["swings"] if s.kind == "approach")
    near = (t >= app.t_land_s - cfg.support_transfer_share_of_swing * (app.t_land_s - app.t_off_s)) & (t <= app.t_land_s)
    reach_land = body.reach_mm(np.deg2rad(cfg.stance_knee_min_deg))
    dx = np.minimum(np.abs(px[near] - app.land_x_mm), 0.999 * reach_land)
    viol[near] = np.maximum(viol[near], pz[near] - (body.ankle_height_mm + np.sqrt(reach_land**2 - dx**2)))
    if viol.max() > 0:
        radius = int(3.0 * sigma + 0.5)
        pz = pz - gaussian_filter1d(maximum_filter1d(np.maximum(viol, 0.0), 2 * radius + 3), sigma,
                                    truncate=3.0)
    return np.stack([px, pz], axis=-1)


def _faded_envelope(need: np.ndarray, ts: np.ndarray, cfg: SynthConfig) -> np.ndarray:
    """An upper envelope of ``need`` over a swing sampled at ``ts`` (a maximum filter under a Gaussian of
    ``swing_sole_smoothing_s``: never below it, C-infinity), faded (C2) to zero over ``swing_sole_taper_share``
    at both ends of the swing, where the foot leaves and lands on the floor."""
    dt = float(ts[1] - ts[0])
    sigma = cfg.swing_sole_smoothing_s / dt
    radius = int(3.0 * sigma + 0.5)
    env = gaussian_filter1d(maximum_filter1d(need, 2 * radius + 3, mode="nearest"), sigma, truncate=3.0,
                            mode="nearest")
    u = (ts - ts[0]) / (ts[-1] - ts[0])
    e = cfg.swing_sole_taper_share
    return env * (_smooth01(u / e) * _smooth01((1.0 - u) / e))


def _sole_above_floor(ts: np.ndarray, ankle: np.ndarray, leg_pitch: np.ndarray, an_s: np.ndarray,
                      body: _Body, cfg: SynthConfig) -> np.ndarray:
    """The swing ankle profile ``an_s`` (rad) with the dorsiflexion added that keeps the toe tip on or above
    the floor (``leg_pitch`` = thigh - knee, the shank's angle; the foot's pitch is that plus the ankle).

    Where the toe is below the floor its height rises with the pitch; the least pitch that puts it at the
    floor is ``phi + arcsin(-z / r)`` (``r``, ``phi``: the toe's distance and angle below the
    malleolus). The missing pitch's :func:`_faded_envelope` is bounded (smooth minimum) by what keeps the heel
    on or above the floor. Only the foot's points depend on it (the markers, the IMU on
    the shank and the truth angles do not).
    """
    tx, tz = body.toe_local()
    r, phi = float(np.hypot(tx, tz)), float(np.arctan2(-tz, tx))
    pitch = leg_pitch + an_s
    toe_z = ankle[:, 1] + np.sin(pitch) * tx + np.cos(pitch) * tz
    p_floor = phi + np.arcsin(np.clip(-ankle[:, 1] / r, -1.0, 1.0))
    # only where the toe is below the floor (a toe pointing down more steeply than phi - 90 deg is past its
    # lowest point: there the bound would not hold, and the toe is then high above the floor anyway)
    miss = np.where(toe_z < 0.0, np.maximum(p_floor - pitch, 0.0), 0.0)
    if not np.any(miss > 0):
        return an_s
    add = _faded_envelope(miss, ts, cfg)
    # ... and no more than keeps the heel on or above the floor (the heel is lowest pointing straight down, at
    # pitch psi; below that its height falls with the pitch): a smooth minimum (within 0.2 deg of the bound)
    hx, hz = body.heel_local()
    r_h, psi = float(np.hypot(hx, hz)), float(np.arctan2(-hx, -hz))
    p_heel = np.where(ankle[:, 1] < r_h, psi - np.arccos(np.clip(ankle[:, 1] / r_h, -1.0, 1.0)), np.inf)
    room = np.maximum(p_heel - pitch, 0.0)
    k = np.deg2rad(0.2)
    lo = np.minimum(add, room)
    add = lo - k * np.log1p(np.exp(-np.abs(add - room) / k))
    return an_s + np.maximum(add, 0.0)


def _malleolus_above_floor(ts: np.ndarray, pelvis: np.ndarray, th_s: np.ndarray, ka_s: np.ndarray,
                           body: _Body, cfg: SynthConfig) -> np.ndarray:
    """The crossing swing's thigh ``th_s`` (rad) with the flexion added that keeps the malleolus at or above its
    standing height before the landing (the joint-space blend to the landing state can pass the shank through
    the vertical while the pelvis is a little lower than at the landing: the foot would go through the floor).

    The missing height over the malleolus's sensitivity to the thigh (``thigh sin(theta) + shank sin(theta -
    kappa)``, mm per rad; the leg is forward there) is added through :func:`_faded_envelope` (two passes: the
    sensitivity is a linearisation). The knee is left as it is.
    """
    th = th_s
    for _ in range(2):
        _, ankle = forward_kinematics(pelvis, th, ka_s, body.thigh_mm, body.shank_mm)
        dip = np.maximum(body.ankle_height_mm - ankle[:, 1], 0.0)
        if not np.any(dip > 1e-9):
            break
        gain = body.thigh_mm * np.sin(th) + body.shank_mm * np.sin(th - ka_s)
        need = np.where(gain > 0.1 * body.leg_mm, dip / np.maximum(gain, 1e-9), 0.0)
        th = th + _faded_envelope(need, ts, cfg)
    return th


def _boundary(arr: np.ndarray, i: int, dt: float, side: int) -> tuple[float, float, float]:
    """Value, velocity and acceleration of a stance curve at index ``i`` from its own side (-1 / +1)."""
    p0, p1, p2 = arr[i], arr[i + side], arr[i + 2 * side]
    return p0, side * (p1 - p0) / dt, (p2 - 2 * p1 + p0) / dt**2


def _foot_points(ankle: np.ndarray, pitch: np.ndarray, body: _Body) -> tuple[np.ndarray, np.ndarray]:
    return ankle + rotate_xz(body.heel_local(), pitch), ankle + rotate_xz(body.toe_local(), pitch)


def _solve_swing(sw: _Swing, t: np.ndarray, pelvis: np.ndarray, legs: dict, cfg: SynthConfig,
                 body: _Body) -> dict:
    """Fill one swing's joint angles (in ``legs[sw.leg]``) so the toe reaches the target clearance.

    The malleolus follows a planned path (C2 quintics in x and z from the stance boundary at toe-off to
    the landing, its height peaking while the foot is over the obstacle), the ankle joint follows its
    swing profile, and the hip (thigh) and knee angles are the inverse kinematics of that path from the
    pelvis. The one unknown, the malleolus peak height, is solved by bisection so that the toe tip clears
    the obstacle (level steps: the ground over mid-swing) by the swing's target.
    """
    dt = cfg.sim_dt_s
    th, ka, an = legs[sw.leg]["theta"], legs[sw.leg]["kappa"], legs[sw.leg]["ankle"]
    st = legs[sw.leg]["stance_ankle_xz"]
    i0, i1 = round(sw.t_off_s / dt), round(sw.t_land_s / dt)
    idx = np.arange(i0, i1 + 1)
    ts = t[idx]
    t0, t1 = sw.t_off_s, sw.t_land_s
    tk = t0 + sw.knee_share * (t1 - t0)
    tt = t0 + sw.thigh_share * (t1 - t0)
    bx0, bx1 = _boundary(st[:, 0], i0, dt, -1), _boundary(st[:, 0], i1, dt, +1)
    bz0, bz1 = _boundary(st[:, 1], i0, dt, -1), _boundary(st[:, 1], i1, dt, +1)
    b_an0, b_an1 = _boundary(an, i0, dt, -1), _boundary(an, i1, dt, +1)
    # forward progress of the malleolus: one quintic from the toe-off state to rest at the landing place
    if sw.box is not None:
        # a crossing foot is brought forward early (hip-led), so that it is ahead of the body, not under
        # it, when it passes the obstacle: it has made a set share of its travel by mid-swing
        tm = 0.5 * (t0 + t1)
        xm = bx0[0] + cfg.crossing_travel_share_at_mid_swing * (bx1[0] - bx0[0])
        sec1, sec2 = (xm - bx0[0]) / (tm - t0), (bx1[0] - xm) / (t1 - tm)
        ax = quintic_hermite(ts, np.array([t0, tm, t1]), np.array([bx0[0], xm, bx1[0]]),
                             np.array([bx0[1], 2 * sec1 * sec2 / (sec1 + sec2), 0.0]),
                             np.array([bx0[2], 0.0, 0.0]))
    else:
        ax = quintic_hermite(ts, np.array([t0, t1]), np.array([bx0[0], bx1[0]]), np.array([bx0[1], 0.0]),
                             np.array([bx0[2], 0.0]))
    if sw.box is not None:
        # the height peaks when the foot's middle is over the obstacle's middle
        x_mid = (sw.box[0] + cfg.ankle_peak_over_obstacle_share * (sw.box[1] - sw.box[0])
                 - 0.5 * body.toe_ahead_mm)
        u_pk = (ts[min(int(np.searchsorted(ax, x_mid)), len(ts) - 1)] - t0) / (t1 - t0)
        base = sw.box[2]
    else:
        u_pk = sw.knee_share
        base = 0.0
    u_pk = float(np.clip(u_pk, cfg.ankle_peak_share_min, cfg.ankle_peak_share_max))
    t_pk = t0 + u_pk * (t1 - t0)
    # ankle joint: from the push-off plantarflexion (stance boundary) to the swing dorsiflexion by the knee
    # peak, held while the thigh comes forward (the crossing window), then to the flat landing
    an_pk = np.deg2rad(cfg.crossing_ankle_deg if sw.box is not None else cfg.swing_ankle_deg)
    ta = t0 + cfg.dorsiflexed_by_share * (t1 - t0) if sw.box is not None else tk
    an_s = quintic_hermite(ts, np.array([t0, ta, tt, t1]), np.array([b_an0[0], an_pk, an_pk, b_an1[0]]),
                           np.array([b_an0[1], 0.0, 0.0, b_an1[1]]), np.array([b_an0[2], 0.0, 0.0, b_an1[2]]))
    reach_max = body.reach_mm(np.deg2rad(cfg.stance_knee_min_deg))
    b_th1, b_ka1 = _boundary(th, i1, dt, +1), _boundary(ka, i1, dt, +1)
    b_th0, b_ka0 = _boundary(th, i0, dt, -1), _boundary(ka, i0, dt, -1)
    i_a = max(2, round(cfg.ik_start_share_of_swing * (len(ts) - 1)))
    i_b = round(cfg.ik_end_share_of_swing * (len(ts) - 1))

    def evaluate(z_pk: float):
        a_pk = peak_acceleration(bz0[0], t0, z_pk, t_pk, bz1[0], t1)
        az = quintic_hermite(ts, np.array([t0, t_pk, t1]), np.array([bz0[0], z_pk, bz1[0]]),
                             np.array([bz0[1], 0.0, 0.0]), np.array([bz0[2], a_pk, 0.0]))
        th_s, ka_s = inverse_kinematics(pelvis[idx], np.stack([ax, az], axis=-1), body.thigh_mm, body.shank_mm)
        # terminal swing in joint space: from the path's joint state at ik_end_share of the swing, thigh and
        # knee go (C2) to the landing's stance state, so the leg reaches the foot's place with the stance
        # joint rates (a path that comes to rest at the landing place would overstretch the leg just
        # before it, the pelvis still moving towards the foot)
        # and the early swing too: from the toe-off stance state to the path's joint state at ik_start_share
        # (the knee folds from its push-off rate, so the thigh turns forward smoothly, not with a kink)
        for arr, b0 in ((th_s, b_th0), (ka_s, b_ka0)):
            arr[:i_a + 1] = quintic_hermite(ts[:i_a + 1], np.array([t0, ts[i_a]]), np.array([b0[0], arr[i_a]]),
                                            np.array([b0[1], (arr[i_a + 1] - arr[i_a - 1]) / (2 * dt)]),
                                            np.array([b0[2], (arr[i_a + 1] - 2 * arr[i_a] + arr[i_a - 1]) / dt**2]))
        for arr, b1 in ((th_s, b_th1), (ka_s, b_ka1)):
            arr[i_b:] = quintic_hermite(ts[i_b:], np.array([ts[i_b], t1]), np.array([arr[i_b], b1[0]]),
                                        np.array([(arr[i_b + 1] - arr[i_b - 1]) / (2 * dt), b1[1]]),
                                        np.array([(arr[i_b + 1] - 2 * arr[i_b] + arr[i_b - 1]) / dt**2, b1[2]]))
        _, ankle = forward_kinematics(pelvis[idx], th_s, ka_s, body.thigh_mm, body.shank_mm)
        heel, toe = _foot_points(ankle, th_s - ka_s + an_s, body)
        if sw.box is not None:
            box = sw.box
        else:  # level step: the middle of the toe's travel, over the ground
            x_a, x_b = toe[0, 0], toe[-1, 0]
            box = (x_a + 0.35 * (x_b - x_a), x_a + 0.65 * (x_b - x_a), 0.0)
        toe_c, foot_c = clearance_mm(heel, toe, box)
        stretch = float(np.max(np.hypot(*(ankle - pelvis[idx]).T)) / reach_max)
        return toe_c, foot_c, (th_s, ka_s, heel, toe, ankle, stretch)

    if sw.kind in ("trail", "lead"):
        return _solve_crossing_swing(sw, ts, idx, pelvis, legs, cfg, body, an_s,
                                     (b_th0, b_th1, b_ka0, b_ka1))
    lo, hi = base + body.ankle_height_mm, base + body.ankle_height_mm + cfg.ankle_peak_above_max_mm
    if evaluate(lo)[0] >= sw.clearance_target_mm:
        z = lo
    elif evaluate(hi)[0] < sw.clearance_target_mm:
        z = hi
    else:
        for _ in range(30):  # bisection (500 mm / 2^30 < 1e-6 mm): the toe rises with the malleolus peak
            mid = 0.5 * (lo + hi)
            if evaluate(mid)[0] < sw.clearance_target_mm:
                lo = mid
            else:
                hi = mid
        z = hi
    toe_c, foot_c, (th_s, ka_s, _heel, toe, ankle, stretch) = evaluate(z)
    # the toe kept above the floor late in the swing (the solved clearance is mid-swing's, where the toe is
    # well above it: the added dorsiflexion only raises the toe, so the solution stands)
    th[idx], ka[idx], an[idx] = th_s, ka_s, _sole_above_floor(ts, ankle, th_s - ka_s, an_s, body, cfg)
    malleolus_mm = np.inf
    if sw.box is not None:  # nearest approach of the malleolus to the obstacle's side-view rectangle
        x0, x1, h = sw.box
        gap_x = np.maximum(np.maximum(x0 - ankle[:, 0], ankle[:, 0] - x1), 0.0)
        malleolus_mm = float(np.min(np.hypot(gap_x, np.maximum(ankle[:, 1] - h, 0.0))))
    return {"gain": z - base, "toe_clearance_mm": toe_c, "foot_clearance_mm": foot_c,
            "peak_thigh_deg": float(np.rad2deg(th_s.max())), "peak_knee_deg": float(np.rad2deg(ka_s.max())),
            "swing_s": sw.t_land_s - sw.t_off_s, "min_toe_height_mm": float(toe[:, 1].min()),
            "peak_ankle_z_mm": float(ankle[:, 1].max()), "stretch": stretch,
            "malleolus_obstacle_mm": malleolus_mm,
            "t_knee_peak_s": float(ts[np.argmax(ka_s)]), "t_thigh_peak_s": float(ts[np.argmax(th_s)])}


def crossing_templates_deg(cfg: SynthConfig, height_mm: float) -> tuple[np.ndarray, np.ndarray]:
    """(knee, thigh gain) template knot values at one obstacle height, deg (linear between the heights)."""
    hs = np.asarray(cfg.crossing_template_heights_mm, dtype=float)
    out = []
    for joint in ("knee_deg", "thigh_gain_deg"):
        table = np.array([getattr(cfg, f"crossing_{joint}_{tag}") for tag in ("h150", "h225", "h300")], float)
        out.append(np.array([extrapolated_interp(height_mm, hs, table[:, k]) for k in range(table.shape[1])]))
    return out[0], out[1]


def _smooth01(x: np.ndarray) -> np.ndarray:
    """Quintic smoothstep of ``x`` clipped to [0, 1] (C2 at both ends)."""
    x = np.clip(x, 0.0, 1.0)
    return 10 * x**3 - 15 * x**4 + 6 * x**5


def _template_share_at_deg(knots_deg: np.ndarray, value_deg: float, share_max: float) -> float:
    """First share of the swing (<= ``share_max``) at which the rising template reaches ``value_deg``."""
    u = np.linspace(0.0, share_max, 301)
    curve = CubicSpline(np.linspace(0.0, 1.0, len(knots_deg)), knots_deg)(u)
    above = np.flatnonzero(curve >= value_deg)
    return float(u[above[0]]) if above.size else float(share_max)


def _template_curve_deg(knots_deg: np.ndarray, uw: np.ndarray, gain: float,
                        spline: CubicSpline | None = None) -> np.ndarray:
    """The template at warped time ``uw``, its excursion from its starting value times ``gain``, deg
    (``spline``: the knots' spline, when the caller keeps it)."""
    if spline is None:
        spline = CubicSpline(np.linspace(0.0, 1.0, len(knots_deg)), knots_deg)
    return knots_deg[0] + gain * (spline(uw) - knots_deg[0])


def _solve_crossing_swing(sw: _Swing, ts: np.ndarray, idx: np.ndarray, pelvis: np.ndarray, legs: dict,
                          cfg: SynthConfig, body: _Body, an_s: np.ndarray, bounds: tuple) -> dict:
    """Fill a crossing swing's thigh and knee from the real-crossing templates, solved so that the foot clears.

    The joint curves follow the templates (see module docstring, :func:`_crossing_curves`); the swing's free
    parts (a change of the timing shift, small offsets of thigh and knee, the pelvic tilt's amplitude, the
    pelvis's forward path over the swing; :class:`~obstacle_phase.synth.swing_solve.CrossingFreeParts`) are
    solved (:func:`obstacle_phase.synth.swing_solve.solve_crossing`) so that toe, heel and malleolus stay
    outside the obstacle's box with the drawn toe clearance, the joint curves as close to the drawn ones as
    that allows. The pelvis and the other leg's stance angles over the swing are updated in place.
    Raises :class:`~obstacle_phase.synth.swing_solve.ClearanceError` when no solution clears.
    """
    ctx = _CrossingContext.of(sw, ts, idx, pelvis, legs, cfg, body, an_s, bounds)
    free, ev, info = solve_crossing(ctx, sw, cfg)
    th, ka, an = legs[sw.leg]["theta"], legs[sw.leg]["kappa"], legs[sw.leg]["ankle"]
    th[idx], ka[idx], an[idx] = ev.thigh_rad, ev.knee_rad, ev.ankle_rad
    legs["pelvic_tilt"][idx] += ev.tilt_rad
    pelvis[idx] = ev.pelvis_xz
    # the other leg stands over the swing: its angles follow the moved pelvis (its ankle stays put)
    if free.pelvis_shift_mm or free.pelvis_skew_mm:
        _restand(legs["R" if sw.leg == "L" else "L"], pelvis, idx, body)
    heel, toe, ankle = ev.heel_xz, ev.toe_xz, ev.ankle_xz
    toe_c, foot_c = clearance_mm(heel, toe, sw.box)
    x0, x1, h = sw.box
    gap_x = np.maximum(np.maximum(x0 - ankle[:, 0], ankle[:, 0] - x1), 0.0)
    malleolus_mm = float(np.min(np.hypot(gap_x, np.maximum(ankle[:, 1] - h, 0.0))))
    info.setdefault("foot_box_distance_mm", foot_box_distance_mm(ankle, heel, toe, sw.box))
    reach_max = body.reach_mm(np.deg2rad(cfg.stance_knee_min_deg))
    stretch = float(np.max(np.hypot(*(ankle - ev.pelvis_xz).T)) / reach_max)
    th_s, ka_s = ev.thigh_rad, ev.knee_rad
    return {"thigh_range_deg": float(np.rad2deg(th_s.max() - th_s.min())), "toe_clearance_mm": toe_c,
            "foot_clearance_mm": foot_c,
            "peak_thigh_deg": float(np.rad2deg(th_s.max())), "peak_knee_deg": float(np.rad2deg(ka_s.max())),
            "swing_s": sw.t_land_s - sw.t_off_s, "min_toe_height_mm": float(toe[:, 1].min()),
            "peak_ankle_z_mm": float(ankle[:, 1].max()), "stretch": stretch,
            "malleolus_obstacle_mm": malleolus_mm,
            "t_knee_peak_s": float(ts[np.argmax(ka_s)]), "t_thigh_peak_s": float(ts[np.argmax(th_s)]),
            **info}


def _restand(leg: dict, pelvis: np.ndarray, idx: np.ndarray, body: _Body) -> None:
    """A stance leg's angles over ``idx`` by inverse kinematics from the (moved) pelvis to its ankle, its
    foot's pitch kept (in place)."""
    st = leg["stance_ankle_xz"][idx]
    on = np.isfinite(st[:, 0])
    sel = idx[on]
    pitch = leg["theta"][sel] - leg["kappa"][sel] + leg["ankle"][sel]
    th, ka = inverse_kinematics(pelvis[sel], st[on], body.thigh_mm, body.shank_mm)
    leg["theta"][sel], leg["kappa"][sel] = th, ka
    leg["ankle"][sel] = pitch - (th - ka)


@dataclass
class _CrossingContext:
    """What a crossing swing's curves are built from: the swing's grid, its stance boundary states, the
    pelvis over it and the other (stance) leg's ankle, the templates at the obstacle's height."""

    sw: _Swing
    ts: np.ndarray
    u: np.ndarray
    pelvis_xz: np.ndarray
    stance_ankle_xz: np.ndarray
    stance_len_mm: np.ndarray
    an_s: np.ndarray
    bounds: tuple
    knee_knots: np.ndarray
    thigh_knots: np.ndarray
    u_off: float
    stance_rise_deg: float
    body: _Body
    cfg: SynthConfig
    knee_spline: CubicSpline | None = None
    thigh_spline: CubicSpline | None = None
    #: the grid step, s
    dt_s: float = 0.0

    def __post_init__(self) -> None:
        for name, knots in (("knee_spline", self.knee_knots), ("thigh_spline", self.thigh_knots)):
            if getattr(self, name) is None:
                setattr(self, name, CubicSpline(np.linspace(0.0, 1.0, len(knots)), knots))

    @classmethod
    def of(cls, sw, ts, idx, pelvis, legs, cfg, body, an_s, bounds) -> _CrossingContext:
        dt = cfg.sim_dt_s
        b_th0 = bounds[0]
        b_ka0 = bounds[2]
        th = legs[sw.leg]["theta"]
        t0, t1 = ts[0], ts[-1]
        knee_knots, thigh_knots = crossing_templates_deg(cfg, sw.box[2])
        # the template runs from the thigh minimum. Where the stance already passed it (thigh rising at
        # toe-off: the lead limb, whose heel rise starts from standing), the swing takes up the template from
        # where its knee has the flexion the stance leaves at toe-off; where the thigh is still extending at
        # toe-off (the trailing limb), the template starts at toe-off
        u_off = (_template_share_at_deg(knee_knots, float(np.rad2deg(b_ka0[0])), cfg.crossing_toe_off_share_max)
                 if b_th0[1] > 0 else 0.0)
        rise = 0.0
        if u_off > 0:
            i0 = int(idx[0])
            lo = max(0, i0 - round(cfg.lead_heel_rise_share_of_cycle * (t1 - t0) / cfg.swing_share_of_cycle / dt))
            rise = float(np.rad2deg(th[i0] - np.nanmin(th[lo:i0 + 1])))
        other = legs["R" if sw.leg == "L" else "L"]
        st = other["stance_ankle_xz"][idx].copy()
        pel = pelvis[idx].copy()
        # where the other foot is not on the ground (never inside a crossing swing) keep the pelvis as it is
        length = np.where(np.isfinite(st[:, 0]), np.hypot(*(pel - st).T), np.nan)
        return cls(sw, ts, (ts - t0) / (t1 - t0), pel, st, length, an_s, bounds, knee_knots, thigh_knots,
                   u_off, rise, body, cfg, dt_s=dt)

    def curves(self, timing_shift: float, thigh_offset_deg: float, knee_offset_deg: float, tilt_scale: float,
               pelvis_shift_mm: tuple[float, float]) -> _CrossingCurves:
        """The swing's curves for these free parts (:func:`_crossing_curves`), on this context's grid."""
        return _crossing_curves(self, timing_shift, thigh_offset_deg, knee_offset_deg, tilt_scale, pelvis_shift_mm)

    def sub(self, step: int) -> _CrossingContext:
        """The same context on every ``step``-th sample (ends kept) for a faster solve."""
        k = np.unique(np.r_[np.arange(0, len(self.ts), step), len(self.ts) - 1])
        return _CrossingContext(self.sw, self.ts[k], self.u[k], self.pelvis_xz[k], self.stance_ankle_xz[k],
                                self.stance_len_mm[k], self.an_s[k], self.bounds, self.knee_knots,
                                self.thigh_knots, self.u_off, self.stance_rise_deg, self.body, self.cfg,
                                self.knee_spline, self.thigh_spline, step * self.dt_s)


@dataclass
class _CrossingCurves:
    """One evaluation of a crossing swing: joint curves (rad), tilt, pelvis and foot points (mm)."""

    thigh_rad: np.ndarray
    knee_rad: np.ndarray
    ankle_rad: np.ndarray
    tilt_rad: np.ndarray
    pelvis_xz: np.ndarray
    ankle_xz: np.ndarray
    heel_xz: np.ndarray
    toe_xz: np.ndarray


def _crossing_curves(ctx: _CrossingContext, timing_shift: float, thigh_offset_deg: float,
                     knee_offset_deg: float, tilt_scale: float, pelvis_shift_mm: tuple[float, float],
                     floor: bool = True) -> _CrossingCurves:
    """A crossing swing's curves for given free parts (see :func:`_solve_crossing_swing`).

    Each joint follows the template (its excursion from the template's start times the swing's gain) on a
    time warped by ``timing_shift``, starting from the toe-off stance state (the knee: its difference fading
    out over ``crossing_end_share_of_swing``) and fading to the landing stance state over the same share at
    the end; C2 quintics join the stance states over ``crossing_blend_share_of_swing``. ``thigh_offset_deg``
    and ``knee_offset_deg`` add a C2 bump peaking mid-swing (zero with zero rates at both ends); the pelvic
    tilt is ``tilt_scale`` times the configured one; the pelvis moves forward by ``pelvis_shift_mm`` times
    a symmetric and an antisymmetric C2 bump, its height following the stance leg at its own length (an
    inverted pendulum over the other foot).
    """
    sw, cfg, body, ts, u = ctx.sw, ctx.cfg, ctx.body, ctx.ts, ctx.u
    b_th0, b_th1, b_ka0, b_ka1 = ctx.bounds
    t0, t1 = ts[0], ts[-1]
    uw = u + timing_shift * 4.0 * u * (1.0 - u)
    u_off = ctx.u_off
    ut = u_off + (1.0 - u_off) * uw
    knee_t = np.deg2rad(_template_curve_deg(ctx.knee_knots, ut, sw.knee_gain, ctx.knee_spline))
    thigh_gain = sw.thigh_gain
    if u_off > 0:
        # the stance already raised the thigh from its minimum (in the heel rise) by `rise`: the swing adds
        # what makes the gain from that minimum the template's (times the drawn gain), with
        # lead_stance_rise_counted_share of that rise counted (see the config field)
        t_pk = float(np.max(ctx.thigh_knots)) - float(ctx.thigh_knots[0])
        t_left = float(np.max(ctx.thigh_knots)) - _template_curve_deg(ctx.thigh_knots, np.array([u_off]), 1.0,
                                                                     ctx.thigh_spline)[0]
        thigh_gain = max(0.3, (sw.thigh_gain * t_pk - cfg.lead_stance_rise_counted_share * ctx.stance_rise_deg)
                         / max(t_left, 1.0))
    thigh_t = np.deg2rad(_template_curve_deg(ctx.thigh_knots, ut, thigh_gain, ctx.thigh_spline))
    bump = _smoothstep_bump(u)
    # the stance states differ from the template's ends (the thigh by the pelvis offset, the knee by the
    # model's stance flexion): each end's difference fades out over crossing_end_share_of_swing, so the
    # middle of the swing is the template's
    e = cfg.crossing_end_share_of_swing
    fade_in = 1.0 - _smooth01(u / e)
    fade_out = _smooth01((u - (1.0 - e)) / e)
    # thigh: the template is relative to its start, so it starts at the stance state and only its end fades
    th_curve = thigh_t - thigh_t[0] + b_th0[0] + np.deg2rad(thigh_offset_deg) * bump
    th_curve = th_curve + (b_th1[0] - th_curve[-1]) * fade_out
    ka_curve = (knee_t + (b_ka0[0] - knee_t[0]) * fade_in + (b_ka1[0] - knee_t[-1]) * fade_out
                + np.deg2rad(knee_offset_deg) * bump)
    n_blend = max(2, round(cfg.crossing_blend_share_of_swing * (len(ts) - 1)))
    i_b = len(ts) - 1 - n_blend
    for arr, b0, b1 in ((th_curve, b_th0, b_th1), (ka_curve, b_ka0, b_ka1)):
        _blend_ends(arr, ts, n_blend, i_b, b0, b1, ctx.dt_s)
    # the templates are hip angles (relative to the pelvis); the pelvis tilts posteriorly over the swing (a C2
    # bump peaking mid-swing, the Kiel crossing's excursion), which turns the whole leg forward: the thigh
    # against the vertical is the hip angle plus that tilt
    tilt = tilt_scale * np.deg2rad(cfg.lead_pelvic_tilt_deg if sw.kind == "lead" else cfg.trail_pelvic_tilt_deg) \
        * bump
    th_s = th_curve + tilt
    pel = ctx.pelvis_xz.copy()
    a, b = pelvis_shift_mm
    if a or b:
        pel[:, 0] = pel[:, 0] + (a + b * (2.0 * u - 1.0)) * bump
        ok = np.isfinite(ctx.stance_len_mm)
        st = ctx.stance_ankle_xz
        dx = np.minimum(np.abs(pel[ok, 0] - st[ok, 0]), 0.999 * ctx.stance_len_mm[ok])
        pel[ok, 1] = st[ok, 1] + np.sqrt(ctx.stance_len_mm[ok] ** 2 - dx**2)
    an_s = ctx.an_s
    if floor:
        th_s = _malleolus_above_floor(ts, pel, th_s, ka_curve, body, cfg)
    _, ankle = forward_kinematics(pel, th_s, ka_curve, body.thigh_mm, body.shank_mm)
    if floor:
        an_s = _sole_above_floor(ts, ankle, th_s - ka_curve, an_s, body, cfg)
    heel, toe = _foot_points(ankle, th_s - ka_curve + an_s, body)
    return _CrossingCurves(th_s, ka_curve, an_s, tilt, pel, ankle, heel, toe)


def _blend_ends(arr: np.ndarray, ts: np.ndarray, i_a: int, i_b: int, b0: tuple, b1: tuple, dt: float) -> None:
    """C2 quintics from the stance state ``b0`` to ``arr`` at ``i_a`` and from ``arr`` at ``i_b`` to ``b1``
    (value, rate, acceleration), in place; rates and accelerations of ``arr`` by central differences on
    the grid step ``dt``."""
    dt_a = dt_b = dt
    t0, t1 = ts[0], ts[-1]
    arr[:i_a + 1] = quintic_hermite(ts[:i_a + 1], np.array([t0, ts[i_a]]), np.array([b0[0], arr[i_a]]),
                                    np.array([b0[1], (arr[i_a + 1] - arr[i_a - 1]) / (2 * dt_a)]),
                                    np.array([b0[2], (arr[i_a + 1] - 2 * arr[i_a] + arr[i_a - 1]) / dt_a**2]))
    arr[i_b:] = quintic_hermite(ts[i_b:], np.array([ts[i_b], t1]), np.array([arr[i_b], b1[0]]),
                                np.array([(arr[i_b + 1] - arr[i_b - 1]) / (2 * dt_b), b1[1]]),
                                np.array([(arr[i_b + 1] - 2 * arr[i_b] + arr[i_b - 1]) / dt_b**2, b1[2]]))


def simulate(subject, cfg: SynthConfig, rng: np.random.Generator) -> dict:
    """Noise-free kinematics of one trial on the internal grid (``cfg.sim_dt_s``). See module docstring.

    With the clearance solve on, the lead swing is placed earlier on the pelvis's path by each of
    ``solve.lead_offset_changes_mm`` in turn until both crossing swings clear (the plan is drawn from a copy
    of ``rng`` each time, and ``rng`` is left where the successful attempt left it); the last attempt's
    :class:`~obstacle_phase.synth.swing_solve.ClearanceError` is raised when none does.
    """
    if not cfg.solve.enabled:
        return _simulate_once(subject, cfg, rng, 0.0)
    err = None
    for change in cfg.solve.lead_offset_changes_mm:
        trial_rng = copy.deepcopy(rng)
        try:
            sim = _simulate_once(subject, cfg, trial_rng, float(change))
        except ClearanceError as e:
            err = e
            continue
        rng.bit_generator.state = trial_rng.bit_generator.state
        return sim
    raise err


def _simulate_once(subject, cfg: SynthConfig, rng: np.random.Generator, lead_offset_change_mm: float) -> dict:
    body = _Body.of(subject, cfg)
    plan = _plan(subject, cfg, rng, body, lead_offset_change_mm)
    dt = cfg.sim_dt_s
    n = round(plan["t_total"] / dt) + 1
    t = np.arange(n) * dt
    feet = _stance_feet(t, plan, cfg, body)
    pelvis = _pelvis(t, plan, feet, cfg, body)
    legs = {}
    for leg in LEGS:
        ankle, pitch = feet[leg]
        th, ka = np.full(n, np.nan), np.full(n, np.nan)
        on = np.isfinite(ankle[:, 0])
        th[on], ka[on] = inverse_kinematics(pelvis[on], ankle[on], body.thigh_mm, body.shank_mm)
        an = np.full(n, np.nan)
        an[on] = pitch[on] - (th[on] - ka[on])
        legs[leg] = {"theta": th, "kappa": ka, "ankle": an, "stance_ankle_xz": ankle}
    summary = {}
    legs["pelvic_tilt"] = np.zeros(n)  # posterior pelvic tilt, rad (filled by the crossing swings)
    for sw in plan["swings"]:
        summary[sw.kind] = _solve_swing(sw, t, pelvis, legs, cfg, body)
    pelvic_tilt = legs.pop("pelvic_tilt")
    for leg in LEGS:
        d = legs[leg]
        _, d["ankle_xz"] = forward_kinematics(pelvis, d["theta"], d["kappa"], body.thigh_mm, body.shank_mm)
        d["pitch"] = d["theta"] - d["kappa"] + d["ankle"]
        d["heel_xz"], d["toe_xz"] = _foot_points(d["ankle_xz"], d["pitch"], body)
    return {"t_s": t, "pelvis_xz": pelvis, "legs": legs, "plan": plan, "body": body, "summary": summary,
            "pelvic_tilt_rad": pelvic_tilt}


def _pelvis_excursion_mm(sim: dict) -> float:
    """Peak-to-peak vertical travel of the pelvis from the first step to the last landing, mm."""
    t, plan = sim["t_s"], sim["plan"]
    on = (t >= plan["swings"][0].t_off_s) & (t <= plan["swings"][-1].t_land_s)
    z = sim["pelvis_xz"][on, 1]
    return float(z.max() - z.min())


def _events(sim: dict, cfg: SynthConfig) -> dict:
    """Event times (mocap clock = simulation clock) measured on the noise-free curves (METHOD section 3)."""
    t = sim["t_s"]
    sw = {s.kind: s for s in sim["plan"]["swings"]}
    lead = sw["lead"]
    th, ka = sim["legs"]["L"]["theta"], sim["legs"]["L"]["kappa"]
    t_th_pk = sim["summary"]["trail"]["t_thigh_peak_s"]
    t_ka_pk = sim["summary"]["trail"]["t_knee_peak_s"]
    # the trailing thigh's minimum before it swings forward: between the lead landing and its flexion peak
    win = (t >= lead.t_land_s) & (t <= t_th_pk)
    t_th_min = float(t[win][np.argmin(th[win])])
    # the trailing knee's next minimum after its flexion peak (straight again at landing): where it first
    # stops extending
    i_pk = int(np.searchsorted(t, t_ka_pk))
    rising = np.flatnonzero(np.diff(ka[i_pk:]) >= 0)
    t_ka_min = float(t[i_pk + (int(rising[0]) if rising.size else len(t) - 1 - i_pk)])
    # the sound ankle lifts from its standing height when its heel rises, lands flat at foot-flat
    z = sim["legs"]["R"]["ankle_xz"][:, 1]
    before = (t < lead.t_off_s) & (np.abs(z - z[0]) < 1e-6)
    t_lift = float(t[before][-1])
    return {"trail_thigh_min_t_s": t_th_min, "trail_knee_min_t_s": t_ka_min, "lead_ankle_lift_t_s": t_lift,
                "lead_ankle_land_t_s": float(lead.t_land_s)}


def generate_trial(subject, trial: str, cfg: SynthConfig, rng: np.random.Generator) -> SynthTrial:
    """One synthetic trial: recording (markers + IMU with sensor errors), ground truth and event times.

    Parameters
    ----------
    subject : a Table I row (``obstacle_phase.config.SubjectConfig`` or anything with ``id``,
        ``height_cm`` and ``leg_length_mm``).
    trial : the trial's name (``trial_001`` ...).
    cfg : generator config; rng : the trial's generator (``stage_rng(seed, "synth", subject, index)``).

    Returns
    -------
    :class:`SynthTrial`. ``recording.markers``: (F, 6, 3) mm at ``cfg.mocap_rate_hz`` on the mocap clock
    (x walking direction, y lateral to the left, z up), NaN in occlusion gaps; ``recording.imu``: samples at
    ``cfg.imu_rate_hz`` on the IMU's clock (``meta.imu_clock_offset_s = imu_time - mocap_time``), on the
    right lateral malleolus. ``truth`` (F rows): :data:`TRUTH_COLUMNS`; ``events``: :data:`EVENT_KEYS`.
    """
    from obstacle_phase.synth.sensors import imu_samples, marker_frames

    try:
        sim = simulate(subject, cfg, rng)
    except ClearanceError as err:
        raise ClearanceError(f"{subject.id}/{trial}: {err}") from None
    plan, body = sim["plan"], sim["body"]
    t_grid = sim["t_s"]
    n_frames = int(np.floor(t_grid[-1] * cfg.mocap_rate_hz)) + 1
    t_mocap = np.arange(n_frames) / cfg.mocap_rate_hz
    clean, truth_cols = marker_frames(sim, t_mocap, cfg)
    noisy = clean.copy()
    from obstacle_phase.synth.sensors import add_marker_errors

    add_marker_errors(noisy, cfg, rng)
    imu, offset, imu_info = imu_samples(sim, cfg, rng)
    meta = TrialMeta(subject=str(subject.id), trial=trial, leg_length_mm=float(subject.leg_length_mm),
                     obstacle_height_mm=float(plan["height"]), obstacle_length_mm=float(plan["length"]),
                     obstacle_distance_mm=float(plan["dist"]), lead_limb="right",
                     mocap_rate_hz=float(cfg.mocap_rate_hz), imu_rate_hz=float(cfg.imu_rate_hz),
                     imu_clock_offset_s=float(offset), source="synthetic",
                     extra={"generator": "obstacle_phase.synth", "imu_heading_deg": imu_info["heading_deg"]})
    from obstacle_phase.io.recording import MarkerFrames

    rec = Recording(meta=meta, markers=MarkerFrames(t_s=t_mocap, names=list(MARKERS), xyz_mm=noisy), imu=imu)
    truth = pd.DataFrame({"t_s": t_mocap, **truth_cols})[list(TRUTH_COLUMNS)]
    events = _events(sim, cfg)
    summary = sim["summary"]
    params = dict(obstacle_height_mm=plan["height"], obstacle_length_mm=plan["length"],
                  obstacle_distance_mm=plan["dist"], speed_mps=float(plan["speed"]),
                  trail_clearance_target_mm=plan["c_trail"], lead_clearance_target_mm=plan["c_lead"],
                  trail_toe_clearance_mm=summary["trail"]["toe_clearance_mm"],
                  trail_foot_clearance_mm=summary["trail"]["foot_clearance_mm"],
                  lead_toe_clearance_mm=summary["lead"]["toe_clearance_mm"],
                  trail_peak_knee_deg=summary["trail"]["peak_knee_deg"],
                  trail_peak_thigh_deg=summary["trail"]["peak_thigh_deg"],
                  trail_thigh_range_deg=summary["trail"]["thigh_range_deg"],
                  lead_peak_knee_deg=summary["lead"]["peak_knee_deg"],
                  lead_peak_thigh_deg=summary["lead"]["peak_thigh_deg"],
                  trail_swing_s=summary["trail"]["swing_s"], lead_swing_s=summary["lead"]["swing_s"],
                  trail_malleolus_obstacle_mm=summary["trail"]["malleolus_obstacle_mm"],
                  lead_malleolus_obstacle_mm=summary["lead"]["malleolus_obstacle_mm"],
                  trail_foot_box_distance_mm=summary["trail"]["foot_box_distance_mm"],
                  lead_foot_box_distance_mm=summary["lead"]["foot_box_distance_mm"],
                  lead_ankle_peak_mm=float(truth["ankle_height_mm"].max()),
                  pelvis_excursion_mm=_pelvis_excursion_mm(sim),
                  lead_stride_share_of_leg=plan["a_r1"] / body.leg_mm,
                  swings={s.kind: (s.t_off_s, s.t_land_s) for s in plan["swings"]},
                  clean_markers_mm=clean, **imu_info)
    return SynthTrial(recording=rec, truth=truth, events=events, params=params, kinematics=sim)
