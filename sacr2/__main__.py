"""python -m sacr2 [group=option ...] [key=value ...] [-m ...]: train one run per config.

Hydra's flags (``-m``/``--multirun``, ``--cfg``, ...) may stand anywhere among the overrides.

``python -m sacr2 resume=RUN_DIR`` continues a run in its own folder with its own config;
``resume=RUN_DIR budget.updates=N`` extends it to N updates (``budget.env_steps=N`` where its budget
is in env steps). A run whose folder already holds a
checkpoint of the same config (a requeued Slurm job) resumes by itself. One process and one config
per run folder (sacr2.log.run_folder).
"""
from __future__ import annotations

import logging
import signal
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from sacr2 import numerics
from sacr2.config import ConfigError, check_plain_keys, config_keys, validate
from sacr2.config_upgrade import upgrade
from sacr2.log.run_folder import LOG_FORMAT, RunFolderError, config_differences, describe, hold_run_folder, \
    install_hydra_backup, logging_to_run_log, restore_hydra

if TYPE_CHECKING:   # the checks import Hydra's parser only when they run
    from hydra.core.override_parser.types import Override

log = logging.getLogger("sacr2")
install_hydra_backup()  # so that a refused job can put the folder's .hydra/ back as it was


def _user_errors() -> tuple[type[BaseException], ...]:
    """Errors a user can cause and fix: one line, no traceback. Anything else is a bug."""
    from sacr2.demos import DemoFileError
    from sacr2.envs import UnknownTaskError
    from sacr2.log.checkpoint import CheckpointError
    from sacr2.train import DivergedError

    # OSError: a full disk or a folder that cannot be written; the message names the file.
    return (ConfigError, DemoFileError, UnknownTaskError, CheckpointError, DivergedError, RunFolderError, OSError)


def train(cfg: DictConfig, run_dir: Path, checkpoint: dict | None) -> None:
    """Train in ``run_dir``, from ``checkpoint`` (loaded once: it holds the replay) if given."""
    from sacr2.log.provenance import record_provenance
    from sacr2.train import Trainer

    if checkpoint is not None and checkpoint["counters"]["finished"]:
        if checkpoint["counters"]["online_updates"] >= cfg.budget.updates:
            log.info("%s: the run is already finished", run_dir)
            return
        checkpoint["counters"]["finished"] = False  # resume= with a larger budget.updates
    record_provenance(run_dir, checkpoint["counters"]["online_updates"] if checkpoint is not None else 0)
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
        # finished episodes only: the progress line's env steps also count the episodes in flight
        log.info("done: %d updates, %d episodes of %d env steps -> %s",
                 count.updates, count.episodes, count.env_steps, run_dir)
        return
    sig = received[0]
    log.info("stopped by %s at %d updates; checkpoint written, resume with resume=%s",
             signal.Signals(sig).name, count.updates, run_dir)
    handler = previous[sig]
    if callable(handler) and handler is not signal.default_int_handler:
        handler(sig, None)
    sys.exit(128 + sig)


def resume_run(run_dir: str, overrides: list[str] = ()) -> None:
    from sacr2.log.checkpoint import CheckpointError, load_checkpoint
    from sacr2.train import CHECKPOINT

    path = Path(run_dir)
    config = path / ".hydra" / "config.yaml"
    if not (config.is_file() and (path / CHECKPOINT).is_file()):
        raise CheckpointError(f"resume={run_dir}: no run there (expected .hydra/config.yaml and {CHECKPOINT})")
    saved = OmegaConf.create(upgrade(OmegaConf.load(config)))  # a folder made before some keys existed
    cfg = resume_config(saved, list(overrides), run_dir)
    validate(cfg)
    numerics.apply(cfg.numerics)
    with hold_run_folder(path), logging_to_run_log(path):
        checkpoint = load_checkpoint(path / CHECKPOINT)
        if cfg.budget.updates != saved.budget.updates:  # the folder's config says what its data is
            key = _budget_key(saved)
            extended = saved.copy()
            OmegaConf.update(extended, key, OmegaConf.select(cfg, key))  # env_steps: its updates follow
            OmegaConf.save(extended, config)
            _extend_overrides(path / ".hydra" / "overrides.yaml", key, OmegaConf.select(cfg, key))
            log.info("%s: extending the run from %d to %d updates", run_dir, saved.budget.updates, cfg.budget.updates)
        train(cfg, path, checkpoint)


def _budget_key(cfg: DictConfig) -> str:
    """The key a run's budget is given by: ``budget.env_steps`` (conf/budget/env_steps.yaml) or
    ``budget.updates``."""
    return "budget.env_steps" if cfg.budget.get("env_steps") is not None else "budget.updates"


