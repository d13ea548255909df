# The default target (paper-notes.md): three self-similar landmarks on A3 portrait.
# Target frame: origin at the centroid of the three pattern centres, x right and y down on the
# printed sheet, z into the sheet; all lengths in metres. Load with ssl::config::loadTargetYaml;
# print with `ssl-target --target a3-default.yaml --svg a3.svg` (check the scale bar).
name: a3-default
# Self-similarity ratio in (0, 1): each pattern is s_p(rho / R), p-similar and
# sqrt(p)-antisimilar; with p = 0.5 every band is sqrt(2) narrower than the one outside it.
p: 0.5
# The paper: A3 portrait (297 x 420 mm), its centre placed on the patterns' bounding box so
# the margins above and below the patterns are equal (text goes there, away from patterns).
sheet:
  width_m: 0.297
  height_m: 0.420
  centre_m: [0.0, -0.0509805]
# Exactly one large pattern (detected from afar, gives range alone) and two small ones
# (for full pose at short range), on an equilateral triangle of side 0.180 m.
# role: large | small; radius_m: outer radius R (outermost band is ink);
# centre_m: [x, y] in the target frame.
patterns:
  - {role: large, radius_m: 0.100, centre_m: [0.0, -0.103923]}
  - {role: small, radius_m: 0.050, centre_m: [-0.090, 0.051962]}
  - {role: small, radius_m: 0.050, centre_m: [0.090, 0.051962]}
