# Long-range target: the default layout scaled by 2 on A1 portrait, so the small patterns
# (which limit full pose at range) keep >= 8 px twice as far away as on A3.
# Target frame: origin at the centroid of the three pattern centres, x right and y down on the
# printed sheet, z into the sheet; all lengths in metres.
name: a1-long-range
# Self-similarity ratio in (0, 1), as for A3 (the ratio does not change with scale).
p: 0.5
# The paper: A1 portrait (594 x 841 mm), centred on the patterns' bounding box.
sheet:
  width_m: 0.594
  height_m: 0.841
  centre_m: [0.0, -0.101961]
# One large and two small patterns on an equilateral triangle of side 0.360 m.
# role: large | small; radius_m: outer radius R (outermost band is ink);
# centre_m: [x, y] in the target frame.
patterns:
  - {role: large, radius_m: 0.200, centre_m: [0.0, -0.207846]}
  - {role: small, radius_m: 0.100, centre_m: [-0.180, 0.103924]}
  - {role: small, radius_m: 0.100, centre_m: [0.180, 0.103924]}
