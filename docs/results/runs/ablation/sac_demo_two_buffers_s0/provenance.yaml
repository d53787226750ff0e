- commit: null
  recorded_in: 658e3dfcc134e4d50ace0cbafb4ab9571950fd13
  note: 'made before runs recorded their commit: the code that produced it is at or
    before recorded_in'
