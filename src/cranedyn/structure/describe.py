"""Automatic one-line descriptions of mode shapes from their kinetic-energy distribution.

Kinetic energy is measured with the lumped nodal masses m_n (row sums of the consistent
mass, i.e. M times a rigid translation). A mode's motion is split into

1. the rigid motion of the crane top (head, jib, counter-jib, cab) implied by the
   motion of the stiff head, fitted by mass-weighted least squares on the head nodes,
   u ~ t + w x (X - X_head): its surge t_x and pitch w_y are
   what the mast's bending in x drives, t_y and roll w_x the bending in y, w_z the
   mast's torsion (slewing), t_z its axial motion;
2. the motion of the mast itself, per level: mean ux, uy (bending) and the rotation
   about the mast axis (torsion);
3. the deformation of each arm relative to that rigid top motion, per panel station:
   mean uz (vertical bending), mean uy (lateral bending), rotation about the arm's
   axis (torsion), mean ux (axial).

Each candidate label gets the energy of its parts; the two largest make the
description, with their share of the total, e.g. "1st mast bending in x (61 %) +
1st jib vertical bending (22 %)". The order of a bending mode is the number of sign
changes of the station means along the part, plus one.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from .assembly import rigid_translation
from .model import NDOF_NODE, StructureModel

_NAMES = {"jib": "jib", "counter_jib": "counter-jib"}


def node_groups(model: StructureModel) -> np.ndarray:
    """Part label of each node (that of the first element using it)."""
    lab = np.empty(model.n_nodes, dtype=object)
    lab[:] = ""
    for e in range(model.n_elements - 1, -1, -1):
        lab[model.elements[e]] = model.element_group[e]
    return lab


def _ordinal(k: int) -> str:
    return {1: "1st", 2: "2nd", 3: "3rd"}.get(k, f"{k}th")


def _stations(coord, tol=0.05):
    """Group indices by coordinate (rounded to tol)."""
    key = np.round(np.asarray(coord) / tol).astype(int)
    uk, inv = np.unique(key, return_inverse=True)
    return uk * tol, inv


def _order(mean: np.ndarray) -> int:
    big = np.abs(mean) > 0.1 * max(np.abs(mean).max(), 1e-300)
    s = np.sign(mean[big])
    return 1 + int(np.sum(s[1:] != s[:-1]))


def _section_motion(m, r2d, u2d, inv, nst):
    """Per station: mass-weighted mean of u2d (k,2) and rotation about the station centre."""
    W = np.bincount(inv, m, nst)
    mean = (
        np.column_stack([np.bincount(inv, m * u2d[:, c], nst) for c in range(2)])
        / np.maximum(W, 1e-300)[:, None]
    )
    cen = (
        np.column_stack([np.bincount(inv, m * r2d[:, c], nst) for c in range(2)])
        / np.maximum(W, 1e-300)[:, None]
    )
    r = r2d - cen[inv]
    d = u2d - mean[inv]
    J = np.bincount(inv, m * (r**2).sum(1), nst)
    th = np.bincount(inv, m * (r[:, 0] * d[:, 1] - r[:, 1] * d[:, 0]), nst) / np.maximum(J, 1e-300)
    return W, mean, J, th


class ModeClassifier:
    """Precomputed masses and part membership for describing many modes of one model."""

    def __init__(self, model: StructureModel, M: sp.spmatrix):
        self.model = model
        self.m = (M @ rigid_translation(model, (1.0, 0.0, 0.0)))[0::NDOF_NODE]
        self.groups = node_groups(model)
        X = model.nodes
        self.top = np.isin(self.groups, ["head", "jib", "counter_jib", "cab"])
        self.has_top = bool(self.top.any()) and bool((self.groups == "mast").any())
        if self.has_top:
            hp = model.named_points.get("head_top")
            self.c = model.point_position("head_top") if hp else X[self.top].mean(0)
            # rigid-motion basis (3k x 6) on the top nodes: translations and rotations about c
            self.A = self._basis(X[self.top] - self.c)
            # the fit uses the stiff head only: its motion is what the mast top does
            self.head = self.groups == "head"
            if not self.head.any():
                self.head = self.top
            Ah = self._basis(X[self.head] - self.c).reshape(-1, 6)
            W = np.repeat(self.m[self.head], 3)
            self.fit = np.linalg.solve(
                Ah.T @ (W[:, None] * Ah), (Ah * W[:, None]).T
            )  # (6, 3k_head)

    @staticmethod
    def _basis(r):
        A = np.zeros((len(r), 3, 6))
        A[:, :, :3] = np.eye(3)
        for a, e in enumerate(np.eye(3)):
            A[:, :, 3 + a] = np.cross(e, r)
        return A

    def describe(self, phi: np.ndarray) -> tuple[str, dict]:
        _model, m, X = self.model, self.m, self.model.nodes
        u = phi.reshape(-1, NDOF_NODE)[:, :3].copy()
        E = {}
        mast = self.groups == "mast"
        if self.has_top:
            q = self.fit @ u[self.head].ravel()
            Ar = self.A  # (k,3,6)
            mt = m[self.top]
            comp = [float(np.sum(mt * np.sum((Ar[:, :, i] * q[i]) ** 2, 1))) for i in range(6)]
            E["mast bending in x"] = comp[0] + comp[4]
            E["mast bending in y"] = comp[1] + comp[3]
            E["mast axial"] = comp[2]
            E["mast torsion (slewing)"] = comp[5]
            u_rel = u.copy()
            u_rel[self.top] -= np.einsum("kij,j->ki", Ar, q)
        else:
            u_rel = u
        mast_order = {}
        if mast.any():
            z, inv = _stations(X[mast, 2])
            W, mean, J, th = _section_motion(m[mast], X[mast, :2], u[mast, :2], inv, len(z))
            E["mast bending in x"] = E.get("mast bending in x", 0) + float(
                np.sum(W * mean[:, 0] ** 2)
            )
            E["mast bending in y"] = E.get("mast bending in y", 0) + float(
                np.sum(W * mean[:, 1] ** 2)
            )
            E["mast torsion (slewing)"] = E.get("mast torsion (slewing)", 0) + float(
                np.sum(J * th**2)
            )
            E["mast axial"] = E.get("mast axial", 0) + float(np.sum(m[mast] * u[mast, 2] ** 2))
            mast_order = {"x": _order(mean[:, 0]), "y": _order(mean[:, 1])}
        orders = {}
        for g, name in _NAMES.items():
            sel = self.groups == g
            if not sel.any():
                continue
            xs, inv = _stations(X[sel, 0])
            W, mean, J, th = _section_motion(m[sel], X[sel, 1:], u_rel[sel, 1:], inv, len(xs))
            E[f"{name} lateral bending"] = float(np.sum(W * mean[:, 0] ** 2))
            E[f"{name} vertical bending"] = float(np.sum(W * mean[:, 1] ** 2))
            E[f"{name} torsion"] = float(np.sum(J * th**2))
            E[f"{name} axial"] = float(np.sum(m[sel] * u_rel[sel, 0] ** 2))
            orders[f"{name} lateral bending"] = _order(mean[:, 0])
            orders[f"{name} vertical bending"] = _order(mean[:, 1])
        tot = sum(E.values())
        if tot <= 0:
            return "local", {}
        shares = {k: v / tot for k, v in E.items()}
        best = sorted(shares.items(), key=lambda kv: -kv[1])[:2]
        parts: list[str] = []
        for k, s in best:
            if s < 0.1 and parts:
                continue
            label = k
            if k in orders:
                label = f"{_ordinal(orders[k])} {k}"
            elif k.startswith("mast bending in") and mast_order:
                label = f"{_ordinal(mast_order[k[-1]])} {k}"
            parts.append(f"{label} ({100 * s:.0f} %)")
        return " + ".join(parts), shares


def describe_modes(
    model: StructureModel, Phi: np.ndarray, M: sp.spmatrix
) -> list[tuple[str, dict]]:
    """(description, energy shares) for every column of Phi."""
    c = ModeClassifier(model, M)
    return [c.describe(Phi[:, k]) for k in range(Phi.shape[1])]
