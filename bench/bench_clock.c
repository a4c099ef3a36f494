/* bench_clock.c — see bench_clock.h. */
#include "bench_clock.h"

#include <math.h>
#include <time.h>

double bench_now_ns(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_MONOTONIC, &ts) != 0) {
        return NAN;
    }
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

double bench_min(const double *v, size_t n)
{
    double m = v[0];
    for (size_t i = 1; i < n; i++) {
        m = fmin(m, v[i]);
    }
    return m;
}
