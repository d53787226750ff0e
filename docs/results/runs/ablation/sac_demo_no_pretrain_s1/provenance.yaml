- commit: null
  recorded_in: b214d64fe5ab5aae45a94ab70c6e579fe6aa0b3a
  note: 'made before runs recorded their commit: the code that produced it is at or
    before recorded_in'
