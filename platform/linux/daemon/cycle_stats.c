/* cycle_stats.c — the wake-up latency histogram (see cycle_stats.h). */
#include "cycle_stats.h"

void cycle_stats_add(daemon_cycle_stats_t *st, int64_t latency_ns)
{
    const int64_t l = latency_ns < 0 ? 0 : latency_ns;
    int64_t bin = l / CYCLE_STATS_BIN_NS;
    if (bin >= CYCLE_STATS_BINS) {
        bin = CYCLE_STATS_BINS - 1;
    }
    st->bins[bin]++;
    st->n++;
    st->sum_ns += l;
    if (l > st->max_ns) {
        st->max_ns = l;
    }
}

int64_t cycle_stats_quantile_ns(const daemon_cycle_stats_t *st, double fraction)
{
    const double want = fraction * (double)st->n;
    uint64_t seen = 0;
    for (int64_t b = 0; b < CYCLE_STATS_BINS; b++) {
        seen += st->bins[b];
        if ((double)seen >= want) {
            return (b + 1) * CYCLE_STATS_BIN_NS;
        }
    }
    return CYCLE_STATS_BINS * (int64_t)CYCLE_STATS_BIN_NS;
}

void cycle_stats_print(const daemon_cycle_stats_t *st, const char *what, FILE *f)
{
    if (st->n == 0) {
        return;
    }
    (void)fprintf(f, "latctld: %s over %llu cycles: mean %.1f us, p99 < %.0f us, max %.1f us\n",
                  what, (unsigned long long)st->n, (double)st->sum_ns / (double)st->n / 1e3,
                  (double)cycle_stats_quantile_ns(st, 0.99) / 1e3, (double)st->max_ns / 1e3);
}
