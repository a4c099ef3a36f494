/*
 * fuzz_core_cycle — the whole controller cycle fed arbitrary finite and non-finite inputs.
 *
 * Setup (once): the sedan vehicle and its builtin gain table, and a 200 m path with a lane
 * change and a curve. The input is a sequence of 28-byte records: x_mm, y_mm (int32, near the
 * path or anywhere), φ, vx, vy, φ̇, dt (float32 bit patterns, so NaN, ±Inf, denormals and huge
 * values all occur), run as consecutive cycles on one context. The caller's per-cycle inputs
 * come from the same record: bit 0 of y_mm gives a measured road-wheel angle (vy's bit pattern,
 * any float), bit 1 holds the core first (lat_cycle_hold) at φ̇ when that is an angle the wheel
 * can be at (finite, within ±max_steer, as an app's measured angle is), and the blend is φ's
 * bit pattern (any float, NaN included). Invariants every cycle: δ is
 * finite and within ±max_steer; it moved at most max_steer_rate·dt from the last δ when dt is
 * a sane positive time; a cycle that flags BAD_INPUT, REVERSE or BELOW_ENGAGE held the last δ;
 * the matched index lies on the path.
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "builtin_table.h"
#include "fuzz_check.h"
#include "lat_cycle.h"

#define PATH_POINTS 2001u

static lat_traj_point_t path[PATH_POINTS];
static lat_traj_t traj;
static lat_table_t table;
static const lat_vehicle_t vehicle = {
    .a_m = 1.015f, .b_m = 1.895f, .cf_n_rad = -110000.0f, .cr_n_rad = -110000.0f,
    .m_kg = 1412.0f, .iz_kg_m2 = 1536.7f, .max_steer_rad = 0.6f, .max_steer_rate_rad_s = 0.4f,
    .preview_time_s = 0.05f, .engage_speed_m_s = 0.3f, .theta_ref = LAT_THETA_REF_SEED,
    .max_feedback_lat_error_m = 0.3f,
};

static void setup(void)
{
    /* 0.1 m spacing: straight, then y = 3.5·s(x) over 100 m with a smooth step. */
    for (uint32_t i = 0; i < PATH_POINTS; i++) {
        const float x = 0.1f * (float)i;
        const float u = fminf(fmaxf((x - 50.0f) / 100.0f, 0.0f), 1.0f);
        const float pi = 3.14159265f;
        const float y = 1.75f * (1.0f - cosf(pi * u));
        const float dy = (x > 50.0f && x < 150.0f) ? 1.75f * pi / 100.0f * sinf(pi * u) : 0.0f;
        const float ddy = (x > 50.0f && x < 150.0f) ? 1.75f * pi * pi / 1e4f * cosf(pi * u) : 0.0f;
        path[i] = (lat_traj_point_t){.x_m = x, .y_m = y, .theta_rad = atanf(dy),
                                     .kappa_1_m = ddy / powf(1.0f + dy * dy, 1.5f)};
    }
    traj = (lat_traj_t){.points = path, .count = PATH_POINTS, .origin_x_mm = 500000000,
                        .origin_y_mm = -2000000, .id = 1u};
    uint32_t total_bytes;
    memcpy(&total_bytes, &latctl_builtin_table[8], sizeof total_bytes);
    FUZZ_CHECK(total_bytes <= LATCTL_BUILTIN_TABLE_CAPACITY);
    FUZZ_CHECK(lat_table_open(&table, latctl_builtin_table, total_bytes) == LAT_TABLE_OK);
}

static float f32_at(const uint8_t *p)
{
    float f;
    memcpy(&f, p, sizeof f);
    return f;
}

static int32_t i32_at(const uint8_t *p)
{
    int32_t v;
    memcpy(&v, p, sizeof v);
    return v;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static bool ready;
    if (!ready) {
        setup();
        ready = true;
    }
    lat_ctx_t ctx;
    lat_cycle_reset(&ctx);
    for (size_t off = 0; off + 28u <= size; off += 28u) {
        const uint8_t *r = &data[off];
        /* Positions stay near the path's origin half the time so real tracking is exercised. */
        const int32_t dx = i32_at(r), dy = i32_at(r + 4);
        const bool near = (dx & 1) == 0;
        const lat_state_t st = {
            .x_mm = near ? traj.origin_x_mm + (dx % 250000) : dx,
            .y_mm = near ? traj.origin_y_mm + (dy % 20000) : dy,
            .phi_rad = f32_at(r + 8),
            .vx_m_s = f32_at(r + 12),
            .vy_m_s = f32_at(r + 16),
            .yaw_rate_rad_s = f32_at(r + 20),
        };
        const float dt = f32_at(r + 24);
        if ((dy & 2) != 0 && isfinite(st.yaw_rate_rad_s) &&
            fabsf(st.yaw_rate_rad_s) <= vehicle.max_steer_rad) {
            lat_cycle_hold(&ctx, st.yaw_rate_rad_s);
        }
        ctx.measured_valid = (dy & 1) != 0;
        ctx.measured_delta_rad = st.vy_m_s;
        ctx.blend = st.phi_rad;
        const float last = ctx.last_delta_rad;
        lat_result_t res;
        const uint32_t flags = lat_cycle_run(&ctx, &vehicle, &table, &traj, &st, dt, &res);
        FUZZ_CHECK(flags == res.flags);
        FUZZ_CHECK(isfinite(res.delta_rad));
        FUZZ_CHECK(fabsf(res.delta_rad) <= vehicle.max_steer_rad);
        FUZZ_CHECK(res.delta_rad == ctx.last_delta_rad);
        if ((flags & (LAT_FLAG_BAD_INPUT | LAT_FLAG_REVERSE | LAT_FLAG_BELOW_ENGAGE)) != 0u) {
            FUZZ_CHECK(res.delta_rad == last);
        } else {
            FUZZ_CHECK(res.match_index < traj.count);
            if (isfinite(dt) && dt > 0.0f && dt < 1.0f) {
                FUZZ_CHECK(fabsf(res.delta_rad - last) <=
                           vehicle.max_steer_rate_rad_s * dt * 1.0001f + 1e-6f);
            }
        }
    }
    return 0;
}
