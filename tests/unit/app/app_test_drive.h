/*
 * app_test_drive.h — drive app_cycle_t (firmware/app/cycle.h) sample by sample, as the loop
 * does in frame mode, with the default vehicle and table and a straight trajectory along +x;
 * the car runs 0.5 m left of it at 10 m/s. The EPS is ideal unless told otherwise: its measured
 * angle is the last STEER_ANGLE sent with ACTIVE = 1, its state ACTIVE, no driver torque, and
 * ENGAGE = 1. A per-sample injection says what to do wrong. drive_cmocka_setup/teardown keep a
 * drive_t in cmocka's state.
 * Header-only, for test_cycle.c and test_engage.c.
 */
#ifndef APP_TEST_DRIVE_H
#define APP_TEST_DRIVE_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include <cmocka.h>

#include "cycle.h"
#include "app_test_frames.h"
#include "vehicle_file.h"
#include "vehicle_file_load.h"

#define DRIVE_T_NS 10000000ll
#define DRIVE_HOLD_NS 500000000ll
#define DRIVE_HOLD_CYCLES 50
#define DRIVE_POINTS 2000

typedef struct {
    bool drop_speed, drop_yaw, drop_pose;
    bool corrupt_xy;         /* bad CHECKSUM on POSE_XY */
    bool speed_counter_skip; /* VEHICLE_SPEED counter jumps by 2 */
    bool set_vx;             /* send vx instead of the nominal 10 m/s */
    double vx;
    bool no_traj;            /* the loop has no trajectory to give */
    uint16_t loop_faults;    /* what the loop found (bus, overrun, tx, trajectory) */
    bool drop_steering, drop_adas; /* STEERING_STATUS / ADAS_REQUEST not sent */
    bool engage_off;         /* ADAS_REQUEST.ENGAGE = 0 */
    bool set_eps;            /* send EPS_STATE eps instead of ACTIVE */
    unsigned eps;
    double torque_nm;        /* DRIVER_TORQUE */
    bool stuck;              /* the wheel stays where it is (measured angle frozen) */
    double y_m;              /* added to the car's lateral position */
    double heading_rad;      /* the car's heading (the path runs along +x) */
} drive_injection_t;

/** Nothing wrong. */
static const drive_injection_t DRIVE_GOOD = {0};

typedef struct {
    vehicle_file_t vf;
    lat_table_t table;
    uint32_t *table_bytes;
    lat_traj_point_t points[DRIVE_POINTS];
    lat_traj_t traj;
    app_cycle_t cycle;
    int64_t k;
    uint8_t speed_counter;
    double wheel_rad;        /* the EPS's road-wheel angle */
} drive_t;

typedef struct {
    app_cycle_output_t out;
    test_steering_t cmd;
    test_status_t status;
    test_engage_status_t engage;
} drive_result_t;

static inline bool drive_setup(drive_t *d)
{
    memset(d, 0, sizeof *d);
    char err[256];
    if (!vehicle_file_load("tables/sedan.toml", &d->vf, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return false;
    }
    FILE *f = fopen("build/tables/sedan.bin", "rb"); /* made from tables/sedan.toml */
    if (f == NULL) {
        return false;
    }
    d->table_bytes = calloc(65536, 1);
    const size_t n = fread(d->table_bytes, 1, 65536, f);
    fclose(f);
    if (lat_table_open(&d->table, d->table_bytes, n) != LAT_TABLE_OK) {
        return false;
    }
    for (unsigned i = 0; i < DRIVE_POINTS; i++) {
        d->points[i] = (lat_traj_point_t){0.5f * (float)i, 0.0f, 0.0f, 0.0f};
    }
    d->traj = (lat_traj_t){d->points, DRIVE_POINTS, 0, 0, 2};
    return app_cycle_init(&d->cycle, &d->vf, &d->table, DRIVE_T_NS, DRIVE_HOLD_NS);
}

static inline void drive_teardown(drive_t *d)
{
    free(d->table_bytes);
}

/** cmocka setup: a fresh drive_t in *state. */
static inline int drive_cmocka_setup(void **state)
{
    drive_t *d = malloc(sizeof *d);
    if (d == NULL || !drive_setup(d)) {
        free(d);
        return -1;
    }
    *state = d;
    return 0;
}

static inline int drive_cmocka_teardown(void **state)
{
    drive_teardown(*state);
    free(*state);
    return 0;
}

/** A cmocka test of `fn` on a fresh drive. */
#define DRIVE_TEST(fn)                                                                         \
    cmocka_unit_test_setup_teardown(fn, drive_cmocka_setup, drive_cmocka_teardown)

static inline void drive_frame(drive_t *d, test_frame_t f, int64_t t)
{
    (void)app_frame_rx_handle(&d->cycle.rx, &d->cycle.inputs, f.id, f.data, f.len, t);
}

/** One sample: the frames (as injected), then the cycle. */
static inline drive_result_t drive_step(drive_t *d, const drive_injection_t *inj)
{
    const int64_t t = d->k * DRIVE_T_NS;
    const uint8_t c = (uint8_t)(d->k % 16);
    d->speed_counter = (uint8_t)((d->speed_counter + (inj->speed_counter_skip ? 2u : 1u)) % 16u);
    if (!inj->drop_speed) {
        drive_frame(d, test_vehicle_speed(inj->set_vx ? inj->vx : 10.0, 0.0, d->speed_counter,
                                          false), t);
    }
    if (!inj->drop_yaw) {
        drive_frame(d, test_yaw_rate(0.0, c, false), t);
    }
    if (!inj->drop_steering) {
        drive_frame(d, test_steering_status(d->wheel_rad, inj->torque_nm,
                                            inj->set_eps ? inj->eps : 2u, c, false), t);
    }
    if (!inj->drop_adas) {
        drive_frame(d, test_adas_request(!inj->engage_off, c, false), t);
    }
    if (!inj->drop_pose) {
        drive_frame(d, test_pose_xy(0.1 * (double)d->k, 0.5 + inj->y_m, c, inj->corrupt_xy), t);
        drive_frame(d, test_pose_heading(inj->heading_rad, c, false), t);
    }
    drive_result_t r;
    app_cycle_run(&d->cycle, t, inj->no_traj ? NULL : &d->traj, inj->loop_faults, &r.out);
    r.cmd = test_unpack_steering(r.out.steering.data);
    r.status = test_unpack_status(r.out.status.data);
    r.engage = test_unpack_engage_status(r.out.engage_status.data);
    if (r.cmd.active && !inj->stuck) {
        d->wheel_rad = r.cmd.angle_rad;
    }
    d->k++;
    return r;
}

/** Good samples until ACTIVE has lasted `n` cycles (within 600); returns the last result. */
static inline drive_result_t drive_engage(drive_t *d, int n)
{
    drive_result_t r;
    int active = 0;
    for (int k = 0; k < 600 && active < n; k++) {
        r = drive_step(d, &DRIVE_GOOD);
        active = r.cmd.active ? active + 1 : 0;
    }
    assert_int_equal(active, n);
    return r;
}

#endif /* APP_TEST_DRIVE_H */
