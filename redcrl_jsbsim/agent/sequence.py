"""History windows as the networks read them, and the masked (Bi-)LSTM over them.

A :class:`Window` is one batch of left-padded windows (``obs_hist (B, L,
obs_dim)``, ``act_hist (B, L, act_dim)``, ``mask (B, L)``, True = real step).
What every network reading it needs -- the LSTM input with its padding
indicator, the index of each row's first real step -- is built once per window
and shared, so the target actor and the twin target critics (or the twin
critics) build it once between them.

:class:`MaskedLSTM` runs each layer, both directions, as one ``torch.lstm``
call over the whole window, padding included, and makes the padding neutral
instead of moving it out of the way (the earlier formulation gathered every row
so its real steps came first, ran each direction separately, flipped the
backward direction and gathered the outputs back: ten tensor ops a layer that
cost more than the LSTM kernels). The input carries one extra channel, 1 at a
padded step and 0 at a real one, whose weight in ``W_ih`` is ``SATURATED``
(-1e4) for the input and forget gates and 0 for the cell and output gates;
padded inputs are zeroed. At a padded step the input and forget gates are
therefore sigmoid(-1e4 + ...) == 0 exactly (float16/32/64), so
``c = 0 * c_prev + 0 * g = 0`` and ``h = o * tanh(0) = 0``:

- the forward direction reaches its first real step in the zero state, exactly
  as if the window began there, and its state after the last step (always
  real: padding is on the left) is the summary;
- the backward direction has seen every real step before its first padded
  one; its summary is its output at the first real step;
- every output at a padded step is exactly 0, so a next layer sees zeros there
  and the same indicator makes it neutral again;
- no gradient flows into or through a padded step (each gate derivative there
  has a factor sigmoid(-1e4) = 0 or tanh(0) = 0).

The summary is the hidden state after the last real step of each direction,
as an ``nn.LSTM`` 's ``h_n`` on the unpadded row (tested to 1e-6, values and
gradients). The weights stay in one-layer ``nn.LSTM`` modules per direction and
layer (their layout, initialisation and state-dict keys; checkpoints of the
earlier formulation load unchanged); the pad column is a constant, not a
parameter.
"""

from __future__ import annotations

from functools import cached_property

import torch
from torch import nn

SATURATED = -1.0e4
"""Pad-channel weight of the input and forget gates: sigmoid(SATURATED + any sane pre-activation) == 0 exactly."""


class Window:
    """One batch of history windows; what several networks read from it is built once."""

    def __init__(self, obs_hist: torch.Tensor, act_hist: torch.Tensor, mask: torch.Tensor) -> None:
        self.obs_hist = obs_hist
        self.act_hist = act_hist
        self.mask = mask
        self._inputs: dict[int, torch.Tensor] = {}
        self._first_real: dict[int, torch.Tensor] = {}

    @property
    def now(self) -> torch.Tensor:
        """The current observation (B, obs_dim): the last step of every window."""
        return self.obs_hist[:, -1]

    @cached_property
    def padding(self) -> torch.Tensor:
        """(L, B, 1) bool, True at padded steps (time-major, the layout the LSTM kernels run in)."""
        return ~self.mask.t().unsqueeze(-1)

    def lstm_input(self, skip: int) -> torch.Tensor:
        """(obs[skip:], a_prev) per step, zero at padded steps, plus the pad channel, time-major:
        (L, B, obs_dim - skip + act_dim + 1)."""
        if skip not in self._inputs:
            steps = torch.cat([self.obs_hist[..., skip:], self.act_hist], dim=-1).transpose(0, 1)
            steps = steps.masked_fill(self.padding, 0.0)
            self._inputs[skip] = torch.cat([steps, self.padding.to(steps.dtype)], dim=-1)
        return self._inputs[skip]

    def first_real(self, hidden: int) -> torch.Tensor:
        """(1, B, hidden) time index of each row's first real step, for gathering from (L, B, hidden) outputs."""
        if hidden not in self._first_real:
            first = self.padding.sum(dim=0, keepdim=True)  # (1, B, 1): the number of padded steps
            self._first_real[hidden] = first.expand(1, -1, hidden)
        return self._first_real[hidden]


class MaskedLSTM(nn.Module):
    """(Bi-)LSTM over left-padded windows whose padding never influences the summary (see the module docstring).

    ``forward_layers[d]`` / ``backward_layers[d]`` are one-layer ``nn.LSTM`` s holding layer ``d`` of each
    direction; :meth:`summarize` runs them with the pad channel appended to ``W_ih``.
    """

    def __init__(self, in_dim: int, hidden: int, layers: int = 1, bidirectional: bool = True) -> None:
        super().__init__()
        if layers < 1 or hidden < 1:
            raise ValueError("MaskedLSTM needs hidden >= 1 and layers >= 1")
        self.hidden = hidden
        self.bidirectional = bidirectional
        self.directions = 2 if bidirectional else 1
        self.out_dim = hidden * self.directions
        widths = [in_dim] + [self.out_dim] * (layers - 1)
        self.forward_layers = nn.ModuleList(nn.LSTM(w, hidden, batch_first=True) for w in widths)
        self.backward_layers = (
            nn.ModuleList(nn.LSTM(w, hidden, batch_first=True) for w in widths) if bidirectional else None
        )
        pad_column = torch.zeros(4 * hidden, 1)
        pad_column[: 2 * hidden] = SATURATED  # gate order i, f, g, o
        self.register_buffer("pad_column", pad_column, persistent=False)

    def forward(self, x: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
        """x (B, L, F), mask (B, L) left padding, at least one real step per row -> (B, out_dim)."""
        window = Window(x, x.new_zeros(*x.shape[:2], 0), mask)
        return self.summarize(window.lstm_input(0), window)

    def summarize(self, inputs: torch.Tensor, window: Window) -> torch.Tensor:
        """Summary (B, out_dim) of ``inputs`` = ``window.lstm_input(skip)`` for the skip this LSTM reads."""
        h0 = inputs.new_zeros(self.directions, inputs.shape[1], self.hidden)
        x = inputs
        for depth, fwd in enumerate(self.forward_layers):
            weights = self._weights(fwd)
            if self.backward_layers is not None:
                weights += self._weights(self.backward_layers[depth])
            out, h_n, _ = torch.lstm(x, (h0, h0), weights, True, 1, 0.0, torch.is_grad_enabled(),
                                     self.bidirectional, False)  # time-major: no layout copies
            if depth + 1 < len(self.forward_layers):
                x = torch.cat([out, inputs[..., -1:]], dim=-1)  # outputs are 0 at padding; the pad channel again
        if self.backward_layers is None:
            return h_n[0]
        backward_summary = out[..., self.hidden :].gather(0, window.first_real(self.hidden))[0]
        return torch.cat([h_n[0], backward_summary], dim=-1)

    def _weights(self, layer: nn.LSTM) -> list[torch.Tensor]:
        return [torch.cat([layer.weight_ih_l0, self.pad_column], dim=1), layer.weight_hh_l0,
                layer.bias_ih_l0, layer.bias_hh_l0]
