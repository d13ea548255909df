# auv-homing on the vehicle (hal: linux): V4L2 camera, SocketCAN (DroneCAN), libgpiod lines,
# SCHED_FIFO threads. Installed as /etc/auv-homing/auv-homing.yaml, its sample paths then
# pointing into /usr/share/auv-homing/. Loaded by ssl::config::loadServiceConfig
# (app/config/service_config.hpp); relative paths are relative to this file's folder.
# Check it with `auv-homing --config FILE --check-config`.
hal: linux

camera:
  device: /dev/video0
  # bus_info: usb-0000:01:00.0-1.2   # wins over device: stable across replugs (v4l2-ctl -D)
  width: 640
  height: 480
  frame_rate_hz: 20
  pixel_format: [GREY, YUYV, MJPEG]  # best first: GREY costs nothing, YUYV a copy, MJPEG a decode
  buffer_count: 4
  # exposure_100us: 80               # manual exposure (100 us units); absent: the camera's auto
  # gain: 16
  calibration: ../data/cameras/default-640x480.yaml   # ROS camera_info; its size must be 640x480
  extrinsics:
    translation_m: [0.60, 0.0, -0.05]  # optical centre in the vehicle frame (x fwd, y right, z down)
    mount_rpy_deg: [0.0, 0.0, 0.0]     # relative to looking straight ahead, upright

target: ../data/targets/a3-default.yaml   # or: default (the same A3 target)

vision:
  full_frame_every: 10
  roi_size_px: 100
  roi_radius_scale: 3.0
  min_confidence_for_roi: 0.3
  arithmetic: float        # the detector's sums: float | int16 | auto (int16 for the camera's 8-bit
                           # frames); the same landmarks either way. float: its whole detection took
                           # 0.55-0.75 of int16's time on x86, 0.67 with the 4-lane build NEON shares
                           # (docs/measurements.md); not yet measured on the board: compare with int16
  helper_threads: 1        # a full frame's search split with one more thread (threads.vision_helper);
                           # not yet measured on the board: compare with 0 (auv-homing's summary)

can:
  interface: can0          # bring it up with restart-ms set: ip link set can0 up type can
                           # bitrate 1000000 restart-ms 100 (the service has no CAP_NET_ADMIN)
  node_id: 1               # ours, 1..125
  heartbeat_ms: 500
  receive_buffer_bytes: 0  # 0: the kernel's default (~1000 frames)
  bus_off_restart_ms: 200
  # DroneCAN param.ExecuteOpcode SAVE writes the live-tuned parameters (param.GetSet) here;
  # start-up reads them back over the controller section below, within the ranges it allows
  # (core/control/tunable_param.hpp). The unit's StateDirectory; "" or absent: SAVE refused.
  params_file: /var/lib/auv-homing/params.yaml
  thrusters:
    count: 5               # = controller.allocation (ESC indices 0..4)
    rate_hz: 100
    send_on_new_setpoint: true  # a new demand goes out at once; the 100 Hz slots are the keep-alive
    priority: 8
    setpoint_timeout_ms: 200   # zero thrust if the controller stalls this long
    limit: [1.0, 1.0, 1.0, 1.0, 0.8]
    reversed: [false, false, false, true, false]
    status_check: {period_ms: 100, timeout_ms: 500, lag_factor: 1.5}
  imu:
    node_id: 10            # 0: accept any node
    use_solution: true     # ahrs.Solution
    use_raw_imu: false
    check: {period_ms: 10, timeout_ms: 100, lag_factor: 1.5}
  depth:
    node_id: 11
    water_density_kg_m3: 1025.0    # sea water (fresh: ~997)
    surface_pressure_pa: 101325.0  # re-zeroed at the surface at start-up
    gravity_m_s2: 9.80665
    min_pressure_pa: 50000.0
    max_pressure_pa: 3000000.0
    check: {period_ms: 100, timeout_ms: 500}
  collision:
    node_id: 12
    key: col               # debug.KeyValue key
    contact_v: 1.0
    release_v: 0.8
    counts_per_volt: 310.0  # 10-bit ADC on 3.3 V: the controller's threshold is in counts
    check: {period_ms: 20, timeout_ms: 100}

gpio:                      # gpioinfo lists the chips and lines; a line is a name or an offset
  kill_switch: {chip: gpiochip0, line: 17, active_low: true, bias: pull_up, debounce_ms: 20,
                kill_when_active: true, latching: true}
  leak: {chip: gpiochip0, line: 27, active_low: false, bias: pull_down, debounce_ms: 50}
  lights: {chip: gpiochip0, line: 22, initial_on: false}
  status_led: {chip: gpiochip0, line: 23, blink_on_ms: 250, blink_off_ms: 750}

