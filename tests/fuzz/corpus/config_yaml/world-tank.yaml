# The paper's test tank, experiment A (Fig. 4): the target at one end of a 10 m tank, the
# vehicle at the other facing away; the target is removed at 140 s and replaced at 225 s.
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
  geometry: a3-default                       # or geometry_file: ../../data/targets/a3-default.yaml
  position_m: [9.5, 0.0, 1.0]
  heading_deg: 0                             # its face looks south, down the tank
  sway: {translation_m: 0.01, rotation_deg: 2.0, period_s: 6.0}

# Experiment B would add, during the stand-off:
#   - {t_s: 300, action: move, by_m: [-0.5, 0, 0], duration_s: 3}   # 0.5 m to the left
#   - {t_s: 330, action: move, by_m: [1.0, 0, 0], duration_s: 3}    # then right
#   - {t_s: 360, action: move, by_m: [-0.5, 0, 0], duration_s: 3}   # and back
schedule:
  - {t_s: 140, action: remove}
  - {t_s: 225, action: replace}
