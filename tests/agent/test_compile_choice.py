"""algo.compile=auto: compiled for long runs where a C++ compiler exists, eager otherwise."""
from pathlib import Path

from hydra import compose, initialize_config_dir

from sacr2.agent import compile_choice
from sacr2.agent.compile_choice import AUTO_MIN_UPDATES, choose_compile
from sacr2.train import agent_config

ROOT = Path(__file__).resolve().parents[2]


def test_explicit_settings_are_kept_whatever_the_run():
    assert choose_compile(True, 10)[0] is True and choose_compile(False, 10**6)[0] is False


def test_auto_compiles_a_long_run_with_a_compiler(monkeypatch):
    monkeypatch.setattr(compile_choice, "cxx_compiler", lambda: "/usr/bin/c++")
    on, why = choose_compile("auto", AUTO_MIN_UPDATES)
    assert on and "/usr/bin/c++" in why
    assert choose_compile("auto", AUTO_MIN_UPDATES - 1) == (False, f"algo.compile=auto: {AUTO_MIN_UPDATES - 1} "
                                                                    "updates, too few to repay compiling")


def test_auto_stays_eager_without_a_compiler(monkeypatch):
    monkeypatch.setenv("PATH", "/nonexistent")
    monkeypatch.delenv("CXX", raising=False)
    assert compile_choice.cxx_compiler() is None
    assert choose_compile("auto", 10**6) == (False, "algo.compile=auto: no C++ compiler found for torch.compile")


def test_paper_budget_compiles_and_smoke_does_not(monkeypatch):
    monkeypatch.setattr(compile_choice, "cxx_compiler", lambda: "/usr/bin/c++")
    with initialize_config_dir(str(ROOT / "conf"), version_base="1.3"):
        paper, smoke = compose("config"), compose("config", overrides=["budget=smoke"])
    assert paper.algo.compile == "auto"  # the default, what every committed result ran with
    total = lambda c: c.algo.pretrain_updates + c.budget.updates  # noqa: E731 - as the Trainer counts
    assert agent_config(paper.algo, False, total(paper)).compile is True
    assert agent_config(smoke.algo, False, total(smoke)).compile is False
