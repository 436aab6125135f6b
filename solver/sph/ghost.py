"""The no-slip ghost of a dummy wall particle: the velocity it takes so that the wall condition holds at the wall.

The viscous operator, the wall friction and the velocity smoothing all extrapolate across the wall with the same
factor: the ghost of a wall particle b, seen from fluid particle a, moves at v_w + beta (v_w - v_a) with
beta = 1 + d_w / h_a, d_w the dummy's depth below the wall and h_a the fluid particle's height above it (Morris,
Fox & Zhu 1997), h_a floored at MIN_HEIGHT spacings so that a particle touching the wall gets no unbounded factor.
"""
from numba import njit

MIN_HEIGHT = 0.5  # in r0: fluid heights above a wall below this count as this, in the ghost extrapolation


@njit(cache=True, inline="always")
def ghost_beta(k, b, dx, normal, depth, h_min):
    """beta = 1 + d_w / h_a of the no-slip ghost for the pair k = (a, b), h_a floored at h_min (m)."""
    h_a = normal[b, 0] * dx[k, 0] + normal[b, 1] * dx[k, 1] + normal[b, 2] * dx[k, 2] - depth[b]
    return 1.0 + depth[b] / max(h_a, h_min)
