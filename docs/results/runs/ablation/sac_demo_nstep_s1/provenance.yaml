- commit: null
  recorded_in: bda9bc9e81f1bcc13ab87dd6b26b57a2dedd686a
  note: 'made before runs recorded their commit: the code that produced it is at or
    before recorded_in'
