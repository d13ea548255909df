# Scenario D (beyond the paper, whose reef trial could not dock in current): dock, as in C,
# in a 0.2 m/s cross current (east, pushing the vehicle to its right as it faces the target)
# in turbid water (attenuation 0.3 /m, a brighter veiling light). Contact: ADC above 300,
# nose within 0.1 m of the target's centre. The vehicle starts 4 m from the target, facing it.
# World frame NED (x north, y east, z down, origin at the surface). A target with heading h
# shows its printed face to a vehicle with the same heading in front of it.
# Loaded by ssl::sim_io::loadWorldYaml (app/sim_io/sim_yaml.hpp).
step_ms: 2

environment: {water_density_kg_m3: 1000.0, gravity_m_s2: 9.81, surface_pressure_pa: 101325}

optics:                                      # turbid water
  attenuation_per_m: 0.30
  backscatter_dn: 90

current:
  mean_m_s: [0.0, 0.2, 0.0]                  # across the vehicle's path to the target
  gust_sigma_m_s: 0.0
  gust_period_s: 8.0

start:
  position_m: [5.5, 0.0, 1.0]
  heading_deg: 0                             # facing the target, 4 m away

target:
  geometry: a3-default
  position_m: [9.5, 0.0, 1.0]
  heading_deg: 0                             # its face looks south, down the tank
  sway: {translation_m: 0.02, rotation_deg: 3.0, period_s: 5.0}   # moored in the current

schedule: []
