- commit: null
  recorded_in: 111774567e3e85e984c1b479747ee2d70c5c57b5
  note: 'made before runs recorded their commit: the code that produced it is at or
    before recorded_in'
