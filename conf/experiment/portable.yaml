# @package _global_
# The cross-CPU check of numerics=portable (docs/numerics.md): the first 20k env steps of SACR2*
# with b = 1 (sota_b1's run), compiled, with every library's kernels pinned. Its record is made on
# one CPU kind and rerun on another: python -m sacr2 +experiment=portable -m
numerics: portable
budget:
  updates: 10000            # 20k env steps at two per update (paper sec. 5)
algo:
  compile: true
hydra:
  sweeper:
    params:
      variant: sacr2_star_b1
      seed: 0
  sweep:
    dir: multirun/portable
    subdir: ${hydra:runtime.choices.variant}_s${seed}
