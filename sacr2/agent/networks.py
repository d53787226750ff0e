"""Actor and critic networks, each written once as a pure function of its parameters.

``ensemble_critic_apply`` and ``tanh_gaussian_apply`` are what the update differentiates
(``sacr2.agent.update``, eagerly or under ``torch.compile``); the modules hold the parameters in
the layout those functions read, and their ``forward``/``sample`` call the same functions.

The critics live in one module whose layers are batched over the ensemble (one ``baddbmm`` per
layer instead of one matmul per member and layer): fewer, larger ops are what make the update
fast on a CPU.
"""
from __future__ import annotations

import math

import torch
from torch import Tensor, nn
from torch.nn import functional as F

LOG_STD_MIN, LOG_STD_MAX = -5.0, 2.0
# flax.linen.LayerNorm's epsilon: RLPD's critics (rfcl/models/mlp.py) are flax MLPs
LAYER_NORM_EPS = 1e-6


def mlp(sizes: list[int]) -> nn.Sequential:
    layers: list[nn.Module] = []
    for i, (a, b) in enumerate(zip(sizes[:-1], sizes[1:])):
        layers.append(nn.Linear(a, b))
        if i < len(sizes) - 2:
            layers.append(nn.ReLU())
    return nn.Sequential(*layers)


class EnsembleLinear(nn.Module):
    """``ensemble`` independent linear layers applied in one batched matmul: [E, B, in] -> [E, B, out]."""

    def __init__(self, ensemble: int, in_features: int, out_features: int) -> None:
        super().__init__()
        self.weight = nn.Parameter(torch.empty(ensemble, in_features, out_features))
        self.bias = nn.Parameter(torch.empty(ensemble, 1, out_features))
        # The same initialisation nn.Linear uses, per member.
        bound = 1.0 / math.sqrt(in_features)
        nn.init.uniform_(self.weight, -bound, bound)
        nn.init.uniform_(self.bias, -bound, bound)


class EnsembleLayerNorm(nn.Module):
    """A LayerNorm per member, its gain and offset [E, 1, H] (``torch.nn.LayerNorm``'s init: 1, 0)."""

    def __init__(self, ensemble: int, features: int) -> None:
        super().__init__()
        self.weight = nn.Parameter(torch.ones(ensemble, 1, features))
        self.bias = nn.Parameter(torch.zeros(ensemble, 1, features))


def ensemble_critic_apply(params: list[Tensor] | tuple[Tensor, ...], obs: Tensor, action: Tensor,
                          layer_norm: bool = False) -> Tensor:
    """Q_1..E(s, a) [E, B] from the parameters ``EnsembleCritic.params`` lists:
    h = relu(LN(h W + b)) per hidden layer (LN only with ``layer_norm``, as RLPD's critics:
    Dense -> LayerNorm -> activation, rfcl/models/mlp.py), then the linear output layer."""
    per_hidden = 4 if layer_norm else 2
    hidden = (len(params) - 2) // per_hidden
    h = torch.cat([obs, action], dim=-1).expand(params[0].shape[0], -1, -1)
    for i in range(hidden):
        w, b = params[per_hidden * i], params[per_hidden * i + 1]
        h = torch.baddbmm(b, h, w)
        if layer_norm:
            gain, offset = params[per_hidden * i + 2], params[per_hidden * i + 3]
            h = torch.addcmul(offset, F.layer_norm(h, h.shape[-1:], eps=LAYER_NORM_EPS), gain)
        h = torch.relu(h)
    return torch.baddbmm(params[-1], h, params[-2]).squeeze(-1)


class EnsembleCritic(nn.Module):
    """Q_phi_1 ... Q_phi_E(s, a) in one module; ``forward`` returns [E, B]."""

    def __init__(self, obs_dim: int, act_dim: int, hidden: list[int], ensemble: int = 2,
                 layer_norm: bool = False) -> None:
        super().__init__()
        sizes = [obs_dim + act_dim, *hidden, 1]
        self.ensemble = ensemble
        self.layer_norm = layer_norm
        self.layers = nn.ModuleList(EnsembleLinear(ensemble, a, b) for a, b in zip(sizes[:-1], sizes[1:]))
        self.norms = nn.ModuleList(EnsembleLayerNorm(ensemble, h) for h in hidden) if layer_norm else nn.ModuleList()
        # the parameters in the order ensemble_critic_apply reads them, as a plain list: the hot
        # path skips nn.Module's attribute lookup
        self._modules_in_order: list[nn.Module] = []
        for i, layer in enumerate(self.layers):
            self._modules_in_order.append(layer)
            if layer_norm and i < len(hidden):
                self._modules_in_order.append(self.norms[i])

    def forward(self, obs: Tensor, action: Tensor) -> Tensor:
        return ensemble_critic_apply(self.params(), obs, action, self.layer_norm)

    def params(self) -> tuple[Tensor, ...]:
        """(W_1, b_1, [g_1, o_1,] ..., W_L, b_L), read from the layers at each call."""
        return tuple(t for m in self._modules_in_order for t in (m._parameters["weight"], m._parameters["bias"]))


