"""sacr2.policy_noise on hand-made policies whose noise is known in closed form or by quadrature,
and the demo observations it reads from a checkpoint's replay."""
import math

import numpy as np
import pytest
import torch

from sacr2.agent.networks import TanhGaussianActor
from sacr2.policy_noise import action_noise, demo_observations
from sacr2.replay.storage import TensorStorage, transition_specs


def constant_actor(mu: list[float], sigma: list[float]) -> TanhGaussianActor:
    """An actor whose every state gets the same mean and std: zero head weights, the bias holds them."""
    actor = TanhGaussianActor(3, len(mu), [4])
    with torch.no_grad():
        actor.head.weight.zero_()
        actor.head.bias.copy_(torch.tensor(mu + [math.log(s) for s in sigma]))
    return actor


def quadrature(mu: float, sigma: float) -> tuple[float, float, float]:
    """|tanh(mu)|, the std of tanh(mu + sigma Z) and the entropy of that squashed Gaussian,
    H = H(N(mu, sigma^2)) + E[log(1 - tanh(u)^2)], by 200-point Gauss-Hermite quadrature."""
    z, w = np.polynomial.hermite_e.hermegauss(200)
    w = w / w.sum()
    u = mu + sigma * z
    a = np.tanh(u)
    spread = math.sqrt(float(w @ a**2) - float(w @ a) ** 2)
    # 1 - tanh(u)^2 = 4 e^(-2|u|) / (1 + e^(-2|u|))^2, finite where tanh(u) rounds to +-1
    log_jacobian = math.log(4) - 2 * np.abs(u) - 2 * np.log1p(np.exp(-2 * np.abs(u)))
    entropy = 0.5 * math.log(2 * math.pi * math.e * sigma**2) + float(w @ log_jacobian)
    return abs(math.tanh(mu)), spread, entropy


def test_each_dimension_against_quadrature():
    # a centred dimension, a wide one (near a uniform's std of 1/sqrt(3) = 0.577), and one pushed
    # towards the bound, as L_BC pushes the gripper to the demos' +-1
    mu, sigma = [0.0, 0.0, 2.5], [0.3, 2.0, 0.5]
    got = action_noise(constant_actor(mu, sigma), torch.randn(100, 3), samples=1000)
    assert got["states"] == 100
    for i, (m, s) in enumerate(zip(mu, sigma)):
        mean_abs, spread, entropy = quadrature(m, s)
        assert got["mean_abs"][i] == pytest.approx(mean_abs, abs=1e-6)
        # a std over 1000 draws per state: biased low by well under 1%, also for the skewed third
        assert got["spread"][i] == pytest.approx(spread, rel=0.01)
        assert got["entropy_share"][i] == pytest.approx(entropy, abs=0.02)
    assert got["entropy"] == pytest.approx(sum(got["entropy_share"]))
    assert got["spread"][1] > 0.5 > 0.1 > got["spread"][2]


def test_the_same_seed_gives_the_same_figures_and_another_seed_others():
    actor, obs = constant_actor([0.1, -0.4], [0.5, 0.8]), torch.randn(50, 3)
    assert action_noise(actor, obs, seed=3) == action_noise(actor, obs, seed=3)
    assert action_noise(actor, obs, seed=3)["spread"] != action_noise(actor, obs, seed=4)["spread"]


def test_demo_observations_are_the_demo_rows_of_every_buffer_in_the_state():
    def storage(is_demo: list[bool], first: float) -> dict:
        specs = transition_specs(3, 2)
        s = TensorStorage(8, specs=specs)
        n = len(is_demo)
        batch = {k: torch.zeros(n, *shape, dtype=dtype) for k, (shape, dtype) in specs.items()}
        s.add(batch | {"obs": torch.arange(first, first + 3 * n).reshape(n, 3), "is_demo": torch.tensor(is_demo)})
        return s.state_dict()

    one = {"kind": "one", "samples": 5, "storage": storage([True, False, True], 0.0)}
    got = demo_observations(one)
    assert torch.equal(got, torch.tensor([[0.0, 1, 2], [6, 7, 8]]))
    two = {"kind": "two", "agent": {"storage": storage([False, False], 100.0)},
           "demo": {"storage": storage([True], 200.0)}}
    assert torch.equal(demo_observations(two), torch.tensor([[200.0, 201, 202]]))
    assert demo_observations({"kind": "one", "storage": storage([False], 0.0)}) is None
    assert demo_observations({}) is None
