"""python -m sacr2 [group=option ...] [key=value ...] [-m ...]: train one run per config.

Hydra's flags (``-m``/``--multirun``, ``--cfg``, ...) may stand anywhere among the overrides.

``python -m sacr2 resume=RUN_DIR`` continues a run in its own folder with its own config. A run
whose folder already holds an unfinished checkpoint (a requeued Slurm job) resumes by itself.
"""
from __future__ import annotations

import logging
import signal
import sys
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from sacr2.config import ConfigError, config_keys, validate

log = logging.getLogger("sacr2")


def _user_errors() -> tuple[type[BaseException], ...]:
    """Errors a user can cause and fix: one line, no traceback. Anything else is a bug."""
    from sacr2.demos import DemoFileError
    from sacr2.envs import UnknownTaskError
    from sacr2.log.checkpoint import CheckpointError
    from sacr2.train import DivergedError

    # OSError: a full disk or a folder that cannot be written; the message names the file.
    return (ConfigError, DemoFileError, UnknownTaskError, CheckpointError, DivergedError, OSError)


def train(cfg: DictConfig, run_dir: Path, resume: bool) -> None:
    from sacr2.log.checkpoint import load_checkpoint
    from sacr2.train import CHECKPOINT, Trainer

    checkpoint = load_checkpoint(run_dir / CHECKPOINT) if resume else None  # read once: it holds the replay
    if checkpoint is not None and checkpoint["counters"]["finished"]:
        log.info("%s: the run is already finished", run_dir)
        return
    trainer = Trainer(cfg, run_dir, checkpoint)
    # Preemption (Slurm signals USR2 or TERM) and Ctrl-C: checkpoint after the current step,
    # then hand the signal to whoever handled it before (submitit requeues the job from there).
    received: list[int] = []
    previous = {sig: signal.getsignal(sig) for sig in (signal.SIGTERM, signal.SIGUSR2, signal.SIGINT)}

    def on_signal(sig: int, _frame) -> None:
        received.append(sig)
        trainer.request_stop()

    for sig in previous:
        signal.signal(sig, on_signal)
    count = trainer.run()
    for sig, handler in previous.items():
        signal.signal(sig, handler)
    if count.finished:
        log.info("done: %d updates, %d env steps, %d episodes -> %s",
                 count.updates, count.env_steps, count.episodes, run_dir)
        return
    sig = received[0]
    log.info("stopped by %s at %d updates; checkpoint written, resume with resume=%s",
             signal.Signals(sig).name, count.updates, run_dir)
    handler = previous[sig]
    if callable(handler) and handler is not signal.default_int_handler:
        handler(sig, None)
    sys.exit(128 + sig)


def resume_run(run_dir: str) -> None:
    from sacr2.log.checkpoint import CheckpointError
    from sacr2.train import CHECKPOINT

    path = Path(run_dir)
    config = path / ".hydra" / "config.yaml"
    if not (config.is_file() and (path / CHECKPOINT).is_file()):
        raise CheckpointError(f"resume={run_dir}: no run there (expected .hydra/config.yaml and {CHECKPOINT})")
    cfg = OmegaConf.load(config)
    validate(cfg)
    train(cfg, path, resume=True)


def key_additions(overrides: list[str], groups: set[str]) -> tuple[list[str], list[str]]:
    """(keys added with ``+``/``++``, the other overrides). Groups (``+experiment=sota``) and
    Hydra's own keys are not config keys: Hydra checks those itself."""
    from hydra.core.override_parser.overrides_parser import OverridesParser

    added, rest = [], []
    for text, o in zip(overrides, OverridesParser.create().parse_overrides(overrides)):
        key = o.key_or_group
        if (o.is_add() or o.is_force_add()) and not o.is_hydra_override() and key not in groups:
            added.append(key)
        else:
            rest.append(text)
    return added, rest


def check_config(cfg: DictConfig) -> None:
    """``validate`` with the keys this job's command line added, against the config composed
    without them (composed only when there are any: the common run pays nothing)."""
    from hydra import compose

    hc = HydraConfig.get()
    added, rest = key_additions(list(hc.overrides.task), set(hc.runtime.choices))
    schema = list(config_keys(compose(config_name=hc.job.config_name, overrides=rest))) if added else []
    validate(cfg, added, schema)


@hydra.main(config_path="../conf", config_name="config", version_base="1.3")
def hydra_main(cfg: DictConfig) -> None:
    from sacr2.train import CHECKPOINT

    try:
        check_config(cfg)
        run_dir = Path(HydraConfig.get().runtime.output_dir)
        train(cfg, run_dir, resume=(run_dir / CHECKPOINT).is_file())
    except _user_errors() as err:
        print(f"error: {err}", file=sys.stderr)
        sys.exit(2)


def hydra_argv(argv: list[str]) -> list[str]:
    """``argv`` (without the program) in the order Hydra's parser accepts: flags, then overrides.

    Hydra reads its command line with argparse's ``parse_args``, whose ``nargs="*"`` overrides
    positional takes a single contiguous run of tokens: in ``algo=sac -m seed=0,1`` the flag ends
    that run and ``seed=0,1`` is "unrecognized" (hydra issue #3053). Hydra's own parser, read
    intermixed, tells the flags from the overrides; the flags are written back from its result,
    so a value that looks like an override can never be mistaken for one. Overrides keep the
    order typed (later ones win in Hydra).
    """
    from hydra._internal.utils import get_args_parser

    parser = get_args_parser()
    args = parser.parse_intermixed_args(argv)  # a bad flag: argparse's usage and exit 2, as Hydra's
    flags: list[str] = []
    for action in parser._actions:
        value = getattr(args, action.dest, action.default)
        if not action.option_strings or value == action.default:
            continue
        name = max(action.option_strings, key=len)  # the long spelling
        flags.append(name if action.nargs == 0 else f"{name}={value}")
    return flags + list(args.overrides)


def main() -> None:
    sys.argv[1:] = hydra_argv(sys.argv[1:])
    resume = [a.split("=", 1)[1] for a in sys.argv[1:] if a.startswith("resume=")]
    if resume and resume[0] not in ("", "null"):
        logging.basicConfig(level=logging.INFO, format="[%(asctime)s][%(name)s][%(levelname)s] - %(message)s")
        try:
            resume_run(resume[0])
        except _user_errors() as err:
            print(f"error: {err}", file=sys.stderr)
            sys.exit(2)
        return
    hydra_main()


if __name__ == "__main__":
    main()