# SCHED_FIFO priorities (the unit gives LimitRTPRIO=90): the CAN thread above the controller
# (sensor input and thruster output are short and latency-bound), the controller above the
# tracker and the vision (long, compute-bound). CPUs for a 4-core computer.
threads:
  lock_memory: true        # mlockall (the unit gives LimitMEMLOCK=infinity)
  require_rt: true         # on the vehicle a missing RT set-up is a configuration error: refuse
  can: {sched: fifo, priority: 80, cpu: 1}
  control: {sched: fifo, priority: 75, cpu: 1}
  tracker: {sched: fifo, priority: 60, cpu: 3}
  vision: {sched: fifo, priority: 50, cpu: 2}
  # On the tracker's core: the tracker waits for the frame the helper works on.
  vision_helper: {sched: fifo, priority: 50, cpu: 3}
  telemetry: {sched: other, cpu: -1}

tracker:
  num_particles: 1000
  seed: 1

controller:                # app/config/controller_yaml.hpp (data/config/controller-example.yaml)
  period_s: 0.05
  target: {min_confidence: 0.5, max_age_s: 0.5, lost_grace_s: 2.0}
  # Open water: spin through the three depths at each stop, then an expanding square of
  # 20 s legs; after 20 min without the target, give up (failsafe.abort_action: surface).
  search: {yaw_rate_rad_s: 0.2, depths_m: [1.0, 2.0, 3.0], depth_step: full_turn,
           pattern: expanding_square, spins_per_stop: 3, leg_s: 20.0, transit_surge_n: 5.0,
           max_legs: 12, give_up_s: 1200.0}
  align: {tolerance_rad: 0.0873, dwell_s: 1.0}
  # 0: dock. axis_sigma_rad: sway onto the target's axis once its face normal is known within
  # 0.1 rad, so the stand-off holds the viewing angle and a dock arrives square to the board.
  home: {standoff_m: 2.0, axis_sigma_rad: 0.1, axis_ki_n_per_m_s: 2.0}
  # square_to_board: the press along the board's normal, the heading square to it.
  docked: {collision_threshold_adc: 300, action: press, press_surge_n: 1.5, contact_loss_s: 2.0,
           square_to_board: true}
  # LOST steers back to the dead-reckoned target (the current observer's), to 2 m from it,
  # crabbing into the current, instead of drifting away (issue 16: 8-16 m in 0.2-0.35 m/s).
  lost: {timeout_s: 10.0, return_range_m: 2.0, return_speed_m_s: 0.3}
  # The current observer's nominal model of THIS vehicle (mass with added mass, linear and
  # quadratic drag, surge and sway): the values here are the simulated Starbug's
  # (sim/config/starbug.yaml), a starting point. Identify them on the vehicle (a step in surge
  # and in sway, the terminal speeds): a 20% error in drag shows as a current along the
  # direction of motion. enabled: false turns off its use in LOST and SEARCH.
  current: {enabled: true, surge_mass_kg: 28.6, sway_mass_kg: 52.0, surge_linear_damping: 6.0,
            sway_linear_damping: 25.0, surge_quadratic_damping: 22.0, sway_quadratic_damping: 90.0}
  depth: {min_depth_m: 0.3, max_depth_m: 10.0}
  allocation:
    thrusters:             # the vehicle's thruster geometry, in ESC order
      - {position_m: [-0.45, -0.18, 0.0], direction: [1, 0, 0], max_thrust_n: 20.0}  # surge port
      - {position_m: [-0.45, 0.18, 0.0], direction: [1, 0, 0], max_thrust_n: 20.0}   # surge stbd
      - {position_m: [0.0, -0.22, 0.0], direction: [0, 0, 1], max_thrust_n: 20.0}    # heave port
      - {position_m: [0.0, 0.22, 0.0], direction: [0, 0, 1], max_thrust_n: 20.0}     # heave stbd
      - {position_m: [0.05, 0.0, 0.0], direction: [0, 1, 0], max_thrust_n: 10.0}     # sway
  failsafe:
    imu_timeout_s: 0.5
    depth_timeout_s: 1.0
    camera_timeout_s: 1.0
    switch_timeout_s: 1.0
    esc_timeout_s: 1.0     # every ESC reports esc.Status (10 Hz here); 0 if yours do not
    max_depth_m: 20.0
    mission_time_limit_s: 1800.0
    mission_time_action: surface
    sensor_silent_action: stop
    # A stuck depth sensor: the reading within depth_stuck_epsilon_m for depth_stuck_s while
    # the heave demand stays above depth_stuck_min_demand x the depth_pid limit, one way
    # (still water at the set-point repeats values with a small demand: no trip). SAFE with
    # sensor_silent_action, latched. 0 s: not watched.
    depth_stuck_s: 3.0
    depth_stuck_epsilon_m: 0.02
    depth_stuck_min_demand: 0.5
    # The control loop starved of CPU: this many 50 ms periods in a row without a step ->
    # SAFE (deadline_misses; latched like a silent sensor). Meanwhile the thrusters already
    # get zero from the CAN thread (can.thrusters.setpoint_timeout_ms, 200 ms) or, if it is
    # starved too, stop on the ESCs' own command timeout. 0: not watched.
    max_missed_deadlines: 5

telemetry:
  path: /var/log/auv-homing/telemetry-%Y%m%d-%H%M%S.csv   # UTC start time: a restart keeps the last log
  rate_hz: 20
