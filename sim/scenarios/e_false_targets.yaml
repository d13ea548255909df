# Scenario E: false targets in the scene, never homed on. The vehicle starts mid-tank facing
# away from the target; its search spin sweeps past two single self-similar circles (one
# landmark each, the size of the target's large pattern: to the detector, a target seen with
# its large pattern only) and a ring-like texture (concentric rings of constant width), each
# on its own white sheet 2-3 m away, before it finds the real target 5.5 m away. The state
# must never be HOME (or DOCKED) on a distractor; it must home on the target.
# World frame NED (x north, y east, z down, origin at the surface). An object with heading h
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
  position_m: [4.0, 0.0, 1.0]
  heading_deg: 180                           # facing away from the target

target:
  geometry: a3-default
  position_m: [9.5, 0.0, 1.0]
  heading_deg: 0                             # its face looks south, down the tank
  sway: {translation_m: 0.01, rotation_deg: 2.0, period_s: 6.0}

schedule: []

# The search turns right (south, west, north, east): the ring on the west wall, then a circle
# at the near end, then the target, then a circle on the east wall.
distractors:
  - {kind: single_circle, position_m: [1.5, 0.6, 1.0], heading_deg: 180, radius_m: 0.10}
  - {kind: ring_texture, position_m: [4.0, -2.0, 1.0], heading_deg: -90, radius_m: 0.12}
  - {kind: single_circle, position_m: [6.0, 2.0, 1.0], heading_deg: 90, radius_m: 0.10}
