/*
 * rt.h — real-time set-up of the process: SCHED_FIFO and locked memory, when permitted.
 *
 * Called once at start, after every buffer is allocated (mlockall(MCL_CURRENT | MCL_FUTURE)
 * then also pins later mappings). Not being permitted (no CAP_SYS_NICE / CAP_IPC_LOCK, or an
 * RLIMIT) is not an error: the daemon runs best-effort and says so in one warning line per
 * refusal on `log`.
 */
#ifndef DAEMON_RT_H
#define DAEMON_RT_H

#include <stdbool.h>
#include <stdio.h>

typedef struct {
    bool fifo;   /**< SCHED_FIFO is in effect */
    bool locked; /**< all memory is locked */
} daemon_rt_status_t;

/** Try SCHED_FIFO at `priority` (1..99) and mlockall; report what took effect. */
daemon_rt_status_t rt_setup(int priority, FILE *log);

#endif /* DAEMON_RT_H */
