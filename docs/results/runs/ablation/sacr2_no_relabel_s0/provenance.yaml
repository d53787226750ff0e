- commit: null
  recorded_in: 027e8fb45ddda0d37fb239b31a6354ec7d73ff1f
  note: 'made before runs recorded their commit: the code that produced it is at or
    before recorded_in'
