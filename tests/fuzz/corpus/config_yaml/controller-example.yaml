# Homing controller configuration: every key, with the defaults of ControllerConfig, for a
# "vectored six" vehicle (four horizontal thrusters at the corners pointing 45 degrees inwards,
# two vertical ones). Units are in the key names; frames: vehicle x forward, y right, z down.
# Loaded by ssl::config::loadControllerYaml (app/config/controller_yaml.hpp); the tests check
# that it equals the configuration of the controller's closed-loop tests.
period_s: 0.05          # nominal step period (20 Hz)
max_dt_s: 0.5           # a longer gap between steps counts as this much
target:
  min_confidence: 0.5   # the tracker's estimate counts as "seen" from this confidence...
  max_age_s: 0.5        # ...and at most this old
  lost_grace_s: 2.0     # ALIGN/HOME ride out an unseen target this long before LOST
search:
  yaw_rate_rad_s: 0.2   # constant spin (> 0 turns right)
  max_yaw_lead_rad: 0.5
  depths_m: [1.0, 2.0, 3.0]
  depth_step: full_turn  # full_turn | timer
  step_period_s: 60.0    # for timer
  pattern: spin          # spin (in place) | expanding_square (timed legs between spins)
  spins_per_stop: 1      # expanding_square: full turns at each stop before the next leg
  leg_s: 10.0            # expanding_square: legs of 1, 1, 2, 2, 3, 3 ... x this
  transit_surge_n: 5.0   # expanding_square: forward force on a leg
  max_legs: 12           # expanding_square: then spin where it is
  give_up_s: 0.0         # SEARCH longer than this -> SAFE (abort_action); 0: never
  hold_position: true    # with a known current: spins hold their place, legs made good over ground
  hold_gain_per_s: 0.2   # ground speed (m/s) per m off the held point...
  hold_speed_m_s: 0.3    # ...at most this
align:
  tolerance_rad: 0.0873  # 5 degrees...
  dwell_s: 1.0           # ...for this long -> HOME
home:
  standoff_m: 2.0        # 0: dock
  max_bearing_for_surge_rad: 0.5
  track_target_depth: true
  depth_offset_m: 0.0
  dock_min_surge_n: 10.0
  dock_blind_range_m: 0.6
  dock_blind_timeout_s: 5.0
  dock_final_range_m: 2.5         # the last stretch: closing speed governed...
  dock_contact_speed_m_s: 0.25    # ...to this (0: off), so the bumper touches gently
  dock_speed_gain_n_per_m: 40.0   # the governor's PI gain (integral time 4 s)
  dock_current_gain_n_per_m: 8.0  # the cross current's sway force, learnt there (0: off)
  dock_blind_use_current: false   # blind: steer on the current observer's dead-reckoning
  axis_sigma_rad: 0.1             # sway onto the target's axis when its normal is this sure (0: off)
  axis_ki_n_per_m_s: 2.0          # the axis offset's integral: a cross current's steady force
  axis_in_dock: false             # the axis law docking too (scenario D docked further off)
docked:
  collision_threshold_adc: 300
  action: press          # press | stop | hold | back_off
  press_surge_n: 1.5     # press: forward force that keeps the bumper on the board
  square_to_board: true  # press: heading square to the board, pressing along its normal
  contact_loss_s: 2.0    # press: no contact this long -> back off (below), LOST, re-approach
  backoff_surge_n: 10.0
  backoff_s: 3.0
lost:
  timeout_s: 10.0
  # Steer back to the dead-reckoned target (the current observer's), crabbing into the
  # current, instead of drifting: to return_range_m from it, over the ground at
  # return_gain_per_s x the range error, at most return_speed_m_s (0: hold, no surge/sway);
  # only while the dead-reckoned position's sigma is below max_position_sigma_m.
  return_range_m: 2.0
  return_speed_m_s: 0.3
  return_gain_per_s: 0.3
  max_position_sigma_m: 2.0
