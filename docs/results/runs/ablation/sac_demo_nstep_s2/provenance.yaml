- commit: null
  recorded_in: e29f7a15cf3e5e5beb30b9863cde89e4e4c3f0ae
  note: 'made before runs recorded their commit: the code that produced it is at or
    before recorded_in'
