"""Vectorisable ``exp``, ``expm1`` and ``tanh`` in C, with IEEE special values kept.

The laned chunks (:mod:`quartercar.response.timedomain.lanes`) run every
operation as a loop over lanes; a call to libm's ``exp`` inside such a loop
stops the vectoriser (glibc's vector variants, libmvec, are declared only
under ``-ffast-math``, which would also break the NaN checks). So the lanes
carry their own functions, branch-free C that gcc vectorises with
``#pragma omp simd`` at ``-O3`` without ``-ffast-math``:

* ``qc_exp(x)``: ``x = n ln2 + r`` (``n`` the nearest integer to
  ``x / ln2`` by the ``1.5 * 2^52`` shift, Cody-Waite with fdlibm's split of
  ``ln2``, ``|r| <= 0.347``), ``expm1(r)`` by its Taylor polynomial of degree
  13 (truncation below ``5e-18``), and ``2^n`` built from the exponent bits
  as two factors ``2^n1 2^n2`` (so overflow gives ``inf`` and underflow
  gradual zeros, as in libm). ``x`` is clamped to ``[-746, 710]`` by
  comparisons that let NaN through: NaN in gives NaN out, ``+inf`` gives
  ``inf``, ``-inf`` gives 0.
* ``qc_expm1(x)``: the same reduction, ``2^n expm1(r) + (2^n - 1)``
  (exact for ``n = 0``, so relative accuracy near 0; for ``x > 40``,
  ``exp(x) - 1``).
* ``qc_tanh(x)``: one ``expm1``: ``tanh|x| = -e / (2 + e)``,
  ``e = expm1(-2|x|)``, with the sign of ``x`` copied back (``-0`` kept).

Their error against libm (a few ulp; the tests measure it on 10^6 points over
the ranges the chunks use and beyond) and the propagation of NaN and Inf are
tested in ``tests/unit/response/test_lanes.py``.
"""

from __future__ import annotations

#: Largest relative error [ulp] of ``qc_exp`` and ``qc_expm1`` against libm the tests allow.
EXP_ULP = 2.0

#: Largest relative error [ulp] of ``qc_tanh`` against libm the tests allow.
TANH_ULP = 4.0


def _taylor_horner(var: str, degree: int) -> str:
    """C of ``expm1(var)`` as ``var (1 + var (1/2! + var (1/3! + ...)))`` to ``degree``."""
    fact = 1.0
    coeffs = []
    for k in range(1, degree + 1):
        fact *= k
        coeffs.append((1.0 / fact).hex())
    expr = coeffs[-1]
    for c in reversed(coeffs[:-1]):
        expr = f"({c} + {var} * {expr})"
    return f"{var} * {expr}"


#: The C source of the vector math functions (static inline, ``qc_`` prefix).
VMATH_C = f"""
#include <math.h>
#include <stdint.h>
#include <string.h>

static inline double qc_from_bits(int64_t i) {{ double d; memcpy(&d, &i, 8); return d; }}
static inline int64_t qc_to_bits(double d) {{ int64_t i; memcpy(&i, &d, 8); return i; }}

#define QC_SHIFT 0x1.8p52
#define QC_SHIFT_BITS 0x4338000000000000LL

/* x = n ln2 + r; returns expm1(r), sets *s1, *s2 with s1 s2 = 2^n */
static inline double qc_reduce(double x, double *s1, double *s2) {{
    double xc = x > 710.0 ? 710.0 : x;          /* NaN fails both tests: kept */
    xc = xc < -746.0 ? -746.0 : xc;
    double t = xc * 0x1.71547652b82fep0 + QC_SHIFT;  /* 1/ln2 */
    double n = t - QC_SHIFT;
    double r = (xc - n * 0x1.62e42feep-1) - n * 0x1.a39ef35793c76p-33;
    double h = n * 0.5 + QC_SHIFT;               /* n1 = round(n / 2), exact */
    int64_t k = qc_to_bits(t) - QC_SHIFT_BITS;
    int64_t k1 = qc_to_bits(h) - QC_SHIFT_BITS;
    int64_t k2 = k - k1;
    *s1 = qc_from_bits((k1 + 1023) << 52);
    *s2 = qc_from_bits((k2 + 1023) << 52);
    return {_taylor_horner("r", 13)};
}}

static inline double qc_exp(double x) {{
    double s1, s2;
    double em = qc_reduce(x, &s1, &s2);
    return ((1.0 + em) * s1) * s2;
}}

static inline double qc_expm1(double x) {{
    double s1, s2;
    double em = qc_reduce(x, &s1, &s2);
    double s = s1 * s2;                          /* inf only for n = 1024 */
    double big = ((1.0 + em) * s1) * s2 - 1.0;   /* x > 40: 2^n - 1 rounds to 2^n */
    double out = x > 40.0 ? big : em * s + (s - 1.0);
    return x == 0.0 ? x : out;                   /* -0 kept */
}}

static inline double qc_tanh(double x) {{
    double e = qc_expm1(-2.0 * fabs(x));
    return copysign(-e / (2.0 + e), x);
}}

/* fmin / fmax with C99's semantics (a NaN operand gives the other), branch-free */
static inline double qc_fmin(double a, double b) {{ return b != b ? a : (a < b ? a : b); }}
static inline double qc_fmax(double a, double b) {{ return b != b ? a : (a > b ? a : b); }}
"""


#: A test entry point: ``qc_vmath(which, n, x, y)`` applies exp (0), expm1 (1)
#: or tanh (2) to ``n`` values in one vectorised loop.
VMATH_TEST_C = (
    VMATH_C
    + """
void qc_vmath(int which, long n, const double *restrict x, double *restrict y) {
    if (which == 0) {
#pragma omp simd
        for (long i = 0; i < n; ++i) y[i] = qc_exp(x[i]);
    } else if (which == 1) {
#pragma omp simd
        for (long i = 0; i < n; ++i) y[i] = qc_expm1(x[i]);
    } else {
#pragma omp simd
        for (long i = 0; i < n; ++i) y[i] = qc_tanh(x[i]);
    }
}
"""
)