def _extend_overrides(path: Path, key: str, value: int) -> None:
    """Rewrite the folder's override of the budget's ``key`` to the extended budget, so that its
    overrides still compose its config.yaml (the figures label runs by them)."""
    if not path.is_file():
        return
    kept = [o for o in OmegaConf.load(path) if str(o).split("=", 1)[0].lstrip("+~") != key]
    OmegaConf.save(OmegaConf.create([*kept, f"{key}={value}"]), path)


def _extends(budget: tuple) -> bool:
    """Whether ``(old, new)`` values of budget.updates extend a run: what resume= may change."""
    old, new = budget
    return isinstance(new, int) and isinstance(old, int) and new > old


def resume_config(saved: DictConfig, overrides: list[str], run_dir: str) -> DictConfig:
    """The run's config with the overrides typed after ``resume=``: those of keys that cannot change
    its outcome (logger.*, train.checkpoint_every, ...), and the budget raised (``budget.updates``,
    or ``budget.env_steps`` for a run whose budget is in env steps); any other is refused in one
    line."""
    from hydra.core.override_parser.overrides_parser import OverridesParser
    from hydra.errors import HydraException

    if not overrides:
        return saved
    try:
        parsed = OverridesParser.create().parse_overrides(overrides)
    except HydraException as err:
        raise ConfigError(f"resume={run_dir}: {str(err).splitlines()[0]}") from None
    cfg = saved.copy()
    plain = [o.key_or_group for o in parsed if not (o.is_add() or o.is_force_add() or o.is_hydra_override())]
    check_plain_keys(plain, list(config_keys(saved)))
    for text, o in zip(overrides, parsed):
        key = o.key_or_group
        node = OmegaConf.select(cfg, key, default=None)
        if (o.is_hydra_override() or o.is_delete() or o.is_sweep_override() or "/" in key or "@" in text.split("=")[0]
                or isinstance(node, DictConfig)):
            raise ConfigError(f"resume={run_dir}: {text} cannot apply: resume= continues the run with its own "
                              "config (only budget.updates=N, larger, and keys that do not change the outcome)")
        OmegaConf.update(cfg, key, o.value(), force_add=o.is_add() or o.is_force_add())
    old = OmegaConf.to_container(saved, resolve=True)
    new = OmegaConf.to_container(cfg, resolve=True)
    changed = config_differences(old, new)
    budget = changed.pop("budget.updates", None)
    if budget is not None:
        changed.pop("budget.env_steps", None)   # what the updates follow from, if the run's budget is in env steps
    if changed:
        raise ConfigError(f"resume={run_dir}: would change the run's outcome ({describe(changed)}); "
                          "start a new run in another folder instead")
    if budget is not None and not _extends(budget):
        raise ConfigError(f"resume={run_dir}: budget.updates={budget[1]}: a run can only be extended "
                          f"(it has budget.updates={budget[0]})")
    return cfg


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
    from sacr2.log.checkpoint import load_checkpoint
    from sacr2.train import CHECKPOINT

    run_dir = Path(HydraConfig.get().runtime.output_dir)
    try:
        check_config(cfg)
        numerics.apply(cfg.numerics)  # before the first tensor operation: the libraries read it once
        with hold_run_folder(run_dir):
            # A folder with a checkpoint resumes (a requeued job), if the run is of this config.
            checkpoint = load_checkpoint(run_dir / CHECKPOINT) if (run_dir / CHECKPOINT).is_file() else None
            if checkpoint is not None:
                changed = config_differences(checkpoint["config"], OmegaConf.to_container(cfg, resolve=True))
                if changed:
                    budget_only = set(changed) <= {"budget.updates", "budget.env_steps"}
                    hint = (f"; to extend it: python -m sacr2 resume={run_dir} {_budget_key(cfg)}=N"
                            if budget_only and _extends(changed.get("budget.updates", (0, 0))) else "")
                    raise RunFolderError(f"{run_dir}: holds a run of another config ({describe(changed)}); "
                                         f"one config per run folder: choose another hydra.run.dir{hint}")
            train(cfg, run_dir, checkpoint)
    except _user_errors() as err:
        if isinstance(err, RunFolderError):
            restore_hydra(run_dir)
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


CONF = Path(__file__).resolve().parents[1] / "conf"


def search_paths(args: list[str]) -> list[str]:
    """Where a user's own group files are, besides conf/, in the order Hydra's job searches them
    (``--info searchpath``): the folder of ``--config-dir`` (Hydra's ``-cd``), then the entries of
    ``hydra.searchpath=[...]`` as typed. The checks below look there too, and in that order, so
    they accept and compose what Hydra's job will find."""
    from hydra.core.override_parser.overrides_parser import OverridesParser
    from hydra.errors import HydraException

    paths = [f"file://{Path(a.split('=', 1)[1]).resolve()}" for a in args if a.startswith("--config-dir=")]
    typed = [a for a in args if a.lstrip("+").split("=", 1)[0] == "hydra.searchpath"]
    if typed:
        try:
            value = OverridesParser.create().parse_override(typed[-1].lstrip("+")).value()
        except HydraException:
            value = None   # Hydra reports a malformed override itself
        paths += [str(v) for v in value] if isinstance(value, list) else []
    return paths


