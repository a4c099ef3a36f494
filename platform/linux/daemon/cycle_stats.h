/*
 * cycle_stats.h — a latency histogram of the cycles: how late each timer-mode cycle started
 * after its tick (wake-up latency), and how long a cycle took from wake-up to its frames sent.
 *
 * 5 µs bins up to 10 ms (beyond: the last bin), so mean, p99 and max can be reported at exit
 * without storing every cycle. O(1) per cycle, 8 KiB.
 */
#ifndef DAEMON_CYCLE_STATS_H
#define DAEMON_CYCLE_STATS_H

#include <stdint.h>
#include <stdio.h>

#define CYCLE_STATS_BIN_NS 5000
#define CYCLE_STATS_BINS 2000

typedef struct {
    uint64_t n;
    int64_t sum_ns;
    int64_t max_ns;
    uint32_t bins[CYCLE_STATS_BINS];
} daemon_cycle_stats_t;

/** Record one latency (negative counts as 0). */
void cycle_stats_add(daemon_cycle_stats_t *st, int64_t latency_ns);

/** The smallest latency bound (bin upper edge, ns) below which `fraction` of cycles started. */
int64_t cycle_stats_quantile_ns(const daemon_cycle_stats_t *st, double fraction);

/** One summary line: "latctld: WHAT over N cycles: mean X us, p99 < Y us, max Z us". */
void cycle_stats_print(const daemon_cycle_stats_t *st, const char *what, FILE *f);

#endif /* DAEMON_CYCLE_STATS_H */
