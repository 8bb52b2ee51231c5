/* dy_table.h - the interpolated tables of dsl/tables.py: a piecewise cubic on knots
   (linear interpolation has zero higher coefficients), a bilinear grid and a piecewise
   bicubic one (the tensor-product natural spline), all held at
   their end values outside the data, with their derivatives for the Jacobian. The data
   are the generated code's constant arrays; no heap, no state. */
#ifndef DY_TABLE_H
#define DY_TABLE_H

/* The interval [x_i, x_i+1] of a held coordinate; n >= 2 increasing knots. */
static inline int dy_table_interval(double x, int n, const double *knots)
{
    int low = 0, high = n - 1;
    while (high - low > 1) {
        const int middle = (low + high) / 2;
        if (x >= knots[middle]) low = middle; else high = middle;
    }
    return low;
}

static inline double dy_table_hold(double x, int n, const double *knots)
{
    return x < knots[0] ? knots[0] : x > knots[n - 1] ? knots[n - 1] : x;
}

/* c: 4 coefficients per interval, c0 + c1 d + c2 d^2 + c3 d^3 with d = x - x_i. */
static inline double dy_table1(double x, int n, const double *knots, const double *c)
{
    const double held = dy_table_hold(x, n, knots);
    const int i = dy_table_interval(held, n, knots);
    const double d = held - knots[i];
    const double *k = c + 4 * i;
    return k[0] + d * (k[1] + d * (k[2] + d * k[3]));
}

static inline double dy_table1_slope(double x, int n, const double *knots, const double *c)
{
    if (x < knots[0] || x > knots[n - 1]) return 0.0;
    {
        const int i = dy_table_interval(x, n, knots);
        const double d = x - knots[i];
        const double *k = c + 4 * i;
        return k[1] + d * (2.0 * k[2] + 3.0 * d * k[3]);
    }
}

/* z: nx * ny values, row-major, x along the rows. part: 0 the value, 1 d/dx, 2 d/dy. */
static inline double dy_table2_part(double x, double y, int nx, int ny, const double *xs,
                                    const double *ys, const double *z, int part)
{
    const double hx = dy_table_hold(x, nx, xs), hy = dy_table_hold(y, ny, ys);
    const int i = dy_table_interval(hx, nx, xs), j = dy_table_interval(hy, ny, ys);
    const double wx = xs[i + 1] - xs[i], wy = ys[j + 1] - ys[j];
    const double u = (hx - xs[i]) / wx, v = (hy - ys[j]) / wy;
    const double z00 = z[i * ny + j], z10 = z[(i + 1) * ny + j];
    const double z01 = z[i * ny + j + 1], z11 = z[(i + 1) * ny + j + 1];
    if (part == 1)
        return (x < xs[0] || x > xs[nx - 1]) ? 0.0
               : ((z10 - z00) * (1.0 - v) + (z11 - z01) * v) / wx;
    if (part == 2)
        return (y < ys[0] || y > ys[ny - 1]) ? 0.0
               : ((z01 - z00) * (1.0 - u) + (z11 - z10) * u) / wy;
    return (z00 * (1.0 - u) + z10 * u) * (1.0 - v) + (z01 * (1.0 - u) + z11 * u) * v;
}

/* c: 16 coefficients per cell (cells row-major, x along the rows), c[4a + b] of
   dx^a dy^b, dx = x - x_i, dy = y - y_j. part: 0 the value, 1 d/dx, 2 d/dy. */
static inline double dy_table2_cubic(double x, double y, int nx, int ny, const double *xs,
                                     const double *ys, const double *c, int part)
{
    const double hx = dy_table_hold(x, nx, xs), hy = dy_table_hold(y, ny, ys);
    const int i = dy_table_interval(hx, nx, xs), j = dy_table_interval(hy, ny, ys);
    const double dx = hx - xs[i], dy = hy - ys[j];
    const double *k = c + 16 * (i * (ny - 1) + j);
    double px[4] = {1.0, dx, dx * dx, dx * dx * dx}, py[4] = {1.0, dy, dy * dy, dy * dy * dy};
    double sum = 0.0;
    int a, b;
    if (part == 1) {
        if (x < xs[0] || x > xs[nx - 1]) return 0.0;
        px[0] = 0.0; px[1] = 1.0; px[2] = 2.0 * dx; px[3] = 3.0 * dx * dx;
    } else if (part == 2) {
        if (y < ys[0] || y > ys[ny - 1]) return 0.0;
        py[0] = 0.0; py[1] = 1.0; py[2] = 2.0 * dy; py[3] = 3.0 * dy * dy;
    }
    for (a = 0; a < 4; ++a)
        for (b = 0; b < 4; ++b)
            sum += k[4 * a + b] * px[a] * py[b];
    return sum;
}

#endif
