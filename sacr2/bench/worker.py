"""One SAC update configuration, timed on request from another process (``sacr2.bench.against``).

Its source runs against any checkout of this project, old or new, so that it times *that*
checkout's update: ``PYTHONPATH=CHECKOUT python -c "$(cat worker.py)" SETUP COMPILE``. It builds the agent, does one update (the
compile, with COMPILE=1), prints ``ready SECONDS``; then for each line ``N`` on stdin it performs
N updates and prints ``done``; for a line ``digest``, a hash of the agent's parameters. It reads only what every version of ``SACAgent`` has.
"""
from __future__ import annotations

import dataclasses
import sys
import time

import torch

# name: (obs dim, act dim, batch, hidden widths, SACConfig fields). sacr2: the reach's sizes and the
# paper's nets (SACR2*: L_n and L_BC on); rlpd_*: PickCube-v1's sizes, ManiSkill's RLPD configs.
SETUPS: dict[str, tuple[int, int, int, list[int], dict]] = {
    "sac": (24, 7, 64, [256, 256], {}),
    "sacr2_star": (24, 7, 64, [256, 256], {"nstep": True, "bc": True}),
    "rlpd_walltime": (42, 8, 256, [256, 256, 256],
                      {"critics": 2, "layer_norm": True, "actor_q": "mean", "entropy_backup": False,
                       "gamma": 0.9, "target_entropy": -4.0}),
    "rlpd_sample_efficient": (42, 8, 256, [256, 256, 256],
                              {"critics": 10, "target_subset": 2, "layer_norm": True, "actor_q": "mean",
                               "entropy_backup": False, "gamma": 0.9, "target_entropy": -4.0}),
}


def batches(obs: int, act: int, n: int, count: int = 8, seed: int = 0) -> list[dict[str, torch.Tensor]]:
    g = torch.Generator().manual_seed(seed)
    out = []
    for _ in range(count):
        out.append({
            "obs": torch.randn(n, obs, generator=g), "action": torch.rand(n, act, generator=g) * 2 - 1,
            "reward": torch.randn(n, generator=g), "next_obs": torch.randn(n, obs, generator=g),
            "discount": torch.full((n,), 0.99), "nstep_return": torch.randn(n, generator=g),
            "nstep_obs": torch.randn(n, obs, generator=g), "nstep_discount": torch.full((n,), 0.99 ** 5),
            "is_demo": torch.rand(n, generator=g) < 0.5, "mc_return": torch.full((n,), float("-inf")),
            "weight": torch.ones(n)})
    return out


def build(setup: str, compile_: bool):
    from sacr2.agent import SACAgent, SACConfig

    obs, act, n, hidden, extra = SETUPS[setup]
    fields = {f.name for f in dataclasses.fields(SACConfig)}
    unknown = set(extra) - fields
    if unknown:
        raise SystemExit(f"setup {setup}: this checkout's SACConfig has no {', '.join(sorted(unknown))}")
    widths = {"actor_hidden": hidden, "critic_hidden": hidden} if "actor_hidden" in fields else {"hidden": hidden}
    torch.manual_seed(0)
    agent = SACAgent(obs, act, SACConfig(compile=compile_, **widths, **extra))
    return agent, batches(obs, act, n)


def main() -> None:
    setup, compile_ = sys.argv[1], sys.argv[2] == "1"
    torch.set_num_threads(1)
    torch.set_flush_denormal(True)
    try:  # as sacr2.train.Trainer does, in a checkout that has it
        from sacr2.allocator import keep_freed_memory
    except ImportError:
        pass
    else:
        keep_freed_memory()
    agent, pool = build(setup, compile_)
    start = time.perf_counter()
    agent.update(pool[0])
    print(f"ready {time.perf_counter() - start:.2f}", flush=True)
    i = 1
    for line in sys.stdin:
        if line.strip() == "digest":  # the parameters' bytes, to tell whether two rows computed alike
            import hashlib

            h = hashlib.sha256()
            for p in agent.parameters():
                h.update(p.detach().contiguous().numpy().tobytes())
            print(h.hexdigest()[:16], flush=True)
            continue
        for _ in range(int(line)):
            agent.update(pool[i % len(pool)])
            i += 1
        print("done", flush=True)


if __name__ == "__main__":
    main()
