# auv-homing on the simulator: the README's main job (`auv-homing --config config/auv-homing.yaml`)
# and the desktop default. The paper's experiment A in its test tank (sim/config/tank.yaml) with
# a Starbug-like vehicle (sim/config/starbug.yaml). Loaded by ssl::config::loadServiceConfig
# (app/config/service_config.hpp); relative paths are relative to this file's folder.
# With hal: sim, what the simulator defines is taken from it unless given here: the camera
# model and mount, the target, the thrusters' allocation matrix.
hal: sim

sim:
  vehicle: ../sim/config/starbug.yaml
  world: ../sim/config/tank.yaml
  seed: 1
  realtime: true          # false: lock-step, deterministic, as fast as the CPU allows
  duration_s: 0           # 0: until SIGINT / SIGTERM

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

can:
  node_id: 1              # ours; the simulated nodes are 10 (AHRS), 11 (pressure), 12 (ADC), 20+ (ESCs)
  imu: {node_id: 10}
  depth: {node_id: 11, water_density_kg_m3: 1000.0}   # the tank is fresh water
  collision: {node_id: 12}

# A desktop: the normal scheduler, no locked memory (an unprivileged user gets neither).
threads:
  lock_memory: false
  require_rt: false
  vision: {sched: other}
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
  home: {standoff_m: 2.0, axis_sigma_rad: 0.1, axis_ki_n_per_m_s: 2.0}   # the paper's experiment A
  docked: {collision_threshold_adc: 300, square_to_board: true}
  current: {surge_mass_kg: 28.6, sway_mass_kg: 52.0, surge_linear_damping: 6.0,
            sway_linear_damping: 25.0, surge_quadratic_damping: 22.0, sway_quadratic_damping: 90.0}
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
