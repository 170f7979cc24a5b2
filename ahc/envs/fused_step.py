"""One control step of the batched env on CPU as a single compiled loop (numba).

The torch path of ``HeaveCompensationEnv._step`` is some 40 tensor operations, each a separate pass
over the batch with its own dispatch; on CPU this kernel does the same arithmetic in one call:
the winch's ZOH step with the clamped swash angle (``WinchStepper``'s pre-multiplied maps), the
measured observation and the reward of eq. (26). Inputs are the envs' current samples as
feature-major (channels, B) arrays; zero-row arrays stand for an absent source. Tested equal to the
torch path (tests/test_env.py).
"""

from __future__ import annotations

import numba
import numpy as np


# No NaN reaches the kernel (actions are checked first, records when loaded): "nnan" lets min/max
# vectorise; "contract" allows fused multiply-adds.
@numba.njit(cache=True, nogil=True, fastmath={"nnan", "ninf", "nsz", "contract"})
def env_step(x, u, pg, w_x, w_p, w_d, c, lim, u_max, d, heave, heave_ahead, noise, ref, preview, dt,
             reward_threshold, slopes, offsets, reward_scale, x_out, obs_out, reward_out):  # pragma: no cover
    """Advance the states x (4, B) under actions u (B,) [-] and write, for the step's end,
    x_out (4, B), obs_out (4 + P, B) and reward_out (B,).

    pg (n, 2): swash sub-step weights, p_j = clamp(pg[j, 0] clamp(p_0) + pg[j, 1] u); w_x (4, 4),
    w_p (4, n), w_d (4, 1), c (4, 1): x_out = c + w_x x + w_p p + w_d d (feature-major maps);
    lim: swash bound; u_max: action bound (u is clamped to it); d (0 or 1, B): disturbance
    acceleration [m/s^2]; heave (2, B): true [z_winch, zdot_winch] at the step's end; heave_ahead
    (0 or 1, B): z_winch one step later (the forward-difference rate); noise (0 or 2, B),
    ref (0 or 2, B), preview (P, B): the sources' current samples; dt [s]; reward_threshold,
    slopes (2, 2), offsets (2, 1): eq. (26) as in ``ahc.envs.reward``; reward_scale [m]: > 0 gives
    the squared reward -(e / reward_scale)^2 instead (``ahc.envs.reward.squared_reward``). Scalars and arrays share
    x's dtype. Loops run over the batch, one row at a time, so that they vectorise.
    """
    n, batch = pg.shape[0], x.shape[1]
    ub, p0 = np.empty(batch, dtype=x.dtype), np.empty(batch, dtype=x.dtype)
    x0, x1, x2, x3 = x[0], x[1], x[2], x[3]
    y0, y1, y2, y3 = x_out[0], x_out[1], x_out[2], x_out[3]
    for b in range(batch):
        ub[b] = min(max(u[b], -u_max), u_max)
        p0[b] = min(max(x0[b], -lim), lim)
    for i in range(4):
        y, ci, a0, a1, a2, a3 = x_out[i], c[i, 0], w_x[i, 0], w_x[i, 1], w_x[i, 2], w_x[i, 3]
        for b in range(batch):
            y[b] = ci + a0 * x0[b] + a1 * x1[b] + a2 * x2[b] + a3 * x3[b]
        if d.shape[0]:
            wd, db = w_d[i, 0], d[0]
            for b in range(batch):
                y[b] += wd * db[b]
    for j in range(n):
        g0, g1 = pg[j, 0], pg[j, 1]
        q0, q1, q2, q3 = w_p[0, j], w_p[1, j], w_p[2, j], w_p[3, j]
        for b in range(batch):
            p = min(max(g0 * p0[b] + g1 * ub[b], -lim), lim)
            y0[b] += q0 * p
            y1[b] += q1 * p
            y2[b] += q2 * p
            y3[b] += q3 * p
    s00, s01, s10, s11 = slopes[0, 0], slopes[0, 1], slopes[1, 0], slopes[1, 1]
    o0, o1 = offsets[0, 0], offsets[1, 0]
    z, zdot = heave[0], heave[1]
    z_w, zdot_w, obs_z, obs_zdot = obs_out[0], obs_out[1], obs_out[2], obs_out[3]
    for b in range(batch):  # the true compensated motion, then what the sensors report
        z_w[b], zdot_w[b] = y3[b], y2[b]
        obs_z[b], obs_zdot[b] = z[b], zdot[b]
    if ref.shape[0]:
        r, rdot = ref[0], ref[1]
        for b in range(batch):
            z_w[b] -= r[b]
            zdot_w[b] -= rdot[b]
    if reward_scale > 0:
        for b in range(batch):
            e = (z_w[b] + z[b]) / reward_scale
            reward_out[b] = -e * e
    else:
        for b in range(batch):
            e, edot = abs(z_w[b] + z[b]), abs(zdot_w[b] + zdot[b])
            reward_out[b] = (o0 + s00 * e + s01 * edot) if e <= reward_threshold else (o1 + s10 * e + s11 * edot)
    if noise.shape[0]:
        n_z, n_zdot = noise[0], noise[1]
        for b in range(batch):
            z_w[b] += n_z[b]
            zdot_w[b] += n_zdot[b]
    if heave_ahead.shape[0]:
        z_next = heave_ahead[0]
        for b in range(batch):
            obs_zdot[b] = (z_next[b] - z[b]) / dt
    for q in range(preview.shape[0]):
        obs_out[4 + q] = preview[q]