def tanh_gaussian_apply(params: list[Tensor] | tuple[Tensor, ...], obs: Tensor,
                        eps: Tensor) -> tuple[Tensor, Tensor, Tensor]:
    """The reparameterised sample a~(s, eps) (paper eq. 5) from the parameters (W_1, b_1, ...,
    W_head, b_head) and the noise: (a = tanh(mu + sigma eps), log pi(a|s), tanh(mu)).

    log pi(a|s) = sum_i [log N(eps_i; 0, 1) - log sigma_i - log(1 - tanh(u_i)^2)], u = mu + sigma eps,
    with log(1 - tanh(u)^2) = 2 (log 2 - u - softplus(-2u)) for stability.
    """
    weights, biases = params[0::2], params[1::2]
    h = obs
    for w, b in zip(weights[:-1], biases[:-1]):
        h = torch.relu(F.linear(h, w, b))
    mu, log_std = F.linear(h, weights[-1], biases[-1]).chunk(2, dim=-1)
    log_std = log_std.clamp(LOG_STD_MIN, LOG_STD_MAX)
    u = mu + log_std.exp() * eps
    gaussian, log_jacobian = tanh_gaussian_log_prob_terms(eps, log_std, u)
    log_prob = gaussian.sum(-1)
    log_prob = log_prob - log_jacobian.sum(-1)
    return torch.tanh(u), log_prob, torch.tanh(mu)


def tanh_gaussian_log_prob_terms(eps: Tensor, log_std: Tensor, u: Tensor) -> tuple[Tensor, Tensor]:
    """The two per-dimension terms of log pi(a|s) (paper eq. 5's sample, a = tanh(u), u = mu + sigma eps):
    log N(eps_i; 0, 1) - log sigma_i, and the tanh's log-Jacobian log(1 - tanh(u_i)^2).
    log pi(a|s) = sum_i (first_i - second_i); kept apart so a reader can see each dimension's share."""
    return -0.5 * eps.pow(2) - log_std - 0.5 * math.log(2 * math.pi), 2.0 * (math.log(2.0) - u - F.softplus(-2.0 * u))


class TanhGaussianActor(nn.Module):
    """pi_theta(a|s): a = tanh(mu + sigma * eps), actions in [-1, 1] (ManiSkill's normalised actions)."""

    def __init__(self, obs_dim: int, act_dim: int, hidden: list[int]) -> None:
        super().__init__()
        self.trunk = mlp([obs_dim, *hidden])
        self.trunk.append(nn.ReLU())
        self.head = nn.Linear(hidden[-1], 2 * act_dim)
        # a plain list: the hot path skips nn.Module's attribute lookup
        self._linears = [m for m in self.trunk if isinstance(m, nn.Linear)] + [self.head]

    def forward(self, obs: Tensor) -> tuple[Tensor, Tensor]:
        mu, log_std = self.head(self.trunk(obs)).chunk(2, dim=-1)
        return mu, log_std.clamp(LOG_STD_MIN, LOG_STD_MAX)

    def sample(self, obs: Tensor) -> tuple[Tensor, Tensor]:
        """A reparameterised sample and its log-probability, the noise drawn here (``randn``)."""
        eps = torch.randn(obs.shape[0], self.head.out_features // 2, dtype=obs.dtype, device=obs.device)
        action, log_prob, _ = tanh_gaussian_apply(self.params(), obs, eps)
        return action, log_prob

    def deterministic(self, obs: Tensor) -> Tensor:
        """pi_theta(s): the policy's mean action, used by L_BC and for evaluation rollouts."""
        return torch.tanh(self(obs)[0])

    @torch.no_grad()
    def act(self, obs: Tensor, deterministic: bool = False) -> Tensor:
        """An action for acting (no log-probability, no autograd, no module calls): tanh(mu) or
        tanh(mu + sigma eps), drawing eps as ``sample`` does. Kept apart from
        ``tanh_gaussian_apply`` because it runs at every env step and skips the log-probability;
        every committed record acted through exactly these ops."""
        params = self.params()
        h = obs
        for w, b in zip(params[0:-2:2], params[1:-2:2]):
            h = torch.addmm(b, h, w.t()).relu_()
        mu, log_std = torch.addmm(params[-1], h, params[-2].t()).chunk(2, dim=-1)
        if deterministic:
            return mu.tanh_()
        eps = torch.randn_like(mu)
        return torch.addcmul(mu, log_std.clamp(LOG_STD_MIN, LOG_STD_MAX).exp_(), eps).tanh_()

    def params(self) -> tuple[Tensor, ...]:
        """(W_1, b_1, ..., W_head, b_head), read from the layers at each call."""
        return tuple(t for m in self._linears for t in (m._parameters["weight"], m._parameters["bias"]))
