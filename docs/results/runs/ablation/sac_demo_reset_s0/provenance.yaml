- commit: null
  recorded_in: d6451f909b196b3fbb72c130725a560e4f50f5c7
  note: 'made before runs recorded their commit: the code that produced it is at or
    before recorded_in'
