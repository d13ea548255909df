# Soak world (tests/soak, soak-run): the test tank with the vehicle 4 m from the target, facing
# it, in a light current along the line of sight with gusts (across it, the stand-off hold
# slides round the target and a drifting SEARCH ends up beside its printed face), the target
# swaying on its mooring. soak-run appends the
# schedule that keeps the service busy, one 120 s cycle after another for the whole run: the
# target drifts 0.4 m right (10 s) at +20 s, is taken out at +50 s for 15 s (longer than
# controller.lost.timeout_s, 10 s: LOST -> SEARCH, then reacquired once it is back), drifts
# back 0.4 m left at +95 s.
# World frame NED (x north, y east, z down, origin at the surface).
# Loaded by ssl::sim_io::loadWorldYaml (app/sim_io/sim_yaml.hpp).
step_ms: 2

environment: {water_density_kg_m3: 1000.0, gravity_m_s2: 9.81, surface_pressure_pa: 101325}

optics:                                      # clear pool water
  attenuation_per_m: 0.10
  backscatter_dn: 60

current:
  mean_m_s: [-0.03, 0.0, 0.0]                # 3 cm/s from the target towards the vehicle
  gust_sigma_m_s: 0.01
  gust_period_s: 8.0

start:
  position_m: [5.5, 0.0, 1.0]
  heading_deg: 0                             # facing the target, 4 m away

target:
  geometry: a3-default
  position_m: [9.5, 0.0, 1.0]
  heading_deg: 0                             # its face looks south, down the tank
  sway: {translation_m: 0.02, rotation_deg: 3.0, period_s: 5.0}

schedule: []                                 # soak-run appends its cycles
