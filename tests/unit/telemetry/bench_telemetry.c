/*
 * bench_telemetry — what --lcm costs the control cycle: the cycle's telemetry_push_cycle (a copy
 * into the ring) against the baseline of publishing synchronously in the cycle (encode + write
 * through LCM), side by side in one run, on the same provider (an LCM log file: no network).
 * Prints ns per record (median and p99 of N records) and the ratio.
 * Usage: bench_telemetry DIR [N]
 */
#include <lcm/lcm.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "telemetry.h"

static int64_t now_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (int64_t)t.tv_sec * 1000000000ll + t.tv_nsec;
}

static int cmp_i64(const void *a, const void *b)
{
    const int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
    return (x > y) - (x < y);
}

static void report(const char *what, int64_t *ns, size_t n, double *median_out, double *max_out)
{
    qsort(ns, n, sizeof ns[0], cmp_i64);
    *median_out = (double)ns[n / 2];
    *max_out = (double)ns[n - 1];
    printf("  %-34s median %8.0f ns   p99 %8.0f ns   max %8.0f ns\n", what, *median_out,
           (double)ns[n * 99 / 100], (double)ns[n - 1]);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: bench_telemetry DIR [N]\n");
        return 1;
    }
    const size_t n = argc > 2 ? (size_t)strtoul(argv[2], NULL, 10) : 20000u;
    int64_t *ns = calloc(n, sizeof *ns);
    char url[512], err[256];
    latctl_lcm_cycle_t c;
    memset(&c, 0, sizeof c);
    c.delta_rad = 0.01f;

    /* Baseline: the naive way, publishing inside the cycle. */
    snprintf(url, sizeof url, "file://%s/sync.lcmlog?mode=w", argv[1]);
    lcm_t *lcm = lcm_create(url);
    if (lcm == NULL || ns == NULL) {
        fprintf(stderr, "bench_telemetry: cannot open %s\n", url);
        return 2;
    }
    for (size_t i = 0; i < n; i++) {
        c.cycle = (int64_t)i;
        const int64_t t0 = now_ns();
        latctl_lcm_cycle_t_publish(lcm, "LATCTL_CYCLE", &c);
        ns[i] = now_ns() - t0;
    }
    lcm_destroy(lcm);
    printf("telemetry publish cost per control cycle (%zu records, LCM file provider):\n", n);
    double sync_median, push_median, sync_max, push_max;
    report("baseline: publish in the cycle", ns, n, &sync_median, &sync_max);

    /* latctld: push into the ring, the worker publishes. Paced like a 1 kHz cycle so the
     * worker keeps up, as it does at 100 Hz. */
    snprintf(url, sizeof url, "file://%s/ring.lcmlog?mode=w", argv[1]);
    telemetry_t *tel = telemetry_open(url, err, sizeof err);
    if (tel == NULL) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    const struct timespec pace = {.tv_sec = 0, .tv_nsec = 1000000};
    for (size_t i = 0; i < n; i++) {
        c.cycle = (int64_t)i;
        const int64_t t0 = now_ns();
        telemetry_push_cycle(tel, &c);
        ns[i] = now_ns() - t0;
        nanosleep(&pace, NULL);
    }
    const unsigned long long dropped = (unsigned long long)telemetry_dropped(tel);
    telemetry_close(tel);
    report("latctld: push into the ring", ns, n, &push_median, &push_max);
    printf("  ratio baseline / push: median %.1fx, worst case %.1fx   (records dropped: %llu)\n",
           sync_median / push_median, sync_max / push_max, dropped);
    free(ns);
    return 0;
}
