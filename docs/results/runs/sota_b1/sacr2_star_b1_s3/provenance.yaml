- commit: null
  recorded_in: fc41018796456fa65d896b2d9f8405def26b98e6
  note: 'made before runs recorded their commit: the code that produced it is at or
    before recorded_in'
