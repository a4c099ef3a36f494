/* rt.c — SCHED_FIFO and mlockall when permitted (see rt.h). */
#include "rt.h"

#include <errno.h>
#include <sched.h>
#include <string.h>
#include <sys/mman.h>

daemon_rt_status_t rt_setup(int priority, FILE *log)
{
    daemon_rt_status_t st = {false, false};
    const struct sched_param sp = {.sched_priority = priority};
    if (sched_setscheduler(0, SCHED_FIFO, &sp) == 0) {
        st.fifo = true;
    } else {
        (void)fprintf(log,
                      "latctld: warning: SCHED_FIFO %d not set (%s): cycle timing is best-effort\n",
                      priority, strerror(errno));
    }
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
        st.locked = true;
    } else {
        (void)fprintf(log, "latctld: warning: mlockall failed (%s): page faults may delay cycles\n",
                      strerror(errno));
    }
    return st;
}
