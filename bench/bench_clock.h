/* bench_clock.h — a monotonic clock in ns and the best of several rounds, for the benchmark
 * programs (the minimum: on a shared machine, other load only ever adds time). */
#ifndef BENCH_CLOCK_H
#define BENCH_CLOCK_H

#include <stddef.h>

/** CLOCK_MONOTONIC in ns (NaN if the clock fails). */
double bench_now_ns(void);

/** Smallest of v[0..n) (n ≥ 1). */
double bench_min(const double *v, size_t n);

#endif /* BENCH_CLOCK_H */
