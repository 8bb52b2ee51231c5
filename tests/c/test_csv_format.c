/* dy_format_double against printf over special, random and typical values.
 * usage: test_csv_format [N] [speed]  (speed: also time both formatters) */
#include "dy_csv.h"
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static uint64_t rng = 88172645463325252ULL;
static uint64_t next(void) { rng ^= rng << 13; rng ^= rng >> 7; rng ^= rng << 17; return rng; }
static double from_bits(uint64_t b) { double d; memcpy(&d, &b, 8); return d; }
static long n_checked, n_failed;

static void check(double v)
{
    char a[64], b[64];
    int d, st;
    for (st = 0; st < 2; ++st)
        for (d = 1; d <= 17; ++d) {
            int la = dy_format_double(a, v, d, st);
            int lb = st ? snprintf(b, sizeof b, "%.*e", d - 1, v) : snprintf(b, sizeof b, "%.*g", d, v);
            ++n_checked;
            if (la != lb || strcmp(a, b) != 0) {
                if (n_failed++ < 20)
                    printf("MISMATCH v=%a d=%d style=%d mine='%s' printf='%s'\n", v, d, st, a, b);
            }
            if (la >= DY_CSV_NUMBER_MAX) { printf("TOO LONG %s\n", a); n_failed++; }
        }
}

int main(int argc, char **argv)
{
    long i, N = argc > 1 ? atol(argv[1]) : 200000;
    int k, m;
    double specials[] = {0.0, -0.0, INFINITY, -INFINITY, NAN, -NAN, 1e300, -1e300, DBL_MAX, -DBL_MAX,
                         DBL_MIN, 5e-324, -5e-324, 1e-310, 1.0, 0.1, 0.5, 0.125, 2.5, 1e-4, 9.99995e-5,
                         0.000099999999999999991, 1e15, 1e16, 1e17, 123456789012345678.0, 9.5, 0.95,
                         999999.5, 9999995.0, 1e280, 1e-280, 9.999999999999999e279, 1e22, 1e23, 4.0, 0.001, 4e-3};
    for (i = 0; i < (long)(sizeof specials / sizeof *specials); ++i) check(specials[i]);
    /* powers of ten and neighbours */
    for (k = -323; k <= 308; ++k) {
        char s[32]; double p;
        snprintf(s, sizeof s, "1e%d", k); p = strtod(s, NULL);
        check(p); check(nextafter(p, 0)); check(nextafter(p, INFINITY)); check(-p);
    }
    /* random bit patterns: every exponent, subnormals, nan payloads */
    for (i = 0; i < N; ++i) check(from_bits(next()));
    /* typical simulation magnitudes */
    for (i = 0; i < N; ++i) {
        double u = (double)(next() >> 11) / 9007199254740992.0;
        double v = pow(10.0, -12.0 + 24.0 * u);
        check((next() & 1) ? -v : v);
    }
    /* decimal ties and near ties: m digits followed by 5 */
    for (i = 0; i < N; ++i) {
        char s[64]; int e = (int)(next() % 40) - 20;
        m = 1 + (int)(next() % 17);
        snprintf(s, sizeof s, "%llu5e%d", (unsigned long long)(next() % 100000000000000000ULL) % (unsigned long long)pow(10, m), e);
        check(strtod(s, NULL));
    }
    /* output times i*h */
    for (i = 0; i <= 100000; ++i) { check(i * 1e-3); check(i * 0.1); check(i * 1e-5); }
    printf("checked %ld, failed %ld\n", n_checked, n_failed);

    if (argc > 2) {   /* speed */
        enum { M = 2000000 };
        double *vals = malloc(M * sizeof *vals);
        char buf[64];
        clock_t c0; double t_mine, t_printf; size_t sink = 0;
        for (i = 0; i < M; ++i) { double u = (double)(next() >> 11) / 9007199254740992.0; vals[i] = (next()&1 ? -1 : 1) * pow(10.0, -6.0 + 12.0 * u); }
        for (k = 6; k <= 17; k += (k == 6 ? 5 : (k == 11 ? 4 : 2))) {
            c0 = clock(); for (i = 0; i < M; ++i) sink += (size_t)dy_format_double(buf, vals[i], k, 0);
            t_mine = (double)(clock() - c0) / CLOCKS_PER_SEC / M * 1e9;
            c0 = clock(); for (i = 0; i < M; ++i) sink += (size_t)snprintf(buf, sizeof buf, "%.*g", k, vals[i]);
            t_printf = (double)(clock() - c0) / CLOCKS_PER_SEC / M * 1e9;
            printf("digits %2d: mine %.1f ns, snprintf %%.%dg %.1f ns\n", k, t_mine, k, t_printf);
        }
        c0 = clock(); for (i = 0; i < M; ++i) sink += (size_t)snprintf(buf, sizeof buf, "%.17g", vals[i]);
        printf("snprintf %%.17g %.1f ns (sink %zu)\n", (double)(clock() - c0) / CLOCKS_PER_SEC / M * 1e9, sink);
        free(vals);
    }
    return n_failed != 0;
}
