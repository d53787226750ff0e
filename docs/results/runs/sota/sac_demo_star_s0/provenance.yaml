- commit: null
  recorded_in: 6cb5fb9c6c7adb9fe54c21774b2cc34b4a9e06a7
  note: 'made before runs recorded their commit: the code that produced it is at or
    before recorded_in'
