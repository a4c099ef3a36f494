/* actuator_monitor.c — measured road-wheel angle against the open-loop EPS model (see header). */
#include "actuator_monitor.h"

#include <math.h>
#include <string.h>

bool app_actuator_monitor_init(app_actuator_monitor_t *m, float delay_s, float lag_s, float cycle_s,
                               float tolerance_rad, float mismatch_time_s)
{
    (void)memset(m, 0, sizeof *m);
    if (!(delay_s >= 0.0f && delay_s <= 0.16f) || !(lag_s > 0.0f) || !isfinite(lag_s) ||
        !(cycle_s > 0.0f) || !isfinite(cycle_s) || !(tolerance_rad > 0.0f) ||
        !isfinite(tolerance_rad) || !(mismatch_time_s > 0.0f) || !isfinite(mismatch_time_s)) {
        return false;
    }
    const double ts = (double)cycle_s, tau = (double)lag_s;
    double whole = floor((double)delay_s / ts);
    double theta = (double)delay_s - whole * ts;
    if (whole >= (double)LAT_MAX_DELAY_STATES) {
        whole = (double)LAT_MAX_DELAY_STATES;
        theta = 0.0;
    }
    const double rest = exp(-(ts - theta) / tau);
    m->model = (lat_actuator_model_t){
        .phi = (float)exp(-ts / tau),
        .g0 = (float)(1.0 - rest),
        .g1 = (float)(rest * (1.0 - exp(-theta / tau))),
        .m = (uint32_t)whole,
    };
    m->tolerance_rad = tolerance_rad;
    /* to the µs: float32 0.3 s is 0.300000012, which would judge one cycle late */
    m->mismatch_ns = (int64_t)llround((double)mismatch_time_s * 1e6) * 1000;
    return true;
}

bool app_actuator_monitor_check(app_actuator_monitor_t *m, bool fresh, float measured_rad,
                                int64_t now_ns)
{
    if (!m->tracking) {
        m->residual_rad = 0.0f;
        m->over = false;
        if (fresh) { /* steering may begin this cycle: the model starts where the wheel is */
            m->est_rad = measured_rad;
            for (unsigned i = 0u; i < (unsigned)LAT_MAX_DELAY_STATES; i++) {
                m->hist_rad[i] = measured_rad;
            }
            m->anchored = true;
        }
        return false;
    }
    if (!fresh) {
        return false; /* a late status frame: judge the next one (its absence is a timeout) */
    }
    m->residual_rad = measured_rad - m->est_rad;
    if (!(fabsf(m->residual_rad) <= m->tolerance_rad)) {
        if (!m->over) {
            m->over = true;
            m->over_since_ns = now_ns;
        }
        return now_ns - m->over_since_ns >= m->mismatch_ns;
    }
    m->over = false;
    return false;
}

void app_actuator_monitor_follow(app_actuator_monitor_t *m, float sent_rad)
{
    if (!m->anchored) { /* steering without a measured angle yet: start from the command */
        m->est_rad = sent_rad;
        for (unsigned i = 0u; i < (unsigned)LAT_MAX_DELAY_STATES; i++) {
            m->hist_rad[i] = sent_rad;
        }
        m->anchored = true;
    }
    m->est_rad = lat_actuator_next_rad(&m->model, m->est_rad, sent_rad, m->hist_rad);
    lat_actuator_push(m->hist_rad, sent_rad);
    m->tracking = true;
}

void app_actuator_monitor_restart(app_actuator_monitor_t *m)
{
    m->tracking = false;
    m->anchored = false;
    m->residual_rad = 0.0f;
    m->over = false;
}
