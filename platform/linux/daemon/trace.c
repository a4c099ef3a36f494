/* trace.c — the per-cycle CSV trace (see trace.h). */
#include "trace.h"

#include <stdlib.h>

#define TRACE_BUFFER_BYTES ((size_t)256u * 1024u)

bool trace_open(daemon_trace_t *tr, const char *path)
{
    *tr = (daemon_trace_t){NULL, NULL, 0, false};
    if (path == NULL) {
        return true;
    }
    tr->f = fopen(path, "w");
    if (tr->f == NULL) {
        return false;
    }
    tr->buf = malloc(TRACE_BUFFER_BYTES);
    if (tr->buf == NULL || setvbuf(tr->f, tr->buf, _IOFBF, TRACE_BUFFER_BYTES) != 0) {
        (void)fclose(tr->f);
        free(tr->buf);
        *tr = (daemon_trace_t){NULL, NULL, 0, false};
        return false;
    }
    (void)fputs("time_s,state,faults,delta,delta_ff,e_d,e_d_dot,e_phi,e_phi_dot,k_r,k1,k2,k3,k4,"
                "index,flags,vx,reason,blend,clamp,steer_angle,act_residual\n",
                tr->f);
    return true;
}

void trace_row(daemon_trace_t *tr, double time_s, unsigned state, uint16_t faults,
               const lat_result_t *result, float vx_m_s, const daemon_trace_engage_t *eng)
{
    if (tr->f == NULL) {
        return;
    }
    (void)fprintf(tr->f, "%.9f,%u,%u,", time_s, state, (unsigned)faults);
    if (result != NULL) {
        (void)fprintf(tr->f, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%u,%u,",
                      (double)result->delta_rad, (double)result->delta_ff_rad,
                      (double)result->e[LAT_E_D], (double)result->e[LAT_E_D_DOT],
                      (double)result->e[LAT_E_PHI], (double)result->e[LAT_E_PHI_DOT],
                      (double)result->k_r_1_m, (double)result->k[0], (double)result->k[1],
                      (double)result->k[2], (double)result->k[3], (unsigned)result->match_index,
                      (unsigned)result->flags);
    } else {
        (void)fputs("nan,nan,nan,nan,nan,nan,nan,nan,nan,nan,nan,0,0,", tr->f);
    }
    (void)fprintf(tr->f, "%.9g,%u,%.9g,%u,%.9g,%.9g\n", (double)vx_m_s, eng->reason,
                  (double)eng->blend, eng->clamp ? 1u : 0u, (double)eng->steer_angle_rad,
                  (double)eng->act_residual_rad);
    tr->rows_since_flush++;
}

void trace_flush(daemon_trace_t *tr, uint32_t every_rows)
{
    if (tr->f == NULL || tr->rows_since_flush < every_rows) {
        return;
    }
    tr->rows_since_flush = 0;
    if (fflush(tr->f) != 0 && !tr->failed) {
        tr->failed = true;
        perror("latctld: warning: trace write failed");
    }
}

bool trace_close(daemon_trace_t *tr)
{
    if (tr->f == NULL) {
        return true;
    }
    bool ok = !tr->failed && !ferror(tr->f);
    ok = fclose(tr->f) == 0 && ok;
    free(tr->buf);
    *tr = (daemon_trace_t){NULL, NULL, 0, false};
    return ok;
}
