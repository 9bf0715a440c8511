/* A viridis-like perceptual colour map: piecewise-linear interpolation of
 * nine sRGB samples of matplotlib's viridis (van der Walt and Smith, 2015),
 * dark blue-violet through teal to yellow, lightness rising monotonically so
 * the map reads correctly in grey scale too. */
#include "render_internal.h"

#include <math.h>

static const unsigned char knots[9][3] = {
    { 68, 1, 84 },    { 71, 44, 122 },  { 59, 81, 139 },  { 44, 113, 142 }, { 33, 144, 141 },
    { 39, 173, 129 }, { 92, 200, 99 },  { 170, 220, 50 }, { 253, 231, 37 },
};

void ss_colormap_viridis(double t, double rgb[3])
{
    if (isnan(t)) { rgb[0] = rgb[1] = rgb[2] = 0.5; return; }
    if (t < 0) t = 0;
    if (t > 1) t = 1;
    double x = t * 8;
    int i = (int)x;
    if (i > 7) i = 7;
    double f = x - i;
    for (int c = 0; c < 3; c++) rgb[c] = ((1 - f) * knots[i][c] + f * knots[i + 1][c]) / 255.0;
}
