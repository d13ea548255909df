# A small hovering AUV of the paper's Starbug's class: ~1.2 m long, 26 kg, slightly
# positively buoyant, two aft surge thrusters that also give yaw, two vertical thrusters
# (heave and roll), one lateral thruster, a forward camera and a bumper on the nose.
# The values are plausible for such a vehicle, not identified from the real one.
# Frames: body x forward, y right (starboard), z down, origin at the centre of gravity.
# Loaded by ssl::sim_io::loadVehicleYaml (app/sim_io/sim_yaml.hpp).
name: starbug-like

body:
  mass_kg: 26.0
  inertia_kg_m2: [0.6, 3.0, 3.2]             # Ix, Iy, Iz about the CG
  # Magnitudes, in the order (u, v, w, p, q, r).
  added_mass: [2.6, 26.0, 30.0, 0.15, 2.5, 2.2]
  linear_damping: [6.0, 25.0, 25.0, 1.0, 4.0, 3.0]
  quadratic_damping: [22.0, 90.0, 90.0, 1.0, 8.0, 6.0]
  # 26.153 kg of water: 1.5 N positively buoyant, so it floats up if the thrusters stop.
  displaced_volume_m3: 0.026153
  centre_of_buoyancy_m: [0.0, 0.0, -0.03]    # 3 cm above the CG: roll/pitch restoring
  hull_height_m: 0.30

nose_m: [0.62, 0.0, 0.0]                     # tip of the nose, where the bumper sits

# Command in [-1, 1] -> force along `direction` (max_forward_n at +1, max_reverse_n at -1),
# first-order lag time_constant_s. The order here is the order of the thruster commands.
thrusters:
  - {name: surge_port,      position_m: [-0.45, -0.18, 0.0], direction: [1, 0, 0],
     max_forward_n: 20.0, max_reverse_n: 14.0, time_constant_s: 0.12}
  - {name: surge_starboard, position_m: [-0.45, 0.18, 0.0],  direction: [1, 0, 0],
     max_forward_n: 20.0, max_reverse_n: 14.0, time_constant_s: 0.12}
  - {name: heave_port,      position_m: [0.0, -0.22, 0.0],   direction: [0, 0, 1],
     max_forward_n: 20.0, max_reverse_n: 14.0, time_constant_s: 0.12}
  - {name: heave_starboard, position_m: [0.0, 0.22, 0.0],    direction: [0, 0, 1],
     max_forward_n: 20.0, max_reverse_n: 14.0, time_constant_s: 0.12}
  - {name: sway,            position_m: [0.05, 0.0, 0.0],    direction: [0, 1, 0],
     max_forward_n: 10.0, max_reverse_n: 7.0, time_constant_s: 0.10}

imu:                                         # an AHRS at the CG
  rate_hz: 100
  attitude_noise_deg: 0.17
  heading_noise_deg: 0.46
  heading_bias_sigma_deg: 1.15
  gyro_noise_deg_s: 0.17
  gyro_bias_sigma_deg_s: 0.11
  gyro_bias_walk_deg_s_sqrt_s: 0.0057
  gyro_bias_deg_s: [0.0, 0.0, 0.1]
  accel_noise_m_s2: 0.02
  accel_bias_sigma_m_s2: 0.03

depth:                                       # pressure sensor (0.2 mbar resolution)
  rate_hz: 20
  noise_pa: 30
  resolution_pa: 20
  position_m: [-0.20, 0.0, -0.10]

collision:                                   # bumper on the nose, read by an ADC
  rate_hz: 50
  baseline_adc: 20
  noise_adc: 4
  full_scale_adc: 1023
  travel_m: 0.03                             # the reading crosses 300 at 2.2 cm
  bumper_stiffness_n_m: 30
  hull_stiffness_n_m: 3000
  contact_damping_n_s_m: 150
  board_margin_m: 0.05

camera:                                      # forward camera; OpenCV frame (x right, y down, z forward)
  intrinsics: {width: 640, height: 480, fx: 500.0, fy: 500.0, cx: 319.5, cy: 239.5}
  position_m: [0.60, 0.0, -0.05]
  heading_deg: 0.0
  pitch_deg: 0.0
  roll_deg: 0.0
  fps: 20
  supersample: 2                             # see docs/architecture.md, Simulator
  paper_dn: 230
  ink_dn: 25
  background_dn: 60
  spot_falloff: 0.5                          # the vehicle's lights: corners at half
  blur_sigma_px: 0.7
  noise_sigma_dn: 2.0
  distortion: [-0.05, 0.0, 0.0, 0.0, 0.0]
