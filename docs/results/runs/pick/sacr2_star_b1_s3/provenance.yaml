- commit: 56f6b3063ab2e943f3aa01c7f9ed2cdaa1fa0bcc
  modified: []
  start_update: 0
  python: 3.11.7
  packages:
    torch: 2.13.0+cpu
    mani_skill: 3.0.1
    sapien: 3.0.3
    numpy: 2.4.6
    hydra-core: 1.3.8
