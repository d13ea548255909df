# Scenario B, the paper's experiment B (Fig. 5): during the 2 m stand-off the target is moved
# 0.5 m to the left, then to 0.5 m right of where it was, then back, each move over 4 s (a
# diver moving it: up to 0.2-0.4 m/s). The yaw must keep the target within 10 degrees of the
# vehicle's x axis. A shorter variant of the paper's run: the vehicle starts 4 m from the
# target facing it (the search and the approach are scenario A's), so the stand-off is held
# from ~12 s; the moves start at 25 s.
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
  position_m: [5.5, 0.0, 1.0]
  heading_deg: 0                             # facing the target, 4 m away

target:
  geometry: a3-default
  position_m: [9.5, 0.0, 1.0]
  heading_deg: 0                             # its face looks south, down the tank
  sway: {translation_m: 0.01, rotation_deg: 2.0, period_s: 6.0}

# Offsets in the target's frame: x is to the right as the vehicle sees the printed face.
schedule:
  - {t_s: 25, action: move, by_m: [-0.5, 0, 0], duration_s: 4}   # 0.5 m to the left
  - {t_s: 45, action: move, by_m: [1.0, 0, 0], duration_s: 8}    # then 0.5 m right of the start
  - {t_s: 65, action: move, by_m: [-0.5, 0, 0], duration_s: 4}   # and back
