- commit: null
  recorded_in: 91f52325a3cb06ed43a7f63bbab8076f05e61402
  note: 'made before runs recorded their commit: the code that produced it is at or
    before recorded_in'
