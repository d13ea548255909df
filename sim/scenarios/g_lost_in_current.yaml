# Scenario G (issue 16, the current observer): the stand-off in a 0.25 m/s diagonal current
# with gusts, the target removed for 35 s (LOST, then SEARCH) and put back. Without the
# current in LOST and SEARCH the vehicle is carried ~9 m downstream and must find the
# target again from there; with it, LOST holds the return point and SEARCH spins in place.
# A measurement world (docs/measurements.md, The water current), not one of the tests.
# World frame NED (x north, y east, z down, origin at the surface).
# Loaded by ssl::sim_io::loadWorldYaml (app/sim_io/sim_yaml.hpp).
step_ms: 2

environment: {water_density_kg_m3: 1000.0, gravity_m_s2: 9.81, surface_pressure_pa: 101325}

optics:
  attenuation_per_m: 0.15
  backscatter_dn: 75

current:
  mean_m_s: [-0.177, 0.177, 0.0]             # 0.25 m/s towards the south-east
  gust_sigma_m_s: 0.05
  gust_period_s: 8.0

start:
  position_m: [3.5, 0.0, 1.0]
  heading_deg: 0                             # facing the target, 6 m away

target:
  geometry: a3-default
  position_m: [9.5, 0.0, 1.0]
  heading_deg: 0                             # its face looks south
  sway: {translation_m: 0.02, rotation_deg: 3.0, period_s: 5.0}

schedule:
  - {t_s: 45, action: remove}
  - {t_s: 80, action: replace}
