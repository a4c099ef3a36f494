/*
 * loop.h — latctld's one event loop: epoll over the CAN socket, a timerfd and a signalfd.
 *
 * Timer mode: a periodic CLOCK_MONOTONIC timerfd ticks at the cycle rate. On each wake-up the
 * CAN socket is drained first (so every frame received before the tick is in the sample), then
 * one cycle runs per wake-up at the tick's ideal time; a tick that found more than one expiry
 * reports CYCLE_OVERRUN. Frame mode: no timer; every POSE_HEADING frame runs the cycle at once
 * (before the next frame is read), on the sample clock (daemon_clock.h).
 * Per cycle: trajectory poll, app_cycle_run, send STEERING_CMD then LATCTL_STATUS, trace row,
 * state/fault change log lines (rate-limited).
 * Signals (blocked, read from the signalfd): SIGINT/SIGTERM stop the loop (the caller then
 * sends the final ACTIVE=0 frame); SIGHUP reloads the gain table (a failed reload keeps the
 * table in use and says why).
 */
#ifndef DAEMON_LOOP_H
#define DAEMON_LOOP_H

#include "daemon.h"

/**
 * Block SIGINT/SIGTERM/SIGHUP and create the loop's descriptors. On failure prints one line on
 * d->log and returns false (exit status EXIT_SYSTEM).
 */
bool loop_setup(daemon_t *d);

/**
 * Run until SIGINT/SIGTERM (returns 0) or a fatal system error (prints why, returns
 * EXIT_SYSTEM). Then sends the final ACTIVE=0 STEERING_CMD either way.
 */
int loop_run(daemon_t *d);

/** Close the loop's descriptors (idempotent). */
void loop_teardown(daemon_t *d);

#endif /* DAEMON_LOOP_H */
