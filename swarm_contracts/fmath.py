"""exp, log, sin, cos and atan2 whose results do not depend on the CPU.

numpy's ``np.exp``, ``np.log``, ``np.sin``, ``np.cos`` and ``np.arctan2``
dispatch on the CPU's feature level: on an AVX-512 CPU they run other code
than on an AVX2 one, and the last bits of a result can differ (measured:
every robot digest of ``bench/digest.py`` changed under
``NPY_DISABLE_CPU_FEATURES=X86_V4`` on an Intel Xeon, issue 15). The C
library's ``math.cos`` and friends pick FMA variants at load time as well.
A simulation whose next state depends on such a bit is then another run on
another CPU.

The functions here are written with the operations IEEE 754 defines exactly
(``+ - * /``, ``sqrt``, ``rint``, ``floor``, ``frexp``, ``ldexp``, comparisons
and ``where``), each applied by numpy elementwise in a fixed order. numpy's
SIMD loops for these operations all round the same way, and numpy never
fuses a multiply and an add across ufunc calls, so the bits of every result
are the same on every x86-64 (or other IEEE) CPU and numpy build. Accuracy
(checked by ``test/foundation/test_cpu_independence.py`` against the C library on a million
arguments): within 2 units in the last place over the documented domain.

Algorithms (classic argument reduction and a truncated series; the series
run until the next term is below 2^-56 of the result):

- ``exp(x)``: ``x = k ln2 + r`` with ln2 split in two parts (Cody and Waite),
  ``|r| <= ln2 / 2``, Taylor series to r^13, then ``ldexp``. Below -745.2
  the result is 0, above 709.78 it is inf.
- ``log(x)``: ``x = m 2^e`` with ``m`` in ``[sqrt(1/2), sqrt(2))``,
  ``log m = 2 atanh(s)``, ``s = (m - 1) / (m + 1)``, series to s^23, plus
  ``e ln2`` (two parts). 0 gives -inf, a negative number nan.
- ``sincos(x)``: ``x = k pi/2 + r`` with pi/2 in three parts, ``|r| <= pi/4``,
  Taylor series to r^17 (sin) and r^18 (cos), then the quadrant. Accurate
  for ``|x| < 2^20`` (headings of a robot that turns at 6.5 rad/s for
  45 simulated hours).
- ``atan2(y, x)``: the octant by comparisons, ``t = min/max`` in ``[0, 1]``,
  ``atan t = pi/6 + atan((t sqrt3 - 1) / (t + sqrt3))`` above ``tan 15 deg``,
  series to u^29. ``atan2(0, 0)`` is 0 (numpy: +-0 or +-pi by the zeros' signs).

No numba here: a robot's controller imports this module and stays free of
the compiled kernels.
"""

from __future__ import annotations

import numpy as np

__all__ = ["atan2", "cos", "exp", "log", "log_count", "sin", "sincos"]

# ln 2 in two parts: the high part has 32 significant bits, so k * _LN2_HI is
# exact for |k| < 2^21 (fdlibm's split).
_LN2_HI = 6.93147180369123816490e-01
_LN2_LO = 1.90821492927058770002e-10
_INV_LN2 = 1.44269504088896338700e00
_EXP_MAX = 709.782712893383973096
_EXP_MIN = -745.1332191019411
# 1/n! for n = 13 .. 2 (Horner from the highest term)
_EXP_TAYLOR = tuple(
    1.0 / float(np.prod(np.arange(1, n + 1, dtype=np.float64))) for n in range(13, 1, -1)
)

_SQRT_HALF = 0.70710678118654752440
# 2 / (2n + 1) for n = 11 .. 1: log m = 2s + s z (2/3 + z (2/5 + ...)), z = s^2
_LOG_SERIES = tuple(2.0 / (2 * n + 1) for n in range(11, 0, -1))

# pi/2 in three parts of 33 bits each (fdlibm's pio2_1, pio2_2, pio2_3)
_PIO2_1 = 1.57079632673412561417e00
_PIO2_2 = 6.07710050630396597660e-11
_PIO2_3 = 2.02226624871116645580e-21
_TWO_OVER_PI = 6.36619772367581382433e-01
# arrays: sincos also compiles with numba (sim_world.kernels.sincos)
_SIN_SERIES = np.array([(-1.0) ** n / np.prod(np.arange(1.0, 2 * n + 2)) for n in range(8, 0, -1)])
_COS_SERIES = np.array([(-1.0) ** n / np.prod(np.arange(1.0, 2 * n + 1)) for n in range(9, 0, -1)])

_PI = 3.14159265358979311600e00
_HALF_PI = 1.57079632679489655800e00
_SIXTH_PI = 5.23598775598298815659e-01
_SQRT3 = 1.73205080756887719318e00
_TAN_15 = 2.67949192431122695623e-01  # 2 - sqrt 3
# (-1)^n / (2n + 1) for n = 14 .. 1: atan u = u + u z (-1/3 + z (1/5 - ...))
_ATAN_SERIES = tuple((-1.0) ** n / (2 * n + 1) for n in range(14, 0, -1))


