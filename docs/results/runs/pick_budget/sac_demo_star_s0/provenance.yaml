- commit: 018cd6fe90ae16ba8198c27e7f57f1d694076f18
  modified: []
  start_update: 0
  python: 3.11.7
  packages:
    torch: 2.13.0+cpu
    mani_skill: 3.0.1
    sapien: 3.0.3
    numpy: 2.4.6
    hydra-core: 1.3.8
- commit: 018cd6fe90ae16ba8198c27e7f57f1d694076f18
  modified: []
  start_update: 130000
  python: 3.11.7
  packages:
    torch: 2.13.0+cpu
    mani_skill: 3.0.1
    sapien: 3.0.3
    numpy: 2.4.6
    hydra-core: 1.3.8
