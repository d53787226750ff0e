- commit: null
  recorded_in: 8480f57ca1f9a322461553c25c3e749791fa2e62
  note: 'made before runs recorded their commit: the code that produced it is at or
    before recorded_in'
