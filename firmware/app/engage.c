/* engage.c — ENGAGE, EPS state, driver override, engage bounds and blend (see engage.h). */
#include "engage.h"

#include <math.h>
#include <string.h>

#include "fault_bits.h"

void app_engage_init(app_engage_t *e, const app_engage_params_t *p)
{
    (void)memset(e, 0, sizeof *e);
    e->p = *p;
}

uint16_t app_engage_update(app_engage_t *e, const app_engage_inputs_t *in, int64_t now_ns)
{
    if (e->engage_last && !in->engage) {
        e->actuator_fault = false; /* the driver switched off: a new engagement may try again */
    }
    e->engage_last = in->engage;
    if (in->eps_state == CAN_EPS_PERM_FAULT) {
        e->perm_fault = true;
    }
    const bool high = fabsf(in->driver_torque_nm) > e->p.torque_threshold_nm;
    if (!e->torque_seen || high != e->torque_high) {
        e->torque_seen = true;
        e->torque_high = high;
        e->torque_since_ns = now_ns;
    }
    const int64_t run_ns = now_ns - e->torque_since_ns;
    if (!e->overriding && high && run_ns >= e->p.override_ns) {
        e->overriding = true;
    } else if (e->overriding && !high && run_ns >= e->p.release_ns) {
        e->overriding = false;
    } else {
        /* the run has not lasted its time yet: the override stays as it is */
    }
    const bool eps_fault = in->eps_state == CAN_EPS_TEMP_FAULT || e->perm_fault;
    return eps_fault || e->actuator_fault ? (uint16_t)FAULT_EPS_FAULT : 0u;
}

void app_engage_latch_actuator_fault(app_engage_t *e)
{
    e->actuator_fault = true;
}

bool app_engage_overridden(const app_engage_t *e)
{
    return e->overriding;
}

static bool errors_small(const app_engage_t *e, const app_engage_inputs_t *in)
{
    return in->errors_known && fabsf(in->e_d_m) <= e->p.max_lat_error_m &&
           fabsf(in->e_phi_rad) <= e->p.max_heading_error_rad;
}

static bool eps_ready(can_eps_state_t s)
{
    return s == CAN_EPS_READY || s == CAN_EPS_ACTIVE;
}

bool app_engage_allowed(const app_engage_t *e, const app_engage_inputs_t *in, bool was_active)
{
    return in->engage && eps_ready(in->eps_state) && !e->overriding &&
           (was_active || errors_small(e, in));
}

float app_engage_blend_factor(const app_engage_t *e, int64_t now_ns)
{
    if (!e->active) {
        return 0.0f; /* if this cycle engages, its first command carries no error feedback */
    }
    if (!(e->p.blend_time_s > 0.0f)) {
        return 1.0f;
    }
    const int64_t active_ns = now_ns - e->active_since_ns;
    const double active_s = (double)active_ns * 1e-9;
    const float alpha = (float)active_s / e->p.blend_time_s;
    return alpha > 1.0f ? 1.0f : (alpha < 0.0f ? 0.0f : alpha);
}

void app_engage_note_state(app_engage_t *e, can_latctl_state_t state, int64_t now_ns)
{
    const bool active = state == CAN_STATE_ACTIVE;
    if (active && !e->active) {
        e->active_since_ns = now_ns;
    }
    e->active = active;
}

can_inactive_reason_t app_engage_reason(const app_engage_t *e, const app_engage_inputs_t *in,
                                        const app_engage_situation_t *s)
{
    if (s->state == CAN_STATE_ACTIVE) {
        return CAN_REASON_NONE;
    }
    if (s->state == CAN_STATE_INIT) {
        return CAN_REASON_INIT;
    }
    if (e->perm_fault) {
        return CAN_REASON_EPS_PERM_FAULT;
    }
    if (in->eps_state == CAN_EPS_TEMP_FAULT && (s->faults & FAULT_INTEGRATION_TIMEOUT) == 0) {
        return CAN_REASON_EPS_TEMP_FAULT;
    }
    if (e->actuator_fault) {
        return CAN_REASON_ACTUATOR_MISMATCH;
    }
    if (s->state == CAN_STATE_FAULT) {
        return CAN_REASON_FAULT;
    }
    if (!in->engage) {
        return CAN_REASON_NOT_ENGAGED;
    }
    if (!eps_ready(in->eps_state)) {
        return CAN_REASON_EPS_NOT_READY;
    }
    if (e->overriding) {
        return e->torque_high ? CAN_REASON_DRIVER_OVERRIDE : CAN_REASON_DRIVER_RELEASE;
    }
    if (!s->hold_done) {
        return CAN_REASON_ENGAGE_HOLD;
    }
    if (!s->speed_ok) {
        return CAN_REASON_BELOW_ENGAGE_SPEED;
    }
    return CAN_REASON_ERROR_TOO_LARGE;
}

const char *app_engage_reason_name(can_inactive_reason_t reason)
{
    switch (reason) {
    case CAN_REASON_NONE:
        return "NONE";
    case CAN_REASON_INIT:
        return "INIT";
    case CAN_REASON_EPS_PERM_FAULT:
        return "EPS_PERM_FAULT";
    case CAN_REASON_EPS_TEMP_FAULT:
        return "EPS_TEMP_FAULT";
    case CAN_REASON_ACTUATOR_MISMATCH:
        return "ACTUATOR_MISMATCH";
    case CAN_REASON_FAULT:
        return "FAULT";
    case CAN_REASON_NOT_ENGAGED:
        return "NOT_ENGAGED";
    case CAN_REASON_EPS_NOT_READY:
        return "EPS_NOT_READY";
    case CAN_REASON_DRIVER_OVERRIDE:
        return "DRIVER_OVERRIDE";
    case CAN_REASON_DRIVER_RELEASE:
        return "DRIVER_RELEASE";
    case CAN_REASON_ENGAGE_HOLD:
        return "ENGAGE_HOLD";
    case CAN_REASON_BELOW_ENGAGE_SPEED:
        return "BELOW_ENGAGE_SPEED";
    case CAN_REASON_ERROR_TOO_LARGE:
        return "ERROR_TOO_LARGE";
    default:
        return "?";
    }
}
