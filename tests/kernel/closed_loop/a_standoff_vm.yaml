# Scenario A, the VM's short version (tests/kernel/closed_loop_kernel_test.cpp): the vehicle
# 2.5 m from the target, facing away, so the service searches (a half turn at 0.2 rad/s),
# aligns, homes and holds the 2 m stand-off, all through sim-bridge and the real interfaces.
# a_standoff_short.yaml starts 9 m away: the VM's half-resolution camera (320x240, 250 px
# focal length) finds the target to about 4.1-4.3 m, and the spin drifts the vehicle about 1 m
# back (from 3.5 m it saw the target at 4.25 m, lost it and searched again in one run of three;
# from 4.5 m it never saw it in 60 s).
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
  position_m: [7.0, 0.3, 1.0]
  heading_deg: 180                           # facing away from the target

target:
  geometry: a3-default
  position_m: [9.5, 0.0, 1.0]
  heading_deg: 0                             # its face looks south, down the tank
  sway: {translation_m: 0.01, rotation_deg: 2.0, period_s: 6.0}

schedule: []
