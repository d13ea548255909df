# The closed-loop scenarios (issue 7): for each, its world file (app/sim_io's format, in this
# folder), the service's stand-off (controller.home.standoff_m; 0 = dock) and how long it
# runs; `search:` spin (the default) or expanding_square (controller.search.pattern). The
# vehicle is sim/config/starbug.yaml unless `vehicle:` says otherwise. The pass
# criteria are in tests/scenarios/scenario_test.cpp (and docs/measurements.md, Closed-loop scenarios).
# Loaded by ssl::scenarios::loadScenarioList (tests/scenarios/scenario_runner.hpp).
scenarios:
  a_standoff:            {world: a_standoff.yaml, standoff_m: 2.0, duration_s: 300}
  a_standoff_short:      {world: a_standoff_short.yaml, standoff_m: 2.0, duration_s: 210}
  b_target_moves:        {world: b_target_moves.yaml, standoff_m: 2.0, duration_s: 85}
  c_dock:                {world: c_dock.yaml, standoff_m: 0.0, duration_s: 30}
  d_dock_current_turbid: {world: d_dock_current_turbid.yaml, standoff_m: 0.0, duration_s: 40}
  e_false_targets:       {world: e_false_targets.yaml, standoff_m: 2.0, duration_s: 90}
  f_search_far:          {world: f_search_far.yaml, standoff_m: 2.0, duration_s: 160, search: expanding_square}
  g_lost_in_current:     {world: g_lost_in_current.yaml, standoff_m: 2.0, duration_s: 130}
