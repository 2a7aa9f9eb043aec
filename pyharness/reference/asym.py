"""Asymmetric torque-free rigid body, closed form of docs/derivations.md §9 (thesis Lemma 5 corrected).

Independent double-precision numpy/scipy: scipy.special.ellipj / ellipk(m1) / elliprf /
elliprj, never the C.  Near the separatrix ``ellipj`` takes m = 1 - m' and loses m' below
about 1e-8, so there (m' < 1e-6) sn/cn/dn come from the Jacobi imaginary / descending
Landen transform evaluated here directly on m' (``_sncndn``), which ``scipy`` cannot do.

``AsymMotion(J, w0, q0).eval(t)`` gives ``q(t), w(t)`` (body rate, body axes; q maps body
to inertial components, docs/derivations.md §1).  Pure spins about a principal axis, w0 = 0 and bodies
with two equal inertias (where the §9 frame degenerates) use constant rates / the
axisymmetric family of docs/derivations.md §2 (reference/natural.py) in a permuted body frame.
"""

from __future__ import annotations

import numpy as np
import scipy.special as sp

from . import natural, quat

__all__ = ["AsymMotion", "asym_motion"]


def _sncndn(u, mc):
    """sn, cn, dn at u for m = 1 - mc, descending Landen on mc (vectorised over u)."""
    u = np.asarray(u, dtype=np.float64)
    if mc >= 1e-6:
        s, c, d, _ = sp.ellipj(u, 1.0 - mc)
        return s, c, d
    a, b2 = 1.0, mc
    em, en = [], []
    for _ in range(20):
        b = np.sqrt(b2)
        em.append(a)
        en.append(b)
        c = 0.5 * (a + b)
        if abs(a - b) <= 1e-15 * a:
            break
        b2 = a * b
        a = c
    x = u * c
    s, co = np.sin(x), np.cos(x)
    small = np.abs(s) < 1e-150
    ss = np.where(small, 1.0, s)
    aa = co / ss
    cc = c * aa
    dn = np.ones_like(u)
    for bb, g in zip(reversed(em), reversed(en)):
        aa = aa * cc
        cc = cc * dn
        dn = (g + aa) / (bb + aa)
        aa = cc / bb
    aa = 1.0 / np.sqrt(cc * cc + 1.0)
    sn = np.where(s >= 0, aa, -aa)
    cn = cc * sn
    return np.where(small, s, sn), np.where(small, co, cn), np.where(small, 1.0, dn)


def _perm_quat(P):
    """Unit quaternion q with R(q) = P (rows: new axes in old components), P proper."""
    from scipy.spatial.transform import Rotation

    x, y, z, w = Rotation.from_matrix(np.asarray(P, dtype=np.float64)).as_quat()
    return np.array([w, x, y, z])


