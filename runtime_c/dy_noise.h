/* dy_noise.h - the band-limited noise signal of dsl/noise.py, in the same numbers and
   order: sqrt(2/n) sum_k cos(2 pi f_k t + phi_k), f_k = low + (k + u_k) (high - low)/n,
   phi_k = 2 pi v_k, (u_k, v_k) the k-th pair of SplitMix64 draws from the seed. Computed
   in double in every precision (the same signal in every target); no heap, no state. */
#ifndef DY_NOISE_H
#define DY_NOISE_H

#include <math.h>

#define DY_NOISE_TWO_PI 6.283185307179586

static inline unsigned long long dy_noise_next(unsigned long long *state)
{
    unsigned long long z = (*state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

static inline double dy_noise_unit(unsigned long long *state)
{
    return (double)(dy_noise_next(state) >> 11) * (1.0 / 9007199254740992.0);
}

static inline double dy_noise(double t, long seed, double low, double high, int n)
{
    unsigned long long state = (unsigned long long)seed;
    const double width = (high - low) / n;
    double sum = 0.0;
    int k;
    for (k = 0; k < n; ++k) {
        const double u = dy_noise_unit(&state);
        const double v = dy_noise_unit(&state);
        const double f = low + ((double)k + u) * width;
        sum += cos(DY_NOISE_TWO_PI * f * t + DY_NOISE_TWO_PI * v);
    }
    return sqrt(2.0 / n) * sum;
}

#endif
