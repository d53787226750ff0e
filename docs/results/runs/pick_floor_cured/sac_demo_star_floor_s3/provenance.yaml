- commit: 47be334609693a1445f583c1b8578f330ad6aefb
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
    flags:
    - sse4_2
    - avx
    - avx2
    - fma
    - f16c
    family: 25
    model_number: 1
    numbers_from: added when recorded, from /proc/cpuinfo of the machine that ran
      it (AMD EPYC Zen 3); the code at 47be334 did not record the numbers
  numerics:
    mode: native
    env:
      ATEN_CPU_CAPABILITY: null
      MKL_CBWR: null
      ONEDNN_MAX_CPU_ISA: null
    inductor_march: native
    mkl_branch: 'OFF'
