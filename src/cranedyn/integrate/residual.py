"""The equations of one time step, written once for every solver path.

The generalized-alpha predictor and corrector (``scheme.py``) and the step residual

    R = [M qdd + F + Phi_q^T lambda;  Phi / beta']

(``dynamics.py``) are compiled kernels here, and every path uses them: the sparse
``MechanicalSystem`` path of ``dynamics._step``, the composed ``StepOperator`` path and
a system's own one-call residual (the crane's, ``system.crane``), which computes its
forces, M qdd and Phi and hands them to ``saddle_residual``. As OpenSees' integrators
do, the system provides forces, tangent and mass; the integrator forms the step.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def alpha_predictor(h, am, af, beta, gamma, q, v, qdd, a, base):
    """The parts of the new q, v, a that the state at t_n fixes (``scheme.py``), rows of
    base (3, n): q_base = q + h v + h^2 (1/2 - beta) a, v_base = v + h (1 - gamma) a,
    a_base = (alpha_f qdd - alpha_m a) / (1 - alpha_m)."""
    cq = h * h * (0.5 - beta)
    cv = h * (1.0 - gamma)
    for i in range(q.shape[0]):
        base[0, i] = q[i] + h * v[i] + cq * a[i]
        base[1, i] = v[i] + cv * a[i]
        base[2, i] = (af * qdd[i] - am * a[i]) / (1.0 - am)


@njit(cache=True)
def alpha_corrector(qdd, r, cq, cv, base, qva):
    """q, v, a (rows of qva (3, n)) of the true accelerations qdd (the first n entries
    of the unknown): a = a_base + r qdd, q = q_base + h^2 beta a, v = v_base + h gamma a
    (r = (1 - alpha_f)/(1 - alpha_m), cq = h^2 beta, cv = h gamma)."""
    for i in range(qva.shape[1]):
        a = base[2, i] + r * qdd[i]
        qva[0, i] = base[0, i] + cq * a
        qva[1, i] = base[1, i] + cv * a
        qva[2, i] = a


@njit(cache=True)
def saddle_residual(Mq, F, G, lam, phi, bp, q, R):
    """R = [M qdd + F + Phi_q^T lambda; Phi / beta'] (G = Phi_q (m, n) dense; m = 0: no
    constraint rows); returns the force scale max(max |F|, max |M qdd|) and max |q|
    (the inputs of ``newton.force_scale``)."""
    n = Mq.shape[0]
    m = G.shape[0]
    fmax = 0.0
    qmax = 0.0
    for i in range(n):
        fmax = max(fmax, abs(F[i]), abs(Mq[i]))
        qmax = max(qmax, abs(q[i]))
        acc = 0.0
        for c in range(m):
            acc += G[c, i] * lam[c]
        R[i] = Mq[i] + F[i] + acc
    for c in range(m):
        R[n + c] = phi[c] / bp
    return fmax, qmax


NO_ROWS = np.zeros((0, 0))  # G of an unconstrained system
NO_ROWS.flags.writeable = False
