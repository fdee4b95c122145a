shared: &s {span: 2.0, chord: 0.2}
surfaces:
  wing: *s
