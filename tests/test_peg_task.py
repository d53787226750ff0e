"""task=peg: ManiSkill's own PegInsertionSide-v1 as registered, and its motion-planned demos (a
few, in the real simulator, replayed by ManiSkill's tool)."""
from __future__ import annotations

import numpy as np
import pytest

from task_suite import at_least, check_registered_values, compose_task, planned_demos, replayed
from tasks.peg_demo import hole_walls

N_DEMOS = 2


@pytest.fixture(scope="module")
def demo_file(tmp_path_factory):
    return planned_demos(tmp_path_factory, "peg", N_DEMOS)


def test_peg_config_states_maniskills_registration():
    check_registered_values(compose_task("peg").task, horizon=100, robot="panda_wristcam")


def test_hole_walls_leave_the_hole_at_its_offset():
    inner, outer, centre = 0.02, 0.1, (0.01, -0.02)
    walls = hole_walls(inner, outer, 0.1, centre)
    (y_hi, at_hi), (y_lo, at_lo) = walls[0], walls[1]
    # the walls across y bound the hole at centre_y +- inner and reach the box's outer face
    assert np.isclose(at_hi[1] - y_hi[1], centre[0] + inner) and np.isclose(at_hi[1] + y_hi[1], outer)
    assert np.isclose(at_lo[1] + y_lo[1], centre[0] - inner) and np.isclose(at_lo[1] - y_lo[1], -outer)
    (z_hi, at_zh), (z_lo, at_zl) = walls[2], walls[3]
    assert np.isclose(at_zh[2] - z_hi[2], centre[1] + inner) and np.isclose(at_zl[2] + z_lo[2], centre[1] - inner)


def test_planned_peg_demos_replay_to_success_in_maniskills_tool(demo_file):
    assert replayed(demo_file) >= at_least(0.95, N_DEMOS)