def _searchpath_override(paths: list[str]) -> list[str]:
    quoted = ", ".join("'" + p.replace("\\", "\\\\").replace("'", "\\'") + "'" for p in paths)
    return [f"hydra.searchpath=[{quoted}]"] if paths else []


def check_overrides(overrides: list[str], conf: Path = CONF, search: Sequence[str] = (),
                    plain_keys: bool = True) -> None:
    """Refuse a user's mistyped override in one line, before Hydra's job (which would print its
    whole list of options, or a struct error over several lines). Starts Hydra's config loader
    once, over conf/, the launcher plugins and the ``search`` paths (``search_paths``), as the job
    will, and checks with it:

    - each option of a config group (``variant=nope``, ``+experiment=nope``, each value of a
      sweep) has a file; the error names the valid ones and the folders searched;
    - with ``plain_keys``, each plain ``key=value`` names a key of the composed config
      (``algo.batchsize=3``); the error names the nearest valid key. The config is composed once,
      of the overrides' group options, and only when a plain key is overridden. A sweep of a
      group is composed on its first option, as Hydra's first job would be.
    """
    from hydra import compose, initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra
    from hydra.core.override_parser.overrides_parser import OverridesParser
    from hydra.errors import HydraException

    try:
        parsed = OverridesParser.create().parse_overrides(overrides)
    except HydraException:
        return  # Hydra reports a malformed override itself
    if not parsed:
        return
    search_override = _searchpath_override(list(search))
    with initialize_config_dir(str(conf), version_base="1.3", job_name="check"):
        loader = GlobalHydra.instance().config_loader()
        options: dict[str, list[str]] = {}
        groups, keys = [], []
        for o in parsed:
            group = o.key_or_group.split("@")[0]
            if group not in options:
                options[group] = loader.get_group_options(group, config_name="config", overrides=search_override)
            if options[group] and not o.is_delete() and "@" not in o.key_or_group:
                _check_option(group, o, options[group], search)   # hydra/launcher's too
            if o.is_hydra_override():
                continue   # composed by Hydra's job, not part of the config's keys
            if options[group]:
                groups.append(f"{o.get_key_element()}={next(iter(o.sweep_iterator()))}" if o.is_sweep_override()
                              else o.input_line)
            elif not (o.is_add() or o.is_force_add() or o.is_delete()):
                keys.append(o.key_or_group)   # + and ++ keys: check_config, inside the job
        if not (plain_keys and keys):
            return
        schema = set(config_keys(compose(config_name="config", overrides=search_override + groups)))
    check_plain_keys(keys, schema)


def _check_option(group: str, override: Override, valid: list[str], search: Sequence[str]) -> None:
    values = list(override.sweep_iterator()) if override.is_sweep_override() else [override.value()]
    for value in values:
        if isinstance(value, str) and value not in valid:
            where = ", ".join([f"conf/{group}/", *(f"{p.removeprefix('file://')}/{group}/" for p in search)])
            raise ConfigError(f"{group}={value} is not an option of {group}; valid: {', '.join(valid)} ({where})")


def main() -> None:
    sys.argv[1:] = hydra_argv(sys.argv[1:])
    overrides = [a for a in sys.argv[1:] if not a.startswith("-")]
    resume = [a.split("=", 1)[1] for a in overrides if a.startswith("resume=")]
    run_dir = resume[0] if resume and resume[0] not in ("", "null") else None
    try:
        search = search_paths(sys.argv[1:])
        # another config than conf/config.yaml: Hydra's own check of its keys. (-cd only adds a
        # folder after conf/, so conf/config.yaml stays the config.)
        other_config = any(a.startswith(("--config-name", "-cn", "--config-path", "-cp")) for a in sys.argv[1:])
        # a resumed run's keys are its own config's: resume_config checks them against it
        check_overrides(overrides, search=search, plain_keys=not (other_config or run_dir))
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        sys.exit(2)
    if run_dir:
        logging.basicConfig(level=logging.INFO, format=LOG_FORMAT)
        try:
            resume_run(run_dir, [a for a in overrides if not a.startswith("resume=")])
        except _user_errors() as err:
            print(f"error: {err}", file=sys.stderr)
            sys.exit(2)
        return
    hydra_main()


if __name__ == "__main__":
    main()