class AsymMotion:
    """Torque-free motion of a rigid body with principal inertias J from (q0, w0)."""

    AXI_TOL = 1e-12  # relative inertia difference treated as exactly axisymmetric

    def __init__(self, J, w0, q0=(1.0, 0.0, 0.0, 0.0)):
        J = np.asarray(J, dtype=np.float64)
        w0 = np.asarray(w0, dtype=np.float64)
        self.J, self.w0 = J, w0
        self.q0 = quat.normalize(np.asarray(q0, dtype=np.float64))
        self.M = float(np.linalg.norm(J * w0))
        self.T = 0.5 * float(np.sum(J * w0 * w0))
        order = np.argsort(J, kind="stable")
        iA, iB, iC = (int(i) for i in order)
        A, B, C = J[iA], J[iB], J[iC]
        nz = np.count_nonzero(w0)
        self.kind = "asym"
        if nz == 0 or (nz == 1):
            self.kind = "spin"
            return
        if (B - A) <= self.AXI_TOL * B or (C - B) <= self.AXI_TOL * B:
            self.kind = "axisym"
            # symmetry axis: the distinct one (A if B ~ C, else C)
            isym = iA if (C - B) <= self.AXI_TOL * B else iC
            others = [i for i in (0, 1, 2) if i != isym]
            P = np.zeros((3, 3))
            P[0, isym] = 1.0
            P[1, others[0]] = 1.0
            P[2, others[1]] = 1.0
            if np.linalg.det(P) < 0:
                P[2] *= -1.0
            self._P = P
            self._qE = _perm_quat(P)
            Jw = np.abs(P) @ J
            Js = 0.5 * (Jw[1] + Jw[2])
            self._axi = (Jw[0], Js, P @ w0)
            return
        g = float(np.sum(J * (J - B) * w0 * w0))
        ix, iy, iz = (iA, iB, iC) if g > 0 else (iC, iB, iA)
        P = np.zeros((3, 3))
        P[0, ix] = 1.0
        P[1, iy] = 1.0
        P[2, iz] = 1.0
        if np.linalg.det(P) < 0:
            P[1] *= -1.0
        Jx, Jy, Jz = J[ix], J[iy], J[iz]
        wx, wy, wz = P @ w0
        ez = Jx * (Jz - Jx) * wx**2 + Jy * (Jz - Jy) * wy**2
        ex = Jy * (Jy - Jx) * wy**2 + Jz * (Jz - Jx) * wz**2
        ey = Jx * (Jx - Jy) * wx**2 + Jz * (Jz - Jy) * wz**2
        ax = np.sqrt(ez / (Jx * (Jz - Jx)))
        ay = np.sqrt(ez / (Jy * (Jz - Jy)))
        az = np.sqrt(ex / (Jz * (Jz - Jx)))
        lam = np.sign(Jz - Jy) * np.sqrt((Jz - Jy) * ex / (Jx * Jy * Jz))
        m = (Jy - Jx) * ez / ((Jz - Jy) * ex)
        mc = (Jz - Jx) * ey / ((Jz - Jy) * ex)
        if not (mc > 0.0):
            raise ValueError("on the separatrix (m' = 0): not supported by the closed form")
        K = float(sp.ellipkm1(mc))
        s = 1.0 if wz >= 0 else -1.0
        if ax > 0:
            X = wx / ax
            Y = s * wy / ay
        else:
            X, Y = 1.0, 0.0
        X = min(max(X, -1.0), 1.0)
        Y = min(max(Y, -1.0), 1.0)
        F = abs(Y) * sp.elliprf(X * X, 1.0 - m * Y * Y, 1.0)
        sgnY = 1.0 if Y >= 0 else -1.0
        u0 = sgnY * F if X >= 0 else sgnY * (2.0 * K - F)
        nx = Jx * ez / (Jz * ex)
        nzz = Jz * (Jy - Jx) / (Jx * (Jz - Jy))
        M = self.M
        if nx < 1.0:
            pole, n = "x", nx
            T = np.array([s * P[1], s * P[2], P[0]])  # triad (a, b, p) = (s y, s z, x)
            klam = -M * (Jz - Jx) / (Jx * Jz)
            Jp = Jx
        else:
            pole, n = "z", nzz
            T = np.array([P[0], s * P[1], s * P[2]])
            klam = M * (Jz - Jx) / (Jx * Jz)
            Jp = Jz
        Pic = K - (n / 3.0) * sp.elliprj(0.0, mc, 1.0, 1.0 + n)
        self.__dict__.update(
            Jx=Jx, Jy=Jy, Jz=Jz, ax=ax, ay=ay, az=az, lam=lam, m=m, mc=mc, K=K, s=s, u0=u0,
            pole=pole, n=n, Tri=T, klam=klam, Jp=Jp, Pic=Pic, P=P,
            Omega=M / Jp + klam * Pic / K, kappa=klam / lam,
            qE=_perm_quat(T), Ax=Jx * ax / M, Ay=Jy * ay / M,
        )
        self._P0 = self._Pfun(*self._reduce(np.array([u0])))[0]
        q_hb0 = self._q_hb(np.array([0.0]))[0]
        self.q_ih = quat.mul(self.q0, quat.conj(q_hb0))

    # -- pieces ----------------------------------------------------------------------------
    def _reduce(self, u):
        j = np.round(u / (2.0 * self.K))
        return u - 2.0 * self.K * j, j

    def _Pfun(self, r, j):
        sn, cn, dn = _sncndn(r, self.mc)
        n, m = self.n, self.m
        s2 = sn * sn
        rj = sp.elliprj(cn * cn, dn * dn, 1.0, 1.0 + n * s2)
        return r * (1.0 - self.Pic / self.K) - (n / 3.0) * sn**3 * rj

    def _rates(self, t):
        u = self.lam * t + self.u0
        r, j = self._reduce(u)
        sn, cn, dn = _sncndn(r, self.mc)
        sgn = np.where(np.mod(j, 2) == 0, 1.0, -1.0)
        sn, cn = sgn * sn, sgn * cn
        w_work = np.stack([self.ax * cn, self.s * self.ay * sn, self.s * self.az * dn], axis=-1)
        return w_work @ self.P, r, j  # P^T w_work, row-wise

    def _q_hb(self, t):
        t = np.asarray(t, dtype=np.float64)
        w, r, j = self._rates(t)
        n_t = (w * self.J) @ self.Tri.T / self.M  # (n_a, n_b, n_p)
        na, nb, npole = n_t[:, 0], n_t[:, 1], n_t[:, 2]
        phi = self.Omega * t + self.kappa * (self._Pfun(r, j) - self._P0)
        if self.pole == "x":
            st_ = np.hypot(na, nb)
            Epsi = (st_ + nb + 1j * na) / np.sqrt(2.0 * st_ * (st_ + nb))
        else:
            sn, cn, dn = _sncndn(r, self.mc)
            eps = (self.Ax - self.Ay) / (self.Ax + self.Ay)
            ca = np.sqrt((1.0 + cn) / 2.0)
            sa = sn / (2.0 * ca)
            W = 1.0 + eps * (cn * cn - sn * sn + 2j * sn * cn)
            aW = np.abs(W)
            Ed = (aW + W) / np.sqrt(2.0 * aW * (aW + W.real))
            Epsi = np.exp(1j * np.pi / 4) * (-1j) ** (np.mod(j, 4)) * (ca - 1j * sa) * Ed
        CS = np.exp(0.5j * phi) * Epsi
        C, S = CS.real, CS.imag
        c = np.sqrt((1.0 + npole) / 2.0)
        qt = np.stack([C * c, (C * nb + S * na) / (2 * c), (S * nb - C * na) / (2 * c), S * c], axis=-1)
        return quat.mul(qt, self.qE)

    # -- public ----------------------------------------------------------------------------
    def eval(self, t):
        """(q (N, 4), w (N, 3)) at times t (1-D, seconds)."""
        t = np.atleast_1d(np.asarray(t, dtype=np.float64))
        if self.kind == "spin":
            w = np.repeat(self.w0[None, :], t.size, axis=0)
            return quat.mul(self.q0, quat.exp(t[:, None] * self.w0[None, :])), w
        if self.kind == "axisym":
            J1, Js, ww = self._axi
            qw0 = quat.mul(self.q0, quat.conj(self._qE))
            qn, wn = natural.natural_motion(J1, Js, ww, t, qw0)
            return quat.mul(qn, self._qE), wn @ self._P
        w, _, _ = self._rates(t)
        return quat.mul(self.q_ih, self._q_hb(t)), w

    @property
    def phase_max_rate(self) -> float:
        """Largest phase rate [rad/s] of the closed form: max(|lambda|, |Omega|)."""
        if self.kind != "asym":
            return float(np.linalg.norm(self.w0))
        return float(max(abs(self.lam), abs(self.Omega)))


def asym_motion(J, w0, t, q0=(1.0, 0.0, 0.0, 0.0)):
    """(q, w) at times t for principal inertias J from w0, q0."""
    return AsymMotion(J, w0, q0).eval(t)
