"""CLI: ``python -m sacr2.demos task=reach demo.count=1000 demo.path=FILE.h5`` generates a demo file.

Prints the planner success rate, the mean demo length N (SACR2 needs it) and the speed; the same
figures are stored in the file's json under "sacr2".
"""
from __future__ import annotations

import sys

import hydra
from omegaconf import DictConfig


def _progress(flag: object) -> bool:
    if str(flag).lower() in ("false", "0", "no", "off"):
        return False
    return sys.stderr.isatty()  # "auto" and true: a bar only where someone watches it


@hydra.main(config_path="../../conf", config_name="demos", version_base="1.3")
def main(cfg: DictConfig) -> None:
    from sacr2.demos import planned_demo_file
    from sacr2.demos.io import DemoFileError, read_meta
    from sacr2.envs import UnknownTaskError

    try:
        if cfg.demo.source != "planner":
            raise ValueError(f"python -m sacr2.demos generates planner demos; got demo={cfg.demo.source}")
        path, made = planned_demo_file(cfg.demo, cfg.task, force=bool(cfg.force), progress=_progress(cfg.progress))
        if made is None:
            stats = read_meta(path)["stats"]
            print(f"{path}: up to date ({stats['successes']} demos); force=true regenerates it")
        else:
            stats = made.summary()
            print(f"wrote {stats['successes']} demos to {path}")
    except (ValueError, DemoFileError, UnknownTaskError, FileNotFoundError) as err:
        print(f"error: {err}", file=sys.stderr)
        sys.exit(2)
    print(f"planner success rate {stats['planner_success_rate']:.3f} ({stats['successes']}/{stats['attempts']} "
          f"attempts: {stats['plan_failures']} plan failures, {stats['execution_failures']} execution failures)")
    print(f"demo length N: mean {stats['mean_length']:.2f}, std {stats['std_length']:.2f}, "
          f"min {stats['min_length']}, max {stats['max_length']} steps")
    print(f"{stats['demos_per_second']:.1f} demos/s ({stats['seconds']:.1f} s)")
    if stats["successes"] < int(cfg.demo.count):
        print(f"warning: only {stats['successes']} of the {cfg.demo.count} demos asked for", file=sys.stderr)


if __name__ == "__main__":
    main()
