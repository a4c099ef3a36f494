/*
 * fuzz_app_cycle — latctld's whole per-cycle app on a hostile bus: every input frame, the two
 * vehicle-integration frames (STEERING_STATUS, ADAS_REQUEST) included, through app_frame_rx_handle,
 * and a cycle (app_cycle_run: engage, override, EPS states, actuator monitor, core, envelope, the
 * three output frames) whenever a POSE_HEADING closes a sample.
 *
 * Setup (once): tables/sedan.toml and build/tables/sedan.bin (run from the repository root, as
 * `make fuzz` does), a 2 km straight trajectory along +x from the origin. The input is a stream
 * of 11-byte records [id_lo, id_hi, len, 8 data bytes]: the ID is 0x100 + (id_lo % 8) when bit 3
 * of id_hi is set (our inputs and their neighbours), else the raw 11 bits; when bit 7 of id_hi
 * is set the CHECKSUM byte is made valid, so the fuzzer reaches the decoded values, ENGAGE,
 * EPS_STATE and DRIVER_TORQUE, not only the CRC check. Invariants after every cycle:
 *  - all three output frames carry a valid CHECKSUM and a STEER_ANGLE inside the DBC range;
 *  - ACTIVE = 1 only with no blocking fault bit, ENGAGE = 1, EPS READY/ACTIVE, no override and
 *    INACTIVE_REASON NONE; ACTIVE = 0 always with a reason;
 *  - an ACTIVE angle passes the envelope unchanged against the previous frame and implies a
 *    steady-state lateral acceleration within max_lat_accel (the bicycle relation restated).
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "can_checksum.h"
#include "cycle.h"
#include "fuzz_check.h"
#include "latctl.h"
#include "vehicle_file.h"
#include "vehicle_file_load.h"

#define PATH_POINTS 4001u
#define CYCLE_NS 10000000ll

static vehicle_file_t vf;
static lat_table_t table;
static uint32_t table_words[16384];
static lat_traj_point_t path[PATH_POINTS];
static lat_traj_t traj;

static void setup(void)
{
    char err[256];
    if (!vehicle_file_load("tables/sedan.toml", &vf, err, sizeof err)) {
        fprintf(stderr, "fuzz_app_cycle: %s\n", err);
        FUZZ_CHECK(0);
    }
    FILE *f = fopen("build/tables/sedan.bin", "rb");
    FUZZ_CHECK(f != NULL);
    const size_t n = fread(table_words, 1, sizeof table_words, f);
    fclose(f);
    FUZZ_CHECK(lat_table_open(&table, table_words, n) == LAT_TABLE_OK);
    FUZZ_CHECK(vehicle_file_matches_table(&vf, &table, err, sizeof err));
    for (uint32_t i = 0; i < PATH_POINTS; i++) {
        path[i] = (lat_traj_point_t){0.5f * (float)i, 0.0f, 0.0f, 0.0f};
    }
    traj = (lat_traj_t){path, PATH_POINTS, 0, 0, 1u};
}

static int32_t raw_angle(const uint8_t data[8])
{
    struct latctl_steering_cmd_t m;
    FUZZ_CHECK(latctl_steering_cmd_unpack(&m, data, 8) == 0);
    return m.steer_angle;
}

static void check_cycle(const app_cycle_t *c, const app_cycle_output_t *o, int32_t prev_raw)
{
    FUZZ_CHECK(can_checksum_matches(o->steering.id, o->steering.data));
    FUZZ_CHECK(can_checksum_matches(o->status.id, o->status.data));
    FUZZ_CHECK(can_checksum_matches(o->engage_status.id, o->engage_status.data));
    struct latctl_steering_cmd_t m;
    FUZZ_CHECK(latctl_steering_cmd_unpack(&m, o->steering.data, 8) == 0);
    FUZZ_CHECK(latctl_steering_cmd_steer_angle_is_in_range(m.steer_angle));
    if (m.active == 0u) {
        FUZZ_CHECK(o->reason != CAN_REASON_NONE);
        return;
    }
    FUZZ_CHECK((o->faults & (uint16_t)~FAULT_ADVISORY_MASK) == 0);
    FUZZ_CHECK(c->inputs.engage);
    FUZZ_CHECK(c->inputs.steering.eps_state == CAN_EPS_READY ||
               c->inputs.steering.eps_state == CAN_EPS_ACTIVE);
    FUZZ_CHECK(!app_engage_overridden(&c->engage));
    FUZZ_CHECK(o->reason == CAN_REASON_NONE);
    const float vx = c->inputs.state.vx_m_s;
    const float yaw_rate = c->inputs.state.yaw_rate_rad_s;
    bool again = false;
    FUZZ_CHECK(safety_envelope_check_raw(&c->limits, vx, yaw_rate, m.steer_angle, prev_raw,
                                         &again) == m.steer_angle);
    const double v = fabs((double)vx), l = (double)(vf.vehicle.a_m + vf.vehicle.b_m);
    const double k_us = (double)vf.vehicle.m_kg / l *
                        ((double)vf.vehicle.b_m / -(double)vf.vehicle.cf_n_rad -
                         (double)vf.vehicle.a_m / -(double)vf.vehicle.cr_n_rad);
    FUZZ_CHECK(k_us > 0.0); /* the sedan understeers: its steady state bounds every angle */
    const double lat_accel = (double)vx * (double)yaw_rate;
    const double delta = can_steer_angle_from_raw(m.steer_angle);
    /* counter-steer while the measured a_y is over the limit may go beyond (safety_envelope.h) */
    const bool counter = fabs(lat_accel) > (double)vf.integration.max_lat_accel_m_s2 &&
                         delta * lat_accel < 0.0;
    FUZZ_CHECK(counter || v * v * fabs(delta) <= ((double)vf.integration.max_lat_accel_m_s2 + 1e-3) *
                                                     (l + k_us * v * v) + 1e-9);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static bool ready;
    static app_cycle_t c;
    if (!ready) {
        setup();
        ready = true;
    }
    FUZZ_CHECK(app_cycle_init(&c, &vf, &table, CYCLE_NS, 100000000ll));
    int64_t samples = 0;
    for (size_t off = 0; off + 11u <= size; off += 11u) {
        const uint8_t hi = data[off + 1];
        const uint32_t id = (hi & 0x08u) != 0 ? 0x100u + (data[off] % 8u)
                                              : ((uint32_t)data[off] | ((uint32_t)(hi & 7u) << 8));
        const size_t len = data[off + 2] % 9u;
        uint8_t payload[8];
        memcpy(payload, &data[off + 3], 8);
        if ((hi & 0x80u) != 0) {
            payload[CAN_CHECKSUM_BYTE] = can_checksum_compute(id, payload);
        }
        const int64_t t_ns = samples * CYCLE_NS;
        if (app_frame_rx_handle(&c.rx, &c.inputs, id, payload, len, t_ns)) {
            const int32_t prev_raw = c.out.last_raw;
            app_cycle_output_t o;
            app_cycle_run(&c, t_ns, (samples % 97) == 50 ? NULL : &traj, 0, &o);
            check_cycle(&c, &o, prev_raw);
            (void)raw_angle(o.steering.data);
            samples++;
        }
    }
    return 0;
}
