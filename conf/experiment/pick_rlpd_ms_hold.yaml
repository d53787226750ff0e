# @package _global_
# Whether demos that end at their success matter in ManiSkill's setting (docs/learners.md, "ManiSkill's
# setting"): RLPD with its temperature from 0.01 as +experiment=pick_rlpd_ms runs it, with demos that
# hold their last pose past the success to the 50-step limit (demo.hold), as every online episode runs
# there. Its reference is the same variant and seeds of +experiment=pick_rlpd_ms.
# python -m sacr2 -m +experiment=pick_rlpd_ms_hold
defaults:
  - pick_rlpd_ms
  - _self_

demo:
  hold: true

hydra:
  sweeper:
    params:
      variant: rlpd_walltime_low_alpha
      seed: 0,1,2,3
  sweep:
    dir: multirun/pick_rlpd_ms_hold
