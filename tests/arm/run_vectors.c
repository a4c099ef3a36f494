/*
 * run_vectors.c — the core's test vectors (vectors.h, expected values from the float64
 * reference) through the fixed-point core and, where the build has an FPU (ARM_VECTORS_FLOAT),
 * the float core; the same file runs on the host, on a Cortex-M4F and on a Cortex-M0 under qemu.
 *
 * Per vector (after the caller's inputs: hold, blend, measured angle): the matched index equal,
 * the flags equal (but for the bits UNCOMPARED_BITS names), δ, δ before limits and the
 * actuator model's prediction within
 * DELTA_TOL_RAD (the bound tests/python/test_fixed_vs_float.py states), the errors within
 * E_TOL. Prints per core the vectors run, failures, worst |Δδ| in nrad and a CRC-32 of its raw
 * results: the fixed core's (integer arithmetic) and the float core's (IEEE single operations
 * only, no contraction, its own sin/cos: lat_trig.h) are identical on every target, which make
 * checks.
 * Returns 0 when every vector passed.
 */
#include <math.h>
#include <stdbool.h>
#include <string.h>

#include "lat_crc32.h"
#include "lat_cycle.h"
#include "latq_cycle.h"
#include "latq_traj.h"
#include "latq_vehicle.h"
#include "report.h"
#include "vectors.h"

#define DELTA_TOL_RAD 5e-5f
static const float E_TOL[LAT_N_STATES] = { 5e-5f, 1e-4f, 1e-5f, 1e-5f };
/* bits not compared: the limit bits may flip within rounding of a limit (δ is compared), and
 * the reference searches fully every cycle, so FULL_SEARCH is its constant */
#define UNCOMPARED_BITS \
    ((uint32_t)(LAT_FLAG_ANGLE_LIMIT | LAT_FLAG_RATE_LIMIT | LAT_FLAG_FULL_SEARCH))

/* what each core produced for one vector, as floats */
typedef struct {
    float delta, delta_unlimited, e[LAT_N_STATES];
    uint32_t index, flags;
    float act_pred;
} outcome_t;

typedef struct {
    uint32_t failures;
    float worst_delta;
} tally_t;

static bool check(const arm_vector_t *v, const outcome_t *o, tally_t *t)
{
    bool ok = o->index == v->index && (o->flags & ~UNCOMPARED_BITS) == (v->flags & ~UNCOMPARED_BITS);
    const float dd = fmaxf(fmaxf(fabsf(o->delta - v->delta_rad),
                                 fabsf(o->delta_unlimited - v->delta_unlimited_rad)),
                           fabsf(o->act_pred - v->act_pred_rad));
    ok = ok && dd <= DELTA_TOL_RAD;
    for (uint32_t i = 0; i < LAT_N_STATES; i++) {
        ok = ok && fabsf(o->e[i] - v->e[i]) <= E_TOL[i];
    }
    t->worst_delta = fmaxf(t->worst_delta, dd);
    if (!ok) {
        t->failures++;
    }
    return ok;
}

static void summary(const char *core, const tally_t *t)
{
    report_text(core);
    report_text(": ");
    report_int(arm_vector_count);
    report_text(" vectors, ");
    report_int(t->failures);
    report_text(" failed, worst |delta - reference| ");
    report_int((int64_t)(t->worst_delta * 1e9f));
    report_text(" nrad\n");
}

static float q_to_f(int32_t v, unsigned frac) { return ldexpf((float)v, -(int)frac); }

