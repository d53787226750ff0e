- commit: null
  recorded_in: 5b4964831cc32928693663ae35e5ae9f5dacf6da
  note: 'made before runs recorded their commit: the code that produced it is at or
    before recorded_in'
