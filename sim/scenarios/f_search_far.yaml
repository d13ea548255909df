# Scenario F (issue 16): a target beyond the camera's reach from where the search starts. The
# vehicle starts 13 m from the target (the A3 target's large pattern resolves to ~10 m with
# this camera), facing it: a spin in place never finds it; the expanding square's first leg,
# on the heading where the first spin ended, brings it within reach.
# World frame NED (x north, y east, z down, origin at the surface). A target with heading h
# shows its printed face to a vehicle with the same heading in front of it.
# Loaded by ssl::sim_io::loadWorldYaml (app/sim_io/sim_yaml.hpp).
step_ms: 2

environment: {water_density_kg_m3: 1000.0, gravity_m_s2: 9.81, surface_pressure_pa: 101325}

optics:                                      # clear water
  attenuation_per_m: 0.10
  backscatter_dn: 60

current:
  mean_m_s: [0.0, 0.0, 0.0]
  gust_sigma_m_s: 0.0
  gust_period_s: 8.0

start:
  position_m: [0.0, 0.0, 1.0]
  heading_deg: 0                             # facing the target, 13 m away

target:
  geometry: a3-default
  position_m: [13.0, 0.0, 1.0]
  heading_deg: 0
  sway: {translation_m: 0.01, rotation_deg: 2.0, period_s: 6.0}

schedule: []
