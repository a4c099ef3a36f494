/*
 * daemon_clock.h — the daemon's time base, in int64 ns.
 *
 * Timer mode: CLOCK_MONOTONIC; a frame's time is its kernel receive stamp (CLOCK_REALTIME)
 * moved onto CLOCK_MONOTONIC with the offset between the two clocks measured at each wake-up,
 * so a wall-clock step between two wake-ups moves at most one batch of frames.
 * Frame mode: the daemon clock is not read from the OS at all: it is (closed samples) × cycle
 * time, so a slow or paused simulator never ages anything.
 */
#ifndef DAEMON_CLOCK_H
#define DAEMON_CLOCK_H

#include <stdint.h>
#include <time.h>

static inline int64_t daemon_clock_ns(clockid_t clock)
{
    struct timespec ts;
    (void)clock_gettime(clock, &ts); /* MONOTONIC/REALTIME cannot fail with a valid pointer */
    return (int64_t)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

#endif /* DAEMON_CLOCK_H */
