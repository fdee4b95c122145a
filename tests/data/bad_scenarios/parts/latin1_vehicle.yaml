# a vehicle file saved as Latin-1
surfaces:
  wing: {span: 2.0, chord: 0.2}  # ° degrees
