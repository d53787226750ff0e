- commit: null
  recorded_in: 4127d2400dd1e6dc80228f69595fad2a71f6a405
  note: 'made before runs recorded their commit: the code that produced it is at or
    before recorded_in'
