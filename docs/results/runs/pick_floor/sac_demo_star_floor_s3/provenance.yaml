- commit: 3cee2da45052083c5e77a98b1a2737e341e29292
  modified: []
  start_update: 0
  python: 3.11.7
  packages:
    torch: 2.13.0+cpu
    mani_skill: 3.0.1
    sapien: 3.0.3
    numpy: 2.4.6
    hydra-core: 1.3.8
  cpu:
    model: AMD EPYC
    isa: AVX2
    family: 25
    model_number: 1
    numbers_from: 'added afterwards: the run was made on 2026-12-20 at 3cee2da, which
      recorded no CPU, on the machine that the session notes name for that day as
      AMD EPYC family 25 model 1 (Zen 3, AVX2, no AVX-512); isa is ATen''s choice
      on that CPU'
- commit: 3cee2da45052083c5e77a98b1a2737e341e29292
  modified: []
  start_update: 47000
  python: 3.11.7
  packages:
    torch: 2.13.0+cpu
    mani_skill: 3.0.1
    sapien: 3.0.3
    numpy: 2.4.6
    hydra-core: 1.3.8
  cpu:
    model: AMD EPYC
    isa: AVX2
    family: 25
    model_number: 1
    numbers_from: 'added afterwards: the run was made on 2026-12-20 at 3cee2da, which
      recorded no CPU, on the machine that the session notes name for that day as
      AMD EPYC family 25 model 1 (Zen 3, AVX2, no AVX-512); isa is ATen''s choice
      on that CPU'
