- commit: 0f6043d4cc4073d0a0c302b598015a6f35b7d9ae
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
    family: 26
    model_number: 2
    isa: AVX512
    flags:
    - sse4_2
    - avx
    - avx2
    - fma
    - f16c
    - avx512f
    - avx512bw
    - avx512vl
    - avx512_vnni
    - avx512_bf16
  numerics:
    mode: native
    env:
      ATEN_CPU_CAPABILITY: null
      MKL_CBWR: null
      ONEDNN_MAX_CPU_ISA: null
    inductor_march: native
    mkl_branch: 'OFF'