current:                 # the water current's observer (core/control/current_observer.hpp)
  enabled: true
  # The nominal horizontal model, from the thrust to the velocity through the water: masses
  # with added mass (kg), linear (N per m/s) and quadratic (N per (m/s)^2) drag. The defaults
  # are the simulated Starbug's (sim/config/starbug.yaml); put your vehicle's here.
  surge_mass_kg: 28.6
  sway_mass_kg: 52.0
  surge_linear_damping: 6.0
  sway_linear_damping: 25.0
  surge_quadratic_damping: 22.0
  sway_quadratic_damping: 90.0
  current_walk_m_s_sqrt_s: 0.01  # how fast the current may change
  model_walk_m_s_sqrt_s: 0.05    # what the model misses (position random walk)
  position_sigma_m: 0.05         # the tracker's position error: this...
  position_sigma_per_m: 0.03     # ...plus this x range
  initial_sigma_m_s: 0.3         # the current's sigma before a sighting (and its bound)
  max_current_m_s: 1.0
  use_below_sigma_m_s: 0.1       # fed forward (LOST, SEARCH) once its sigma is below this
safe:
  surface_heave_n: 20.0
depth:
  min_depth_m: 0.3
  max_depth_m: 10.0
  ascend_heave_n: 20.0
yaw_pid:                 # rad -> N m
  kp: 8.0
  ki: 0.8
  kd: 6.0
  output_min: -10.0
  output_max: 10.0
  rate_limit_per_s: 40.0
  derivative_filter_s: 0.1
  anti_windup: back_calculation   # none | clamp | back_calculation
  tracking_gain_per_s: 0.0        # 0: ki / kp
  integral_limit: 0.0             # 0: none
  integral_zone: 0.35
  wrap_angle: true
depth_pid:               # m -> N (+ down)
  kp: 40.0
  ki: 4.0
  kd: 40.0
  output_min: -40.0
  output_max: 40.0
  rate_limit_per_s: 100.0
  derivative_filter_s: 0.15
  integral_zone: 0.3
surge_pid:               # range error m -> N
  kp: 20.0
  ki: 1.0
  kd: 30.0
  output_min: -30.0
  output_max: 30.0
  rate_limit_per_s: 60.0
  derivative_filter_s: 0.2
  integral_limit: 10.0
  integral_zone: 0.3
sway_pid:                # lateral offset m -> N
  kp: 10.0
  kd: 20.0
  output_min: -15.0
  output_max: 15.0
  rate_limit_per_s: 40.0
  derivative_filter_s: 0.2
allocation:
  thrusters:             # position of the thruster, direction of its thrust at command +1
    - {position_m: [0.3, 0.2, 0.0], direction: [1, -1, 0], max_thrust_n: 25.0}
    - {position_m: [0.3, -0.2, 0.0], direction: [1, 1, 0], max_thrust_n: 25.0}
    - {position_m: [-0.3, 0.2, 0.0], direction: [1, 1, 0], max_thrust_n: 25.0}
    - {position_m: [-0.3, -0.2, 0.0], direction: [1, -1, 0], max_thrust_n: 25.0}
    - {position_m: [0.0, 0.2, 0.0], direction: [0, 0, 1], max_thrust_n: 25.0}
    - {position_m: [0.0, -0.2, 0.0], direction: [0, 0, 1], max_thrust_n: 25.0}
  weights: [1, 1, 1, 1, 1, 1]
  axis_priority: {surge: 2, sway: 2, heave: 1, roll: 0, pitch: 0, yaw: 0}
failsafe:
  imu_timeout_s: 0.5
  depth_timeout_s: 1.0
  camera_timeout_s: 1.0
  switch_timeout_s: 1.0  # kill switch and leak sensor inputs
  max_depth_m: 20.0
  depth_hysteresis_m: 0.5
  mission_time_limit_s: 0.0  # 0: none
  mission_time_action: surface   # stop | surface
  sensor_silent_action: stop
  latch_sensor_silence: true
  abort_action: surface
  can_recovery_s: 1.0
