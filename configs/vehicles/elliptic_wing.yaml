# An untwisted, unswept elliptic wing of aspect ratio 8: chord c(y) = c0 sqrt(1 - (2y/b)^2)
# with a straight quarter-chord line (the planform of lifting-line theory's elliptic loading,
# e = 1, CL = 2 pi alpha AR / (AR + 2)). Flat plate: no airfoil polar, so no parasitic drag.
# S = pi b c0 / 4 = b^2 / 8 = 0.5 m^2 (c0 = 4 b / (pi AR)); the meshed panels (cosine spacing,
# 40 elements) cover S * sin(pi/40) / (pi/40) = 0.999 S.
name: elliptic_wing
surfaces:
  wing:
    planform: {type: elliptic, span: 2.0, root_chord: 0.3183098861837907}   # [m]
    n_span: 40                  # elements across the span; spacing: cosine (the default here)
    n_chord: 1                  # lifting line
