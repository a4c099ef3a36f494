/*
 * telemetry_writer — pushes N synthetic cycle records and a few trajectory events through the
 * telemetry module into an LCM URL (a file:// log in the tests), so Python can decode them with
 * the lcm package's own generated types and check every field.
 * Usage: telemetry_writer URL N
 * Record i carries cycle = i, utime = 1000·i, delta_rad = i·1e-3, e[j] = i + j/10, k[j] = −(j+1),
 * match_index = 3·i, faults = i % 17, state = i % 4, active = (i % 2 == 0).
 */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "telemetry.h"

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: telemetry_writer URL N\n");
        return 1;
    }
    const long n = strtol(argv[2], NULL, 10);
    char err[256];
    telemetry_t *tel = telemetry_open(argv[1], err, sizeof err);
    if (tel == NULL) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    long pushed = 0;
    for (long i = 0; i < n; ++i) {
        latctl_lcm_cycle_t c = {0};
        c.cycle = i;
        c.utime = 1000 * i;
        c.state = (int8_t)(i % 4);
        c.faults = (int32_t)(i % 17);
        c.active = (int8_t)(i % 2 == 0);
        c.delta_rad = (float)i * 1e-3f;
        for (int j = 0; j < 4; ++j) {
            c.e[j] = (float)i + (float)j / 10.0f;
            c.k[j] = -(float)(j + 1);
        }
        c.match_index = (int32_t)(3 * i);
        c.x_m = 500000.0 + (double)i * 0.001;
        /* The ring drops when full by design; the writer waits so the test sees every record. */
        while (!telemetry_push_cycle(tel, &c)) {
            const struct timespec t = {.tv_sec = 0, .tv_nsec = 1000000};
            nanosleep(&t, NULL);
        }
        ++pushed;
    }
    telemetry_push_traj_event(tel, 7, 42, 100, LATCTL_LCM_TRAJ_EVENT_T_REJECTED, "count 1 < 2");
    telemetry_close(tel);
    printf("%ld\n", pushed);
    return 0;
}
