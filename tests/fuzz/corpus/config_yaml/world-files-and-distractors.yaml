# A world naming files (relative to sim/config/, where config_yaml_fuzzer resolves world
# paths), with a schedule of every action and both distractor kinds.
step_ms: 5
start: {position_m: [0.0, 0.0, 2.0], heading_deg: 0}
target:
  geometry_file: ../../data/targets/a1-long-range.yaml
  position_m: [6.0, 0.5, 2.0]
  heading_deg: 180
  pitch_deg: 5
  roll_deg: -3
  present_at_start: false
schedule:
  - {t_s: 1, action: replace}
  - {t_s: 5, action: move, by_m: [0.5, 0, 0], duration_s: 2}
  - {t_s: 9, action: move, to: {position_m: [5.0, 0.0, 2.0], heading_deg: 170}, duration_s: 1}
  - {t_s: 12, action: remove}
distractors:
  - {kind: single_circle, position_m: [6.0, -1.0, 2.0], heading_deg: 180, radius_m: 0.1}
  - {kind: ring_texture, position_m: [6.0, 1.5, 2.5], heading_deg: 180, radius_m: 0.2}
background_image: ../../tests/fuzz/corpus/image_decode/ramp255.pgm
