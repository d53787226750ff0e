- commit: null
  recorded_in: db5ed44a3c9e101923dcb70b3c0d3af73b4af757
  note: 'made before runs recorded their commit: the code that produced it is at or
    before recorded_in'
