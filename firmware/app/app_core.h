/*
 * app_core.h — the controller core as the cycle uses it, chosen at build time by one define:
 *   APP_CORE_FIXED = 1   the fixed-point core (firmware/core_q, latq_*): integer arithmetic,
 *                        the Cortex-M0 build; vehicle, table and trajectory are converted to
 *                        their Q formats here, into storage inside app_core_t, whenever the
 *                        cycle hands over another one (a new pointer or trajectory id)
 *   otherwise (default)  the float core (firmware/core, lat_*)
 * Values at this border are float SI either way: the caller's per-cycle inputs (blend, measured
 * road-wheel angle), the held and sent angles, and a lat_result_t filled from the Q result
 * (exact power-of-two scalings). The cycle's code is the same for both; only this file pair
 * knows which core runs.
 * Fixed storage: APP_CORE_MAX_POINTS trajectory points and APP_CORE_MAX_GAINS table values
 * (overridable with -D; a larger trajectory or table is refused like a bad one: the core holds
 * and flags LAT_FLAG_BAD_INPUT).
 */
#ifndef APP_CORE_H
#define APP_CORE_H

#include <stdbool.h>
#include <stdint.h>

#include "lat_table.h"
#include "lat_types.h"

#ifndef APP_CORE_FIXED
#define APP_CORE_FIXED 0
#endif

#if APP_CORE_FIXED
#include "latq_table.h"
#include "latq_types.h"
#ifndef APP_CORE_MAX_POINTS
#define APP_CORE_MAX_POINTS 4096u
#endif
#ifndef APP_CORE_MAX_GAINS
#define APP_CORE_MAX_GAINS 8192u
#endif
#endif

typedef struct {
#if APP_CORE_FIXED
    latq_ctx_t ctx;
    const lat_vehicle_t *vehicle_src; /**< what vehicle/table/traj were converted from */
    const lat_table_t *table_src;
    const lat_traj_point_t *traj_src;
    uint32_t traj_src_id, traj_src_count;
    bool converted_ok;                /**< vehicle and table converted */
    bool traj_ok;
    latq_vehicle_t vehicle;
    latq_table_t table;
    latq_traj_t traj;
    int32_t gains_q24[APP_CORE_MAX_GAINS];
    latq_traj_point_t points[APP_CORE_MAX_POINTS];
#else
    lat_ctx_t ctx;
#endif
} app_core_t;

/** This cycle's caller inputs (lat_ctx_t's caller fields). */
typedef struct {
    float blend;              /**< α ∈ [0, 1] */
    bool measured_valid;      /**< measured_rad is fresh */
    float measured_rad;       /**< measured road-wheel angle */
} app_core_inputs_t;

/** Clear everything (lat_cycle_reset). */
void app_core_reset(app_core_t *c);

/** Forget the search state, keep the actuator state (last output, history, estimate). */
void app_core_forget_search(app_core_t *c);

/** Not steering: hold at angle_rad (lat_cycle_hold). */
void app_core_hold(app_core_t *c, float angle_rad);

/** One core cycle (lat_cycle_run) with the caller's inputs `in`. */
void app_core_run(app_core_t *c, const lat_vehicle_t *vehicle, const lat_table_t *table,
                  const lat_traj_t *traj, const lat_state_t *state, float dt_s,
                  const app_core_inputs_t *in, lat_result_t *out);

/** A later stage sent less than asked (lat_cycle_take_sent). */
void app_core_take_sent(app_core_t *c, const lat_table_t *table, float sent_rad);

#endif /* APP_CORE_H */
