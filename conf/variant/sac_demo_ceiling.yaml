# @package _global_
# SAC+Demo (paper fig. 2's reference) with its critic targets capped at the largest return the
# reach pays: +100, its success reward, as rewards are 0 before it. An intervention, not in the
# paper (docs/results.md, fig. 2): pre-trained on 200 demos and 1000 random steps, SAC+Demo's
# critics end above 100 and climb further online; if that is what slows its start, the cap gives
# back the start that SAC+Demo without pre-training has. Pre-training is unchanged.
defaults:
  - override /algo: sac_demo

algo:
  value_ceiling: 100.0      # = task.success_reward (conf/task/reach.yaml, pick.yaml); a literal, so that the
                            # saved config, and the records drawn from it, hold the number
