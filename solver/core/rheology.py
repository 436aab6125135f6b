"""Constitutive models: the effective viscosity mu(gamma_dot) of paper Eqs. (2) and (5).

tau = 2 mu(gamma_dot) d, with d = (grad v + grad v^T) / 2 the rate of
deformation and the shear rate taken as

    gamma_dot = sqrt(2 d:d),

the invariant that equals |du/dy| in simple shear u = u(y). The paper writes
gamma_dot = sqrt(tr(d^2) / 2), which is half of that in simple shear; with that
invariant Eq. (5), tau = 2 mu d, would not reduce to Eq. (2) in simple shear,
so we read it as a misprint. A Bingham channel flow tells the two apart: with
the paper's invariant the shear stress would be eta gamma_dot + 2 tau0, an
effective yield stress of 2 tau0, and the plug half-width 2 tau0 / (rho f)
instead of tau0 / (rho f) (the verification case of issue 3 is to show it).

Models, chosen by name in ``viscosity.model`` (SI: Pa s, Pa, s):
  newtonian         mu = eta
  bingham           mu = eta + tau0 (1 - exp(-m gamma_dot)) / gamma_dot  (Papanastasiou,
                    Eq. (5); mu -> eta + m tau0 as gamma_dot -> 0)
  herschel-bulkley  mu = K gamma_dot^(n-1) + tau0 (1 - exp(-m gamma_dot)) / gamma_dot,
                    K = eta (the plastic viscosity), n = material.flow_index;
                    the power law is evaluated at max(gamma_dot, 1/m) so that it
                    stays finite for n < 1.
"""
import numpy as np
from numba import njit, prange


@njit(cache=True, parallel=True)
def shear_rate(grad, fluid):
    """gamma_dot = sqrt(2 d:d) per particle (1/s) from the velocity gradient (N, 3, 3)."""
    n = grad.shape[0]
    out = np.zeros(n)
    for a in prange(n):
        if not fluid[a]:
            continue
        acc = 0.0
        for i in range(3):
            for j in range(3):
                dij = 0.5 * (grad[a, i, j] + grad[a, j, i])
                acc += dij * dij
        out[a] = np.sqrt(2.0 * acc)
    return out


@njit(cache=True, inline="always")
def _papanastasiou(gd, tau0, m):
    """tau0 (1 - exp(-m gd)) / gd, with its limit tau0 m at gd -> 0 (Pa s)."""
    x = m * gd
    if x < 1e-8:
        return tau0 * m * (1.0 - 0.5 * x)
    return tau0 * -np.expm1(-x) / gd


@njit(cache=True, parallel=True)
def _bingham(gd, eta, tau0, m, n_index):
    out = np.empty(gd.shape[0])
    for a in prange(gd.shape[0]):
        out[a] = eta + _papanastasiou(gd[a], tau0, m)
    return out


@njit(cache=True, parallel=True)
def _herschel_bulkley(gd, eta, tau0, m, n_index):
    out = np.empty(gd.shape[0])
    floor = 1.0 / m
    for a in prange(gd.shape[0]):
        out[a] = eta * max(gd[a], floor) ** (n_index - 1.0) + _papanastasiou(gd[a], tau0, m)
    return out


@njit(cache=True)
def _newtonian(gd, eta, tau0, m, n_index):
    return np.full(gd.shape[0], eta)


MODELS = {"newtonian": _newtonian, "bingham": _bingham, "herschel-bulkley": _herschel_bulkley}


class Rheology:
    """mu(gamma_dot) of one named model with the material's parameters."""

    def __init__(self, model, eta, tau0, m, flow_index):
        self.name = model
        self._mu = MODELS[model]
        self.eta, self.tau0, self.m, self.n = float(eta), float(tau0), float(m), float(flow_index)

    def viscosity(self, gamma_dot):
        """Effective viscosity (Pa s) per particle."""
        return self._mu(gamma_dot, self.eta, self.tau0, self.m, self.n)

    def yielded(self, gamma_dot, mu):
        """Mask of yielded particles: where the stress mu gamma_dot reaches tau0."""
        return mu * gamma_dot >= self.tau0
