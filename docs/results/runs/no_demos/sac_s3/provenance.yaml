- commit: null
  recorded_in: d75985d411f27352daa0a89392c902aa7924b080
  note: 'made before runs recorded their commit: the code that produced it is at or
    before recorded_in'
