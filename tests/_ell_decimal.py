"""40-digit Jacobi sn/cn/dn and K from the complementary parameter m' (Python decimal), as
truth near the separatrix, where scipy.special.ellipj takes m = 1 - m' and so cannot resolve
m' below about 1e-8 (the functions are ill-conditioned in m there, not in m')."""

from __future__ import annotations

from decimal import Decimal, getcontext

getcontext().prec = 50
PI = Decimal("3.14159265358979323846264338327950288419716939937510")


def _sincos(x: Decimal) -> tuple[Decimal, Decimal]:
    k = int((x / (PI / 2)).to_integral_value())
    r = x - k * (PI / 2)
    s, c, term, n = Decimal(0), Decimal(0), Decimal(1), 0
    # Taylor series of e^{ir}: alternate into c and s
    while True:
        if n % 4 == 0:
            c += term
        elif n % 4 == 1:
            s += term
        elif n % 4 == 2:
            c -= term
        else:
            s -= term
        n += 1
        term = term * r / n
        if abs(term) < Decimal("1e-48"):
            break
    for _ in range(k % 4):
        s, c = c, -s
    return s, c


def _chain(mc: Decimal) -> tuple[list[Decimal], list[Decimal], Decimal]:
    a, b = Decimal(1), mc.sqrt()
    em, en = [], []
    while True:
        em.append(a)
        en.append(b)
        c = (a + b) / 2
        if abs(a - b) < Decimal("1e-45"):
            return em, en, c
        b = (a * b).sqrt()
        a = c


def k_of_mc(mc: float) -> float:
    _, _, c = _chain(Decimal(mc))
    return float(PI / (2 * c))


def sncndn(u: float, mc: float) -> tuple[float, float, float]:
    """sn, cn, dn at u for m = 1 - mc (mc > 0), Landen descent at 50 digits."""
    ud, mcd = Decimal(u), Decimal(mc)
    em, en, c = _chain(mcd)
    s, co = _sincos(ud * c)
    if s == 0:
        return 0.0, float(co), 1.0
    a = co / s
    c = c * a
    dn = Decimal(1)
    for b, g in zip(reversed(em), reversed(en)):
        a *= c
        c *= dn
        dn = (g + a) / (b + a)
        a = c / b
    a = 1 / (c * c + 1).sqrt()
    sn = a if s >= 0 else -a
    return float(sn), float(c * sn), float(dn)
