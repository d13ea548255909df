# Scenario C, the paper's experiment C (Fig. 6): stand-off 0, the vehicle docks; contact is
# the frontal collision sensor's ADC value above 300, and the nose must then be within 0.1 m
# of the target's centre. A shorter variant of the paper's run (their contact came at 511 s,
# after the search): the vehicle starts 4 m from the target, 0.4 m to the side and 0.2 m
# shallower, heading 10 degrees off, so it turns, aligns and approaches.
# World frame NED (x north, y east, z down, origin at the surface). A target with heading h
# shows its printed face to a vehicle with the same heading in front of it.
# Loaded by ssl::sim_io::loadWorldYaml (app/sim_io/sim_yaml.hpp).
step_ms: 2

environment: {water_density_kg_m3: 1000.0, gravity_m_s2: 9.81, surface_pressure_pa: 101325}

optics:                                      # clear pool water
  attenuation_per_m: 0.10
  backscatter_dn: 60

current:
  mean_m_s: [0.0, 0.0, 0.0]
  gust_sigma_m_s: 0.0
  gust_period_s: 8.0

start:
  position_m: [5.5, -0.4, 0.8]
  heading_deg: 10

target:
  geometry: a3-default
  position_m: [9.5, 0.0, 1.0]
  heading_deg: 0                             # its face looks south, down the tank
  sway: {translation_m: 0.01, rotation_deg: 2.0, period_s: 6.0}

schedule: []
