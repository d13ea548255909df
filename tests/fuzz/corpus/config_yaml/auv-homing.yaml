# auv-homing on the simulator: the README's main job (`auv-homing --config config/auv-homing.yaml`)
# and the desktop default. The paper's experiment A in its test tank (sim/config/tank.yaml) with
# a Starbug-like vehicle (sim/config/starbug.yaml). Loaded by ssl::config::loadServiceConfig
# (app/config/service_config.hpp); relative paths are relative to this file's folder.
# With hal: sim the service is configured as on the vehicle: its camera calibration, mount and
# thruster allocation are the ones below (the Starbug's nominal values, sim/config/starbug.yaml),
# not read from the simulator, so a world whose vehicle differs (a world file's vehicle_errors,
# another vehicle file) tests a wrong calibration; auv-homing warns at start-up about every
# value that differs from the simulated vehicle's. Left out, the camera model and mount and
# the allocation default to the vehicle file's; the target, when not given, is the world's.
hal: sim

sim:
  vehicle: ../sim/config/starbug.yaml
  world: ../sim/config/tank.yaml
  seed: 1
  realtime: true          # false: lock-step, deterministic, as fast as the CPU allows
  duration_s: 0           # 0: until SIGINT / SIGTERM

# The Starbug's nominal camera (sim/config/starbug.yaml camera: 500 px focal length, principal
# point at the centre, no distortion), as a calibration would give it.
camera:
  calibration: ../data/cameras/default-640x480.yaml   # ROS camera_info, 640x480 (the simulated size)
  extrinsics:
    translation_m: [0.60, 0.0, -0.05]  # optical centre in the vehicle frame (x fwd, y right, z down)
    mount_rpy_deg: [0.0, 0.0, 0.0]     # relative to looking straight ahead, upright

# target: default         # or a target file; absent with hal: sim: the world's target

vision:
  full_frame_every: 10    # a full-frame search at least every 10th frame (the paper's)
  roi_size_px: 100        # else 100x100 ROIs around the predicted landmarks...
  roi_radius_scale: 3.0   # ...grown to 3 x the predicted radius for close patterns
  min_confidence_for_roi: 0.3  # below this tracker confidence: full frames
  arithmetic: float       # the detector's sums: float | int16 | auto (int16 for 8-bit frames); the
                          # same landmarks either way, float's detection in 0.55-0.75 of int16's time
                          # (docs/measurements.md, float and int16 kernels). The vehicle runs float too
  helper_threads: 0       # threads sharing a full frame's search with vision (0: none; needs a free core)

can:
  node_id: 1              # ours; the simulated nodes are 10 (AHRS), 11 (pressure), 12 (ADC), 20+ (ESCs)
  imu: {node_id: 10}
  depth: {node_id: 11, water_density_kg_m3: 1000.0, gravity_m_s2: 9.81}   # the tank: fresh water
  collision: {node_id: 12}

# A desktop: the normal scheduler, no locked memory (an unprivileged user gets neither).
threads:
  lock_memory: false
  require_rt: false
  vision: {sched: other}
  vision_helper: {sched: other}
  tracker: {sched: other}
  control: {sched: other}
  can: {sched: other}
  telemetry: {sched: other}

tracker:
  num_particles: 1000
  seed: 1

controller:               # app/config/controller_yaml.hpp
  period_s: 0.05          # 20 Hz
  search: {yaw_rate_rad_s: 0.2, depths_m: [1.0]}
  home:
    standoff_m: 2.0         # the paper's experiment A
    # The simulated Starbug's tuning (docs/measurements.md, Closed-loop scenarios; the tests use
    # the same values, tests/scenarios/scenario_runner.cpp applyStarbugTuning):
    dock_min_surge_n: 5.0   # 10 N pitches the hull past the camera's view (Munk moment)
    dock_blind_range_m: 1.1 # the patterns leave the view ~0.45 m from the board
    # On the target's axis: sway to the line through the target along its face normal once the
    # tracker knows the normal within 0.1 rad (full weight at half that), so the stand-off holds
    # the viewing angle and the dock arrives square; the integral holds it in a cross current.
    axis_sigma_rad: 0.1
    axis_ki_n_per_m_s: 2.0
    axis_in_dock: false     # docking on it: scenario D seed 3 touched 0.151 m off (0.079 without)
  surge_pid: {output_min: -8.0, output_max: 8.0}   # ~0.47 m/s: faster pitches it nose-up
  yaw_pid: {kp: 20.0, ki: 2.0, kd: 12.0}           # stiff against current and Munk yaw moment
  # Keep the bumper on the board; square_to_board: heading square to the board's normal (from
  # the approach), pressing along it (the held heading's error slid the nose along the board).
  docked: {collision_threshold_adc: 300, action: press, square_to_board: true}
  # The current observer's model: the simulated Starbug's nominal values (sim/config/starbug.yaml,
  # mass + added mass, linear and quadratic drag), kept here so the service reads its own
  # configuration, not the simulator's (LOST and SEARCH use the estimated current).
  current: {surge_mass_kg: 28.6, sway_mass_kg: 52.0, surge_linear_damping: 6.0,
            sway_linear_damping: 25.0, surge_quadratic_damping: 22.0, sway_quadratic_damping: 90.0}
  failsafe:
    esc_timeout_s: 1.0     # the simulated ESCs report esc.Status at 10 Hz
    # Stuck depth sensor: reading within 2 cm for 3 s while the heave demand stays above half
    # its limit one way -> SAFE (depth_stuck, latched); 0 s: not watched.
    depth_stuck_s: 3.0
    depth_stuck_epsilon_m: 0.02
    depth_stuck_min_demand: 0.5
    # Control loop starved: 5 periods in a row without a step -> SAFE (deadline_misses).
    max_missed_deadlines: 5
  allocation:
    thrusters:             # the Starbug's nominal thrusters (sim/config/starbug.yaml), in ESC order
      - {position_m: [-0.45, -0.18, 0.0], direction: [1, 0, 0], max_thrust_n: 20.0}  # surge port
      - {position_m: [-0.45, 0.18, 0.0], direction: [1, 0, 0], max_thrust_n: 20.0}   # surge stbd
      - {position_m: [0.0, -0.22, 0.0], direction: [0, 0, 1], max_thrust_n: 20.0}    # heave port
      - {position_m: [0.0, 0.22, 0.0], direction: [0, 0, 1], max_thrust_n: 20.0}     # heave stbd
      - {position_m: [0.05, 0.0, 0.0], direction: [0, 1, 0], max_thrust_n: 10.0}     # sway

telemetry:
  path: ../build/auv-homing-telemetry.csv   # plot: scripts/plot-telemetry.py FILE OUTDIR
  rate_hz: 20
