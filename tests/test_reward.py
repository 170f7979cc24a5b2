"""Eq. (26) by hand."""

import pytest
import torch

from ahc.envs import compensation_reward, squared_reward


@pytest.mark.parametrize(
    "e,edot,expected",
    [(0.0, 0.0, 1.0), (0.01, -0.2, 1 - 0.2 - 0.2), (-0.05, 0.1, 1 - 1.0 - 0.1),
     (0.0501, 0.0, -0.501), (-0.3, 0.5, -3.0 - 1.0), (2.0, -1.0, -20.0 - 2.0)],
)
def test_reward_by_hand(e, edot, expected):
    r = compensation_reward(torch.tensor([e]), torch.tensor([edot]))
    assert r.item() == pytest.approx(expected, abs=1e-6)


def test_reward_keeps_shape_and_dtype():
    c = torch.zeros(3, 5, dtype=torch.float64)
    r = compensation_reward(c, c)
    assert r.shape == (3, 5) and r.dtype == torch.float64 and (r == 1).all()


@pytest.mark.parametrize("e,scale,expected", [(0.0, 0.05, 0.0), (0.1, 0.05, -4.0), (-0.02, 0.01, -4.0),
                                              (0.3, 0.1, -9.0)])
def test_squared_reward_by_hand(e, scale, expected):
    assert squared_reward(torch.tensor([e]), scale).item() == pytest.approx(expected, rel=1e-6)


def test_squared_reward_prefers_a_spread_error_where_eq26_prefers_it_concentrated():
    """0.2 m at one step and none at the next, or 0.1 m at both (no rate error): by hand, eq. (26)
    gives -10 * 0.2 + 1 = -1 and 2 * (-10 * 0.1) = -2, the squared reward -(0.2 / 0.05)^2 = -16 and
    2 * -(0.1 / 0.05)^2 = -8."""
    one, two = torch.tensor([0.2, 0.0]), torch.tensor([0.1, 0.1])
    zero = torch.zeros(2)
    assert compensation_reward(one, zero).sum().item() == pytest.approx(-1.0)
    assert compensation_reward(two, zero).sum().item() == pytest.approx(-2.0)
    assert squared_reward(two, 0.05).sum().item() == pytest.approx(-8.0)
    assert squared_reward(one, 0.05).sum().item() == pytest.approx(-16.0)