def _horner(z: np.ndarray, coefficients: tuple[float, ...]) -> np.ndarray:
    """c0 z^(n-1) + ... + c_{n-1}, evaluated from the highest power (fixed order)."""
    p = np.full_like(z, coefficients[0])
    for c in coefficients[1:]:
        p = p * z + c
    return p


def exp(x: np.ndarray | float) -> np.ndarray:
    """e^x, elementwise, float64 (see the module docstring for accuracy)."""
    x = np.asarray(x, dtype=np.float64)
    xc = np.where(np.isnan(x), 0.0, np.clip(x, _EXP_MIN, _EXP_MAX))
    k = np.rint(xc * _INV_LN2)
    r = (xc - k * _LN2_HI) - k * _LN2_LO
    p = _horner(r, _EXP_TAYLOR) * r * r + r + 1.0
    out = np.ldexp(p, k.astype(np.int32))
    out = np.where(x > _EXP_MAX, np.inf, np.where(x < _EXP_MIN, 0.0, out))
    return np.where(np.isnan(x), x, out)


def log(x: np.ndarray | float) -> np.ndarray:
    """Natural logarithm, elementwise, float64 (0 -> -inf, x < 0 -> nan)."""
    x = np.asarray(x, dtype=np.float64)
    positive = (x > 0.0) & np.isfinite(x)
    m, e = np.frexp(np.where(positive, x, 1.0))  # m in [1/2, 1)
    small = m < _SQRT_HALF
    m = np.where(small, m + m, m)
    e = (e - small).astype(np.float64)
    f = m - 1.0  # exact: m is within a factor 2 of 1
    s = f / (m + 1.0)
    z = s * s
    log_m = (s + s) + s * z * _horner(z, _LOG_SERIES)
    out = e * _LN2_HI + (log_m + e * _LN2_LO)
    out = np.where(x == 0.0, -np.inf, np.where(x == np.inf, np.inf, out))
    return np.where(positive | (x == 0.0) | (x == np.inf), out, np.nan)


_LOG_COUNTS = np.zeros(1)  # log n for n < len, grown by doubling (index 0 unused)


def log_count(n: np.ndarray) -> np.ndarray:
    """log n for integer counts n >= 1 (any shape): ``log``'s bits, from a table."""
    global _LOG_COUNTS
    n = np.asarray(n)
    top = int(n.max(initial=1))
    if top >= len(_LOG_COUNTS):
        size = 1 << top.bit_length()
        _LOG_COUNTS = log(np.arange(size, dtype=np.float64))
    return _LOG_COUNTS[n]


def sincos(x: np.ndarray | float) -> tuple[np.ndarray, np.ndarray]:
    """(sin x, cos x), elementwise, float64, for |x| < 2^20.

    The same source compiles with numba for arrays (``sim_world.kernels.sincos``,
    used by the world's drive and sensors), to the same bits (test_cpu_independence).
    """
    x = np.asarray(x, dtype=np.float64)
    k = np.rint(x * _TWO_OVER_PI)
    r = ((x - k * _PIO2_1) - k * _PIO2_2) - k * _PIO2_3
    z = r * r
    ps = np.full_like(z, _SIN_SERIES[0])  # Horner, from the highest power (as _horner)
    for coefficient in _SIN_SERIES[1:]:
        ps = ps * z + coefficient
    pc = np.full_like(z, _COS_SERIES[0])
    for coefficient in _COS_SERIES[1:]:
        pc = pc * z + coefficient
    s = r + r * z * ps
    c = 1.0 + z * pc
    quadrant = np.bitwise_and(k.astype(np.int64), 3)
    sin = np.where(quadrant == 0, s, np.where(quadrant == 1, c, np.where(quadrant == 2, -s, -c)))
    cos = np.where(quadrant == 0, c, np.where(quadrant == 1, -s, np.where(quadrant == 2, -c, s)))
    return sin, cos


def sin(x: np.ndarray | float) -> np.ndarray:
    """sin x, elementwise, float64, for |x| < 2^20."""
    return sincos(x)[0]


def cos(x: np.ndarray | float) -> np.ndarray:
    """cos x, elementwise, float64, for |x| < 2^20."""
    return sincos(x)[1]


def atan2(y: np.ndarray | float, x: np.ndarray | float) -> np.ndarray:
    """The angle of (x, y) in [-pi, pi], elementwise, float64 (atan2(0, 0) = 0)."""
    y = np.asarray(y, dtype=np.float64)
    x = np.asarray(x, dtype=np.float64)
    ax, ay = np.abs(x), np.abs(y)
    swap = ay > ax
    num, den = np.where(swap, ax, ay), np.where(swap, ay, ax)
    t = np.where(den > 0.0, num / np.where(den > 0.0, den, 1.0), 0.0)  # in [0, 1]
    far = t > _TAN_15
    u = np.where(far, (t * _SQRT3 - 1.0) / (t + _SQRT3), t)
    z = u * u
    a = u + u * z * _horner(z, _ATAN_SERIES)
    a = np.where(far, _SIXTH_PI + a, a)
    a = np.where(swap, _HALF_PI - a, a)
    a = np.where(x < 0.0, _PI - a, a)
    return np.copysign(a, y)
