# A world drawn by scenario-family --mismatch (dock seed 5): a vehicle_errors section.
step_ms: 2
environment: {water_density_kg_m3: 1000.0, gravity_m_s2: 9.81, surface_pressure_pa: 101325}
optics: {attenuation_per_m: 0.153, backscatter_dn: 78}
current: {mean_m_s: [-0.0153, -0.1744, 0.0], gust_sigma_m_s: 0.0350, gust_period_s: 8.0}
start: {position_m: [14.845, 1.909, 1.043], heading_deg: 24.02}
target:
  geometry: a3-default
  position_m: [20.0, 0.0, 2.0]
  heading_deg: 0
  sway: {translation_m: 0.02, rotation_deg: 3.0, period_s: 5.0}
schedule: []
vehicle_errors:   # the simulated Starbug against its file (scenario-family --mismatch)
  focal_scale: 0.9842
  principal_point_px: [4.05, 0.85]
  distortion: [-0.1182, 0.0, 0.0, 0.0, 0.0]
  mount_deg: [0.385, 1.216, -1.541]
  thrust_gain: [1.167, 1.127, 1.003, 1.149, 0.500]
  gyro_bias_deg_s: [0.194, 0.142, 0.438]