static bool run_fixed(const lat_table_t *table)
{
    latq_vehicle_t veh;
    latq_table_t qt;
    latq_traj_t traj;
    if (!latq_vehicle_init(&arm_vehicle, &veh) ||
        !latq_table_init(table, arm_gains_q24, arm_gains_capacity, &qt) ||
        latq_traj_init(&arm_traj, arm_points_q, arm_points_capacity, &traj, NULL) !=
            LATQ_TRAJ_OK) {
        report_text("fixed core: conversion at start-up failed\n");
        return false;
    }
    latq_ctx_t ctx;
    latq_cycle_reset(&ctx);
    tally_t t = { 0, 0.0f };
    uint32_t crc = 0, saturations = 0;
    for (uint32_t n = 0; n < arm_vector_count; n++) {
        const arm_vector_t *v = &arm_vectors[n];
        if (v->fresh) {
            latq_cycle_reset(&ctx);
        }
        if (v->hold) {
            latq_cycle_hold(&ctx, v->hold_q24);
        }
        ctx.blend_q30 = v->blend_q30;
        ctx.measured_valid = v->measured;
        ctx.measured_delta_q28 = v->measured_q28;
        latq_result_t r;
        latq_cycle_run(&ctx, &veh, &qt, &traj, &v->state, arm_dt_s, &r);
        crc = lat_crc32_update(crc, &r, sizeof r);
        saturations += r.saturations;
        const outcome_t o = {
            q_to_f(r.delta_q24, LATQ_DELTA_FRAC), q_to_f(r.delta_unlimited_q24, LATQ_DELTA_FRAC),
            { q_to_f(r.e_d_q16, LATQ_POS_FRAC), q_to_f(r.e_d_dot_q20, LATQ_SPEED_FRAC),
              q_to_f(r.e_phi_q29, LATQ_RAD_FRAC), q_to_f(r.e_phi_dot_q24, LATQ_RATE_FRAC) },
            r.match_index, r.flags, q_to_f(r.act_pred_q28, LATQ_ANGLE_FRAC),
        };
        if (!check(v, &o, &t) && t.failures <= 3u) {
            report_text("fixed core: vector ");
            report_int(n);
            report_text(" failed\n");
        }
    }
    summary("fixed core", &t);
    report_text("fixed core: saturations ");
    report_int(saturations);
    report_text(", results crc32 ");
    report_int(crc);
    report_text("\n");
    return t.failures == 0u && saturations == 0u;
}

#if defined(ARM_VECTORS_FLOAT)
static bool run_float(const lat_table_t *table)
{
    lat_ctx_t ctx;
    lat_cycle_reset(&ctx);
    tally_t t = { 0, 0.0f };
    uint32_t crc = 0;
    for (uint32_t n = 0; n < arm_vector_count; n++) {
        const arm_vector_t *v = &arm_vectors[n];
        if (v->fresh) {
            lat_cycle_reset(&ctx);
        }
        if (v->hold) {
            lat_cycle_hold(&ctx, v->hold_rad);
        }
        ctx.blend = v->blend;
        ctx.measured_valid = v->measured;
        ctx.measured_delta_rad = v->measured_rad;
        lat_result_t r;
        memset(&r, 0, sizeof r); /* every byte defined: the CRC reads the whole struct */
        lat_cycle_run(&ctx, &arm_vehicle, table, &arm_traj, &v->state, arm_dt_s, &r);
        crc = lat_crc32_update(crc, &r, sizeof r);
        outcome_t o = { r.delta_rad, r.delta_unlimited_rad, { 0 }, r.match_index, r.flags,
                        r.act_pred_rad };
        memcpy(o.e, r.e, sizeof o.e);
        if (!check(v, &o, &t) && t.failures <= 3u) {
            report_text("float core: vector ");
            report_int(n);
            report_text(" failed\n");
        }
    }
    summary("float core", &t);
    report_text("float core: results crc32 ");
    report_int(crc);
    report_text("\n");
    return t.failures == 0u;
}
#endif

int main(void)
{
    lat_table_t table;
    if (lat_table_open(&table, arm_table_words, arm_table_bytes) != LAT_TABLE_OK) {
        report_text("the vectors' gain table did not open\n");
        return 1;
    }
    bool ok = run_fixed(&table);
#if defined(ARM_VECTORS_FLOAT)
    ok = run_float(&table) && ok;
#endif
    report_text(ok ? "vectors: PASS\n" : "vectors: FAIL\n");
    return ok ? 0 : 1;
}
