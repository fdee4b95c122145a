surfaces:
  wing: {span: 2.0, chord: .nan}
