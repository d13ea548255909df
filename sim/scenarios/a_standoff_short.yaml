# Scenario A, short (the CI variant of a_standoff.yaml): the paper's experiment A (Fig. 4) with
# the target removed at 110 s and replaced at 140 s instead of 140 s and 225 s (the search and
# the hold need less time than the paper's run: first HOME at 30-60 s). The target at one
# end of a 10 m tank, the vehicle at the other facing away. Search, acquire, hold the 2 m
# stand-off (sim/scenarios/scenarios.yaml gives the service's stand-off and the duration);
# the target is removed (search resumes) and replaced (reacquired, held).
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
  position_m: [0.5, 0.0, 1.0]
  heading_deg: 180                           # facing away from the target

target:
  geometry: a3-default
  position_m: [9.5, 0.0, 1.0]
  heading_deg: 0                             # its face looks south, down the tank
  sway: {translation_m: 0.01, rotation_deg: 2.0, period_s: 6.0}

schedule:
  - {t_s: 110, action: remove}
  - {t_s: 140, action: replace}
