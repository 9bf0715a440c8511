/* profile.c - the univariate equivalents of the A3 and A4 blending functions
 * (the paper's Figure 3): a uniform cubic B-spline over control values at
 * the integers.
 *   A3: 1/w at 0 and 0 elsewhere, w = 2/3 the cubic B-spline's own limit
 *       weight of a vertex (limit mask 1/6, 4/6, 1/6), so b(0) = 1;
 *   A4: 1 at -1, 0, 1 and 0 elsewhere, so b(0) = 1/6 + 4/6 + 1/6 = 1.
 * Both are symmetric, so b'(0) = 0: the conditions of Theorem 1. */
#include "subshade/analysis.h"

#include <math.h>

/* Centred uniform cubic B-spline, support (-2, 2). */
static double bspline3(double t)
{
    t = fabs(t);
    if (t < 1.0) return (4.0 - 6.0 * t * t + 3.0 * t * t * t) / 6.0;
    if (t < 2.0) { double u = 2.0 - t; return u * u * u / 6.0; }
    return 0.0;
}

double ss_profile_control(ss_profile_kind kind, int i)
{
    if (kind == SS_PROFILE_A3) return i == 0 ? 1.5 : 0.0;
    return (i >= -1 && i <= 1) ? 1.0 : 0.0;
}

double ss_profile_eval(ss_profile_kind kind, double p, double x)
{
    if (!isfinite(x) || !(p > 0.0)) return NAN;
    if (fabs(x) >= 4.0) return 0.0; /* beyond every support (and keeps the casts in range) */
    double b = 0.0;
    /* only the control points within 2 of x contribute */
    int lo = (int)floor(x) - 2, hi = (int)ceil(x) + 2;
    if (lo < -4) lo = -4;
    if (hi > 4) hi = 4;
    for (int i = lo; i <= hi; i++) b += ss_profile_control(kind, i) * bspline3(x - i);
    if (b < 0.0) b = 0.0;
    if (b > 1.0) b = 1.0;
    return pow(b, p);
}
