/* faults.c — the engagement state machine (see faults.h for the diagram and policy). */
#include "faults.h"

void app_faults_init(app_faults_t *fm, int64_t hold_ns)
{
    fm->hold_ns = hold_ns < 0 ? 0 : hold_ns;
    fm->state = CAN_STATE_INIT;
    fm->good_since_valid = false;
    fm->good_since_ns = 0;
}

can_latctl_state_t app_faults_step(app_faults_t *fm, uint16_t bits, bool engage_speed_ok,
                                   int64_t now_ns)
{
    const uint16_t blocking = (uint16_t)(bits & (uint16_t)~FAULT_ADVISORY_MASK);
    if (blocking != 0u) {
        fm->good_since_valid = false;
        const bool only_waiting = (blocking & (uint16_t)~FAULT_WAITING_MASK) == 0u;
        if (fm->state != CAN_STATE_INIT || !only_waiting) {
            fm->state = CAN_STATE_FAULT;
        }
        return fm->state;
    }
    if (!fm->good_since_valid) {
        fm->good_since_valid = true;
        fm->good_since_ns = now_ns;
    }
    /* The hold counts from the first good cycle, so "good for hold_ns" means hold_ns have
     * elapsed between that cycle's time and this one's. */
    const bool held = app_faults_hold_done(fm, now_ns);
    fm->state = held && engage_speed_ok ? CAN_STATE_ACTIVE : CAN_STATE_READY;
    return fm->state;
}

bool app_faults_hold_done(const app_faults_t *fm, int64_t now_ns)
{
    return fm->good_since_valid && now_ns - fm->good_since_ns >= fm->hold_ns;
}

const char *latctl_state_name(can_latctl_state_t state)
{
    switch (state) {
    case CAN_STATE_INIT:
        return "INIT";
    case CAN_STATE_READY:
        return "READY";
    case CAN_STATE_ACTIVE:
        return "ACTIVE";
    case CAN_STATE_FAULT:
        return "FAULT";
    default:
        break; /* a value outside the VAL_ table */
    }
    return "?";
}
