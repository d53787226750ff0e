"""The import layers (docs/architecture.md): sacr2.planning knows no task and nothing of sacr2 above it;
the tasks build on it; only sacr2.task_registry reaches the tasks. Read from the source (AST), so
imports inside functions count too, and no module is imported."""
from __future__ import annotations

import ast
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
REGISTRY = "sacr2.task_registry"
# A string naming a module of the tasks package ("tasks.reach_demo:ReachScript"): what importlib
# or a preload list would import. The bare "tasks" is also a dict key and a folder name: it counts
# only as the argument of import_module / __import__.
TASKS_MODULE = re.compile(r"tasks(\.\w+)+(:\w+)?")
DYNAMIC_IMPORTS = {"import_module", "__import__"}


def _module(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imports(path: Path) -> set[str]:
    """Every module an ``import`` or ``from ... import`` in the file names (relative ones resolved)."""
    package = _module(path) if path.name == "__init__.py" else _module(path).rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join(anchor + ([base] if base else []))
            found.add(base)
            found.update(f"{base}.{alias.name}" for alias in node.names)  # from pkg import module
    return found


def _names_tasks(path: Path) -> list[str]:
    """Strings in the file that name a module of ``tasks``, and dynamic imports of ``tasks``."""
    found = []
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Constant) and isinstance(node.value, str) and TASKS_MODULE.fullmatch(node.value):
            found.append(node.value)
        elif isinstance(node, ast.Call) and node.args and isinstance(node.args[0], ast.Constant):
            func = node.func.attr if isinstance(node.func, ast.Attribute) else getattr(node.func, "id", "")
            if func in DYNAMIC_IMPORTS and _within(str(node.args[0].value), "tasks"):
                found.append(f"{func}({node.args[0].value!r})")
    return found


def _within(name: str, package: str) -> bool:
    return name == package or name.startswith(package + ".")


def _sacr2_modules() -> list[Path]:
    return sorted((ROOT / "sacr2").rglob("*.py"))


def test_the_layout_is_as_this_test_assumes():
    names = {_module(p) for p in _sacr2_modules()}
    assert REGISTRY in names and "sacr2.planning.planner" in names
    assert _imports(ROOT / "sacr2" / "task_registry.py") & {"tasks", "tasks.pick", "tasks.reach"}


def test_only_the_task_registry_imports_tasks():
    offenders = {}
    for path in _sacr2_modules():
        if _module(path) == REGISTRY:
            continue
        bad = sorted(n for n in _imports(path) if _within(n, "tasks")) + _names_tasks(path)
        if bad:
            offenders[_module(path)] = bad
    assert offenders == {}


def test_the_planning_library_imports_nothing_above_it():
    offenders = {}
    for path in sorted((ROOT / "sacr2" / "planning").rglob("*.py")):
        bad = sorted(n for n in _imports(path) if _within(n, "tasks")
                     or (_within(n, "sacr2") and not _within(n, "sacr2.planning"))) + _names_tasks(path)
        if bad:
            offenders[_module(path)] = bad
    assert offenders == {}


def test_the_tasks_build_on_the_planning_library_alone():
    """A demo script imports the planner as ManiSkill's motion-planning solutions do theirs, and
    nothing of sacr2 above it (which would close an import cycle through the registry)."""
    offenders = {}
    for path in sorted((ROOT / "tasks").rglob("*.py")):
        bad = sorted(n for n in _imports(path) if _within(n, "sacr2") and not _within(n, "sacr2.planning")
                     and n != "sacr2")
        if bad:
            offenders[_module(path)] = bad
    assert offenders == {}
    assert {"sacr2.planning.planner", "sacr2.planning.robot_model"} <= _imports(ROOT / "tasks" / "pick_demo.py")
    assert {"sacr2.planning.planner", "sacr2.planning.robot_model"} <= _imports(ROOT / "tasks" / "reach_demo.py")


CONFIG_LAYER = ("sacr2.config", "sacr2.config_upgrade", "sacr2.keys", "sacr2.rules")


def test_the_agent_knows_no_config():
    """The agent takes a SACConfig; which config key feeds which field is sacr2.keys', above it."""
    offenders = {}
    for path in sorted((ROOT / "sacr2" / "agent").rglob("*.py")):
        bad = sorted(n for n in _imports(path) if any(_within(n, c) for c in CONFIG_LAYER))
        if bad:
            offenders[_module(path)] = bad
    assert offenders == {}
