- commit: null
  recorded_in: 0b99a19988e17a39001e423ef2c634bec83cf95a
  note: 'made before runs recorded their commit: the code that produced it is at or
    before recorded_in'
