"""Every noise and walking parameter of the simulator, in one place to tune.

The defaults give inputs like the paper's "input" maps (section V): the best landmark
samples are off by about 2 m at the 90th percentile and a few degrees in orientation,
hallways skew after turns and room traces come out smaller than their rooms.

The errors are structured, as in a real crowdsourced map. Walks enter the map through
two or three entrances where they get a good fix; every other walk is placed by matching
it to the landmarks mapped so far, so the map stays in the frame of its early walks and
keeps their turn errors. Those come from each walk's random turn errors and from a
gyroscope scale error shared by all walks (one phone model under-reading every turn by a
couple of percent), so a hallway reached after a turn comes out rotated about the turn by
a degree or a few, with its landmarks and the rooms off it (paper, section IV-B).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class NoiseModel:
    """Walker, inertial (PDR), sighting and particle-filter parameters.

    Angles are in degrees here (easier to read and tune); the code converts them.
    """

    # --- how people walk (the truth) ---
    #: Mean step length of a walker (m).
    step_length_m: float = 0.7
    #: Spread of the mean step length between walkers (m).
    step_length_user_sd: float = 0.05
    #: Step-to-step variation of a walker's true step (m).
    step_length_step_sd: float = 0.04
    #: Sideways offset of a hallway walk from the centreline (m), and its cap.
    lateral_offset_sd: float = 0.25
    lateral_offset_max: float = 0.5
    #: Hallway walks continue until every hallway piece is walked this often each way.
    hallway_passes: int = 2
    #: Hallway walk length, uniform in this range (m); walks also stop at dead ends.
    walk_length_m: tuple[float, float] = (25.0, 70.0)
    #: Room walks keep this far from the walls, uniform per room (m).
    room_inset_m: tuple[float, float] = (0.3, 0.6)
    #: Chance that a room corner is blocked by furniture, and the furniture's size (m).
    corner_obstacle_prob: float = 0.5
    corner_obstacle_m: tuple[float, float] = (0.6, 2.2)
    #: Chance per long wall (> 4 m) of a desk along it; its length and depth (m).
    wall_obstacle_prob: float = 0.3
    wall_obstacle_len_m: tuple[float, float] = (1.2, 3.5)
    wall_obstacle_depth_m: tuple[float, float] = (0.4, 1.2)

    # --- pedestrian dead reckoning errors ---
    #: Per-walk step-length scale error (fraction) and per-step length noise (m).
    pdr_scale_sd: float = 0.02
    pdr_step_sd: float = 0.05
    #: Gyroscope bias at the start of a walk (deg/step) and its random walk (deg/step/step).
    gyro_bias_sd: float = 0.015
    gyro_bias_walk_sd: float = 0.0005
    #: Gyroscope white noise integrated into heading (deg/step).
    gyro_white_sd: float = 0.1
    #: Gyroscope scale error (fraction of every turn's angle), per walk.
    gyro_scale_sd: float = 0.01
    #: Gyroscope scale error shared by every walk of a simulation (the phone model: its
    #: mean, negative = turns under-read, and the spread of the draw per simulation).
    gyro_scale_shared: float = -0.02
    gyro_scale_shared_sd: float = 0.01
    #: Heading error per 90 degrees of turning (deg), and the occasional bad turn.
    turn_error_sd: float = 1.0
    turn_outlier_prob: float = 0.1
    turn_outlier_sd: float = 4.0
    #: A step whose true heading changes more than this is a turn (deg).
    turn_threshold: float = 20.0
    #: Hand swing: an oscillating, non-accumulating heading error (deg; period in steps).
    swing_amp: float = 5.0
    swing_period_steps: tuple[float, float] = (2.0, 8.0)
    swing_white_sd: float = 1.0

    # --- landmark sightings ---
    #: A hallway walker sees a landmark passing within this distance (m).
    sight_range_m: float = 3.5
    #: Relative position noise: base (m) plus growth per metre of range.
    sight_pos_sd: float = 0.2
    sight_pos_sd_per_m: float = 0.05
    #: Wall orientation noise relative to the walking heading (deg).
    sight_phi_sd: float = 2.0
    #: Wall length noise: relative and absolute (m).
    sight_wall_rel_sd: float = 0.1
    sight_wall_abs_sd: float = 0.3
    #: Compass noise (deg); only used to tell a wall's two sides apart.
    compass_sd: float = 15.0

    # --- the particle filter's motion model ---
    #: Per-particle step-length scale spread (fraction) and per-step length noise (m).
    pf_scale_sd: float = 0.03
    pf_step_sd: float = 0.05
    #: Per-particle heading bias (deg/step), heading random walk (deg/step), turn noise (deg).
    pf_bias_sd: float = 0.01
    pf_heading_sd: float = 0.15
    pf_turn_sd: float = 2.5
    #: Extra spread in the re-sighting likelihood (position m, orientation deg): tempers the
    #: weights so that one re-sighting does not collapse the particle set onto a few maps.
    pf_lik_pos_sd: float = 1.0
    pf_lik_phi_sd: float = 3.0
    #: After resampling, copies of a particle redraw their landmarks from the landmark's
    #: posterior, with this fraction of its standard deviation (0: plain copies).
    pf_roughen: float = 1.0
    #: Resample when the effective sample size falls below this fraction of M.
    pf_ess_fraction: float = 0.5
    #: The particles' spread around a hallway walk's start fix: position (m), heading (deg).
    prior_pos_sd: float = 0.5
    prior_heading_sd: float = 2.0

    # --- how walks are placed in the map ---
    #: Number of entrances (hallway dead ends, or any hallway node on a floor without),
    #: uniform in this range; a walk starting this close (m) to one starts from it.
    entrances: tuple[int, int] = (2, 3)
    entrance_radius_m: float = 3.0
    #: The start fix a walk gets at an entrance (a known door: position m, heading deg).
    entrance_pos_sd: float = 0.3
    entrance_heading_sd: float = 1.0
    #: Any other hallway walk is placed by fitting its dead-reckoned path rigidly to the
    #: landmarks already mapped that it sees; the assumed noise of those matches: position
    #: (m) and wall orientation (deg, hand swing included).
    match_pos_sd: float = 0.7
    match_phi_sd: float = 15.0
    #: ... using the walk's first stretch: the mapped landmarks seen before its first
    #: turn if there are this many distinct ones, else its first this many.
    match_landmarks: int = 4
    #: A walk that sees no mapped landmark and starts at no entrance gets a rough absolute
    #: fix (as from Wi-Fi positioning): position (m) and heading (deg).
    rough_pos_sd: float = 2.0
    rough_heading_sd: float = 5.0
