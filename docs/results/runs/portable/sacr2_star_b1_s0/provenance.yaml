- commit: bcadc1307ae4ad9a27cf19e3accdf82b20bdbe56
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
  numerics:
    mode: portable
    env:
      ATEN_CPU_CAPABILITY: avx2
      MKL_CBWR: COMPATIBLE,STRICT
      ONEDNN_MAX_CPU_ISA: AVX2
    inductor_march: x86-64-v3
    mkl_branch: COMPATIBLE,STRICT
