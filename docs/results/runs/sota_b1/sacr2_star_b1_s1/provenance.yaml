- commit: null
  recorded_in: 5f3e1bc0d01cca34fee3d627939081058148526a
  note: 'made before runs recorded their commit: the code that produced it is at or
    before recorded_in'
