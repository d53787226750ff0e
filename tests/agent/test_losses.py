"""The paper's losses on tiny hand-made batches, against values worked out by hand."""

import pytest
import torch

from sacr2.agent import losses as L


def test_soft_target_eq3_by_hand():
    # y = r + gamma (1 - d) (min Q' - alpha log pi): 1 + 0.99 * (10 - 0.5 * -2) = 11.89; terminal: y = r
    y = L.soft_target(torch.tensor([1.0, 1.0]), torch.tensor([0.99, 0.0]), torch.tensor([10.0, 10.0]),
                      torch.tensor([-2.0, -2.0]), torch.tensor(0.5))
    assert y.tolist() == pytest.approx([11.89, 1.0])


def test_value_ceiling_caps_only_targets_above_it():
    # c = 100, the reach's success reward: 104.5 -> 100, while 100, 63.2 and -3 stay as they are
    y = L.value_ceiling(torch.tensor([104.5, 100.0, 63.2, -3.0]), 100.0)
    assert y.tolist() == pytest.approx([100.0, 100.0, 63.2, -3.0])


def test_critic_loss_eq4_weighted_and_summed_over_critics():
    q = torch.tensor([[1.0, 2.0], [0.0, 4.0]])  # two critics, two samples
    y = torch.tensor([2.0, 2.0])
    w = torch.tensor([1.0, 0.5])
    # critic 1: (1*(1-2)^2 + 0.5*0^2)/2 = 0.5 ; critic 2: (1*4 + 0.5*4)/2 = 3.0
    assert float(L.critic_loss(q, y, w)) == pytest.approx(3.5)


def test_actor_loss_eq5():
    # mean(w (alpha log pi - min Q)) = ((0.2*-1 - 3) + 2*(0.2*0 - 1)) / 2 = (-3.2 - 2) / 2
    got = L.actor_loss(torch.tensor([3.0, 1.0]), torch.tensor([-1.0, 0.0]), torch.tensor(0.2), torch.tensor([1.0, 2.0]))
    assert float(got) == pytest.approx(-2.6)


def test_bc_loss_eq8_mean_over_demo_samples_with_q_filter():
    pi = torch.tensor([[0.0, 0.0], [1.0, 1.0], [0.5, 0.0]])
    a = torch.tensor([[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]])
    is_demo = torch.tensor([True, True, False])
    # squared errors: 1, 1, 0.25 (not a demo) -> (1 + 1) / 2 demos
    assert float(L.bc_loss(pi, a, is_demo)) == pytest.approx(1.0)
    q_demo, q_pi = torch.tensor([2.0, 0.0, 5.0]), torch.tensor([1.0, 1.0, 0.0])
    mask = L.q_filter(q_demo, q_pi)
    assert mask.tolist() == [1.0, 0.0, 1.0]
    # the filter keeps sample 0 only; the normaliser stays the number of demo samples
    assert float(L.bc_loss(pi, a, is_demo, mask)) == pytest.approx(0.5)
    assert float(L.bc_loss(pi, a, torch.zeros(3, dtype=torch.bool))) == 0.0


def test_entropy_loss_raises_alpha_when_entropy_below_target():
    log_alpha = torch.tensor(0.0, requires_grad=True)
    log_prob = torch.tensor([3.0, 3.0])  # entropy -3, below the target of -1 (target_entropy = -1)
    L.entropy_loss(log_alpha, log_prob, target_entropy=-1.0).backward()
    # d/dlog_alpha of -(log_alpha (3 - 1)) = -2: gradient descent increases alpha
    assert float(log_alpha.grad) == pytest.approx(-2.0)


def test_total_losses_eq7_eq9():
    assert float(L.total_critic_loss(torch.tensor(1.0), torch.tensor(2.0), 0.5)) == 2.0
    assert float(L.total_actor_loss(torch.tensor(1.0), torch.tensor(2.0), 2.0)) == 5.0
    assert float(L.total_critic_loss(torch.tensor(1.0), None, 0.5)) == 1.0


def test_l2_on_weights_only():
    net = torch.nn.Linear(2, 1)
    groups = L.l2_decay_groups(net, 0.1)
    decayed = {id(p) for g in groups if g["weight_decay"] > 0 for p in g["params"]}
    assert decayed == {id(net.weight)}
    # one SGD step on a zero loss moves weights by -lr * l2 * w (the gradient of l2/2 ||W||^2) only
    opt = torch.optim.SGD(groups, lr=1.0)
    w0, b0 = net.weight.detach().clone(), net.bias.detach().clone()
    (net(torch.zeros(1, 2)).sum() * 0).backward()
    opt.step()
    assert torch.allclose(net.weight, w0 * (1 - 0.1))
    assert torch.equal(net.bias.detach(), b0)
