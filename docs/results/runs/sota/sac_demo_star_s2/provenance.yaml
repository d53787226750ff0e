- commit: null
  recorded_in: ba50b18dbeb3b753d346bc0c0d93e49614ead070
  note: 'made before runs recorded their commit: the code that produced it is at or
    before recorded_in'
