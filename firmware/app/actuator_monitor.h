/*
 * actuator_monitor.h — does the steering do what it is told? The measured road-wheel angle
 * (STEERING_STATUS.ROAD_WHEEL_ANGLE) against an open-loop model of the EPS driven by the very
 * angles latctl sent, from the vehicle file's actuator_delay D and actuator_lag τ at the cycle
 * period T (the lat_actuator.h recursion, D = m·T + θ):
 *     δ̂[k+1] = φ·δ̂[k] + g0·u[k−m] + g1·u[k−m−1],  φ = e^{−T/τ}, g0 = 1 − e^{−(T−θ)/τ},
 *     g1 = e^{−(T−θ)/τ}·(1 − e^{−θ/τ})
 * Open loop on purpose: the core's own estimate restarts from the measured angle every cycle, so
 * its one-step prediction error is only (1 − φ) of a gap (10 % at τ = 0.1 s, 10 ms) and would
 * hide a stuck wheel. This one starts from the measured angle when steering begins and then
 * follows the commands only, so a stuck, slowed or wrong-way actuator shows as the full gap.
 * A delay longer than LAT_MAX_DELAY_STATES periods is modelled as that many (its g1 as 0).
 *
 * Per cycle: app_actuator_monitor_check at the start (residual = measured − δ̂ of this cycle; true
 * once |residual| > tolerance has lasted mismatch_time: the ACTUATOR_MISMATCH fault), then
 * app_actuator_monitor_follow(sent angle) when the cycle sent ACTIVE = 1, or
 * app_actuator_monitor_restart when it did not (the monitor sleeps until steering begins).
 * Pure, O(LAT_MAX_DELAY_STATES) per cycle, no allocation.
 */
#ifndef APP_ACTUATOR_MONITOR_H
#define APP_ACTUATOR_MONITOR_H

#include <stdbool.h>
#include <stdint.h>

#include "lat_actuator.h"

typedef struct {
    lat_actuator_model_t model;
    float tolerance_rad;
    int64_t mismatch_ns;
    bool tracking;         /**< the previous cycle was ACTIVE: δ̂ follows the commands */
    bool anchored;         /**< δ̂ was set from a measured angle since the last restart */
    float est_rad;         /**< δ̂ of the current cycle */
    float hist_rad[LAT_MAX_DELAY_STATES]; /**< u[k−1], u[k−2], … as sent */
    float residual_rad;    /**< of the last check; 0 while not tracking */
    bool over;             /**< |residual| > tolerance in the current run */
    int64_t over_since_ns;
} app_actuator_monitor_t;

/**
 * Set up from delay_s ∈ [0, 0.16], lag_s > 0, cycle_s > 0, tolerance_rad > 0,
 * mismatch_time_s > 0. Returns false (m zeroed) for values outside those ranges.
 */
bool app_actuator_monitor_init(app_actuator_monitor_t *m, float delay_s, float lag_s, float cycle_s,
                               float tolerance_rad, float mismatch_time_s);

/**
 * Start of a cycle at now_ns: `fresh` says a new STEERING_STATUS came since the last cycle and
 * `measured_rad` is its angle. Returns true when the mismatch has lasted mismatch_time.
 */
bool app_actuator_monitor_check(app_actuator_monitor_t *m, bool fresh, float measured_rad,
                                int64_t now_ns);

/** End of an ACTIVE cycle: `sent_rad` is the STEER_ANGLE of its frame (as encoded). */
void app_actuator_monitor_follow(app_actuator_monitor_t *m, float sent_rad);

/** End of a cycle that did not steer: sleep; the next steering starts from the measurement. */
void app_actuator_monitor_restart(app_actuator_monitor_t *m);

#endif /* APP_ACTUATOR_MONITOR_H */
