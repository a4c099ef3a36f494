/*
 * test_can_frames.c — the statuses and SI values of can_frames.h. Input frames are built with
 * the cantools-generated packer (the DBC's layout, not this layer's code) and sealed with the
 * checksum rule; bit-level agreement with cantools itself is tests/python/test_dbc_codec.py.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "can_frames.h"
#include "latctl.h"

/* cmocka has no double assertion: |got - want| <= tol, both printed on failure */
static void assert_near(double got, double want, double tol)
{
    if (!(fabs(got - want) <= tol)) {
        print_error("%.17g is not %.17g (+- %g)\n", got, want, tol);
        fail();
    }
}

static void seal(uint32_t id, uint8_t frame[CAN_FRAME_DLC])
{
    frame[CAN_CHECKSUM_BYTE] = can_checksum_compute(id, frame);
}

static void speed_frame(int16_t vx_raw, int16_t vy_raw, uint8_t counter, uint8_t frame[CAN_FRAME_DLC])
{
    const struct latctl_vehicle_speed_t m = {.vx = vx_raw, .vy = vy_raw, .counter = counter};
    assert_int_equal(latctl_vehicle_speed_pack(frame, &m, CAN_FRAME_DLC), CAN_FRAME_DLC);
    seal(LATCTL_VEHICLE_SPEED_FRAME_ID, frame);
}

static void decodes_speed_in_si(void **state)
{
    (void)state;
    uint8_t f[CAN_FRAME_DLC];
    speed_frame(1234, -2000, 7, f);
    can_input_frame_t out;
    assert_int_equal(can_frame_decode_input(LATCTL_VEHICLE_SPEED_FRAME_ID, f, sizeof f, &out),
                     CAN_FRAME_OK);
    assert_int_equal(out.kind, CAN_INPUT_VEHICLE_SPEED);
    assert_int_equal(out.counter, 7);
    assert_null(out.bad_signal);
    assert_float_equal(out.u.vehicle_speed.vx_m_s, 12.34, 1e-6);
    assert_float_equal(out.u.vehicle_speed.vy_m_s, -20.0, 1e-6);
}

static void decodes_pose_to_exact_millimetres(void **state)
{
    (void)state;
    const int32_t xs[] = {-33554432, -1, 0, 1, 123456789 % 33554431, 33554431};
    for (size_t i = 0; i < sizeof xs / sizeof xs[0]; ++i) {
        uint8_t f[CAN_FRAME_DLC];
        const struct latctl_pose_xy_t m = {.x = xs[i], .y = -xs[i] / 2, .counter = 3};
        assert_int_equal(latctl_pose_xy_pack(f, &m, sizeof f), CAN_FRAME_DLC);
        seal(LATCTL_POSE_XY_FRAME_ID, f);
        can_input_frame_t out;
        assert_int_equal(can_frame_decode_input(LATCTL_POSE_XY_FRAME_ID, f, sizeof f, &out),
                         CAN_FRAME_OK);
        assert_int_equal(out.u.pose_xy.x_mm, xs[i]);
        assert_int_equal(out.u.pose_xy.y_mm, -xs[i] / 2);
    }
}

static void unknown_ids_are_refused(void **state)
{
    (void)state;
    uint8_t f[CAN_FRAME_DLC];
    speed_frame(0, 0, 0, f);
    can_input_frame_t out;
    const uint32_t ids[] = {0x0FFu, 0x106u, LATCTL_STEERING_CMD_FRAME_ID,
                            LATCTL_VEHICLE_SPEED_FRAME_ID | 0x80000000u /* CAN_EFF_FLAG */};
    for (size_t i = 0; i < sizeof ids / sizeof ids[0]; ++i) {
        assert_int_equal(can_frame_decode_input(ids[i], f, sizeof f, &out), CAN_FRAME_UNKNOWN_ID);
    }
}

static void wrong_length_is_bad_dlc(void **state)
{
    (void)state;
    uint8_t f[CAN_FRAME_DLC + 1] = {0};
    speed_frame(0, 0, 0, f);
    can_input_frame_t out;
    for (size_t len = 0; len <= CAN_FRAME_DLC + 1; ++len) {
        const can_frame_status_t st = can_frame_decode_input(LATCTL_YAW_RATE_FRAME_ID, f, len, &out);
        assert_int_equal(st, len == CAN_FRAME_DLC ? CAN_FRAME_BAD_CHECKSUM : CAN_FRAME_BAD_DLC);
    }
    assert_int_equal(can_frame_decode_input(LATCTL_YAW_RATE_FRAME_ID, NULL, 0, &out),
                     CAN_FRAME_BAD_DLC);
    /* a length without the bytes is no frame either */
    assert_int_equal(can_frame_decode_input(LATCTL_YAW_RATE_FRAME_ID, NULL, CAN_FRAME_DLC, &out),
                     CAN_FRAME_BAD_DLC);
    assert_int_equal(out.kind, CAN_INPUT_YAW_RATE);
}

static void every_single_bit_flip_is_a_bad_checksum(void **state)
{
    (void)state;
    uint8_t f[CAN_FRAME_DLC];
    speed_frame(1500, 30, 9, f);
    for (unsigned bit = 0; bit < 8u * CAN_FRAME_DLC; ++bit) {
        uint8_t g[CAN_FRAME_DLC];
        memcpy(g, f, sizeof g);
        g[bit / 8u] = (uint8_t)(g[bit / 8u] ^ (1u << (bit % 8u)));
        can_input_frame_t out;
        assert_int_equal(can_frame_decode_input(LATCTL_VEHICLE_SPEED_FRAME_ID, g, sizeof g, &out),
                         CAN_FRAME_BAD_CHECKSUM);
    }
    /* The same payload under another ID has another checksum. */
    can_input_frame_t out;
    assert_int_equal(can_frame_decode_input(LATCTL_YAW_RATE_FRAME_ID, f, sizeof f, &out),
                     CAN_FRAME_BAD_CHECKSUM);
}

static void out_of_range_names_the_signal(void **state)
{
    (void)state;
    can_input_frame_t out;
    uint8_t f[CAN_FRAME_DLC];
    speed_frame(7001, 0, 0, f); /* 70.01 m/s */
    assert_int_equal(can_frame_decode_input(LATCTL_VEHICLE_SPEED_FRAME_ID, f, sizeof f, &out),
                     CAN_FRAME_OUT_OF_RANGE);
    assert_string_equal(out.bad_signal, "VX");
    assert_float_equal(out.u.vehicle_speed.vx_m_s, 70.01, 1e-5);
    speed_frame(-1001, 0, 0, f);
    assert_int_equal(can_frame_decode_input(LATCTL_VEHICLE_SPEED_FRAME_ID, f, sizeof f, &out),
                     CAN_FRAME_OUT_OF_RANGE);
    assert_string_equal(out.bad_signal, "VX");
    speed_frame(7000, -2001, 0, f);
    assert_int_equal(can_frame_decode_input(LATCTL_VEHICLE_SPEED_FRAME_ID, f, sizeof f, &out),
                     CAN_FRAME_OUT_OF_RANGE);
    assert_string_equal(out.bad_signal, "VY");

    const struct latctl_yaw_rate_t y = {.yaw_rate = 25001};
    assert_int_equal(latctl_yaw_rate_pack(f, &y, sizeof f), CAN_FRAME_DLC);
    seal(LATCTL_YAW_RATE_FRAME_ID, f);
    assert_int_equal(can_frame_decode_input(LATCTL_YAW_RATE_FRAME_ID, f, sizeof f, &out),
                     CAN_FRAME_OUT_OF_RANGE);
    assert_string_equal(out.bad_signal, "YAW_RATE");

    const struct latctl_pose_heading_t h = {.heading = -31417};
    assert_int_equal(latctl_pose_heading_pack(f, &h, sizeof f), CAN_FRAME_DLC);
    seal(LATCTL_POSE_HEADING_FRAME_ID, f);
    assert_int_equal(can_frame_decode_input(LATCTL_POSE_HEADING_FRAME_ID, f, sizeof f, &out),
                     CAN_FRAME_OUT_OF_RANGE);
    assert_string_equal(out.bad_signal, "HEADING");
}

/* STEERING_STATUS: in range it decodes to SI by the DBC's scales (1e-4 rad, 0.01 N.m); one raw
 * step beyond each signal's DBC range is refused naming that signal, the first bad one first */
static void steering_status_decodes_and_names_its_out_of_range_signal(void **state)
{
    (void)state;
    static const struct {
        int16_t angle;
        int16_t torque;
        uint8_t eps_state;
        const char *bad; /* NULL: in range */
    } cases[] = {
        {8000, -5000, 4, NULL},
        {8001, 0, 0, "ROAD_WHEEL_ANGLE"},
        {-8001, 0, 0, "ROAD_WHEEL_ANGLE"},
        {0, 5001, 0, "DRIVER_TORQUE"},
        {0, -5001, 0, "DRIVER_TORQUE"},
        {0, 0, 5, "EPS_STATE"},
        {8001, 5001, 7, "ROAD_WHEEL_ANGLE"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const struct latctl_steering_status_t m = {.road_wheel_angle = cases[i].angle,
                                                   .driver_torque = cases[i].torque,
                                                   .eps_state = cases[i].eps_state};
        uint8_t f[CAN_FRAME_DLC];
        assert_int_equal(latctl_steering_status_pack(f, &m, sizeof f), CAN_FRAME_DLC);
        seal(LATCTL_STEERING_STATUS_FRAME_ID, f);
        can_input_frame_t out;
        const can_frame_status_t st =
            can_frame_decode_input(LATCTL_STEERING_STATUS_FRAME_ID, f, sizeof f, &out);
        if (cases[i].bad == NULL) {
            assert_int_equal(st, CAN_FRAME_OK);
            assert_near(out.u.steering_status.road_wheel_angle_rad, cases[i].angle * 1e-4, 1e-7);
            assert_near(out.u.steering_status.driver_torque_nm, cases[i].torque * 0.01, 1e-5);
            assert_int_equal(out.u.steering_status.eps_state, cases[i].eps_state);
        } else {
            assert_int_equal(st, CAN_FRAME_OUT_OF_RANGE);
            assert_string_equal(out.bad_signal, cases[i].bad);
        }
    }
}

static void ids_and_names_of_inputs(void **state)
{
    (void)state;
    /* BO_ 256..261 of dbc/latctl.dbc, in can_input_kind_t order */
    static const struct {
        can_input_kind_t kind;
        uint32_t id;
        const char *name;
    } inputs[] = {
        {CAN_INPUT_VEHICLE_SPEED, 0x100, "VEHICLE_SPEED"},
        {CAN_INPUT_YAW_RATE, 0x101, "YAW_RATE"},
        {CAN_INPUT_POSE_XY, 0x102, "POSE_XY"},
        {CAN_INPUT_POSE_HEADING, 0x103, "POSE_HEADING"},
        {CAN_INPUT_STEERING_STATUS, 0x104, "STEERING_STATUS"},
        {CAN_INPUT_ADAS_REQUEST, 0x105, "ADAS_REQUEST"},
        {CAN_INPUT_KINDS, 0, "?"},
        {(can_input_kind_t)1000, 0, "?"},
    };
    for (size_t i = 0; i < sizeof inputs / sizeof inputs[0]; ++i) {
        assert_int_equal(can_input_frame_id(inputs[i].kind), inputs[i].id);
        assert_string_equal(can_input_name(inputs[i].kind), inputs[i].name);
    }
    static const struct {
        can_frame_status_t status;
        const char *name;
    } statuses[] = {
        {CAN_FRAME_OK, "OK"},
        {CAN_FRAME_UNKNOWN_ID, "UNKNOWN_ID"},
        {CAN_FRAME_BAD_DLC, "BAD_DLC"},
        {CAN_FRAME_BAD_CHECKSUM, "BAD_CHECKSUM"},
        {CAN_FRAME_OUT_OF_RANGE, "OUT_OF_RANGE"},
        {(can_frame_status_t)5, "?"}, /* not a status */
    };
    for (size_t i = 0; i < sizeof statuses / sizeof statuses[0]; ++i) {
        assert_string_equal(can_frame_status_name(statuses[i].status), statuses[i].name);
    }
}

static struct latctl_steering_cmd_t unpack_steer(const uint8_t f[CAN_FRAME_DLC])
{
    struct latctl_steering_cmd_t m;
    assert_int_equal(latctl_steering_cmd_unpack(&m, f, CAN_FRAME_DLC), 0);
    assert_true(can_checksum_matches(LATCTL_STEERING_CMD_FRAME_ID, f));
    return m;
}

static void steering_cmd_rounds_to_nearest_and_fills_counter_and_checksum(void **state)
{
    (void)state;
    static const struct {
        float angle;
        int16_t raw;
    } cases[] = {{0.0f, 0}, {0.00006f, 1}, {-0.00006f, -1}, {0.00004f, 0}, {0.12345f, 1235},
                 {0.8f, 8000}, {-0.8f, -8000}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        uint8_t f[CAN_FRAME_DLC];
        const can_steering_cmd_t cmd = {.steer_angle_rad = cases[i].angle, .active = true};
        assert_int_equal(can_frame_encode_steering_cmd(&cmd, 17, f), CAN_FRAME_OK);
        const struct latctl_steering_cmd_t m = unpack_steer(f);
        assert_int_equal(m.steer_angle, cases[i].raw);
        assert_int_equal(m.active, 1);
        assert_int_equal(m.counter, 1); /* 17 & 15 */
    }
}

static void steering_cmd_refuses_out_of_range_and_non_finite(void **state)
{
    (void)state;
    /* one rounding step beyond the range, far beyond (no raw overflow), and no number */
    const float bad[] = {0.80006f, -0.80006f, 0.9f, -0.9f, 4.0f, 1e30f, -1e30f,
                         NAN,      INFINITY,  -INFINITY};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        uint8_t f[CAN_FRAME_DLC] = {0xA5, 0xA5, 0xA5, 0xA5, 0xA5, 0xA5, 0xA5, 0xA5};
        const can_steering_cmd_t cmd = {.steer_angle_rad = bad[i], .active = false};
        assert_int_equal(can_frame_encode_steering_cmd(&cmd, 0, f), CAN_FRAME_OUT_OF_RANGE);
        for (size_t b = 0; b < CAN_FRAME_DLC; ++b) {
            assert_int_equal(f[b], 0xA5); /* untouched */
        }
    }
}

static void steer_angle_resolution_and_raw_values_are_the_dbc_factor(void **state)
{
    (void)state;
    /* SG_ STEER_ANGLE : 0|16@1- (0.0001,0) [-0.8|0.8] */
    assert_near(can_steer_angle_lsb_rad(), 1e-4, 1e-15);
    const int32_t raws[] = {-8000, -1, 0, 1, 1235, 8000};
    for (size_t i = 0; i < sizeof raws / sizeof raws[0]; ++i) {
        assert_near(can_steer_angle_from_raw(raws[i]), raws[i] * 1e-4, 1e-12);
        int32_t back = 12345;
        assert_int_equal(can_steer_angle_to_raw((float)(raws[i] * 1e-4), &back), CAN_FRAME_OK);
        assert_int_equal(back, raws[i]);
    }
    int32_t untouched = 12345;
    assert_int_equal(can_steer_angle_to_raw(0.9f, &untouched), CAN_FRAME_OUT_OF_RANGE);
    assert_int_equal(untouched, 12345);
}

static void steering_cmd_raw_is_sent_exactly_or_refused(void **state)
{
    (void)state;
    const int32_t good[] = {-8000, -7999, -1, 0, 1, 4321, 8000};
    for (size_t i = 0; i < sizeof good / sizeof good[0]; ++i) {
        for (int active = 0; active <= 1; ++active) {
            uint8_t f[CAN_FRAME_DLC];
            assert_int_equal(can_frame_encode_steering_cmd_raw(good[i], active != 0, 0x3A, f),
                             CAN_FRAME_OK);
            const struct latctl_steering_cmd_t m = unpack_steer(f);
            assert_int_equal(m.steer_angle, good[i]);
            assert_int_equal(m.active, active);
            assert_int_equal(m.counter, 0xA); /* 0x3A & 15 */
        }
    }
    /* beyond the DBC range, and beyond what the 16-bit field holds (no wrap into range:
     * 65536 - 8000 would be raw 57536, which as int16 is -8000) */
    const int32_t bad[] = {8001, -8001, INT16_MAX, INT16_MIN, 57536, -57536, 65536,
                           INT32_MAX, INT32_MIN};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        uint8_t f[CAN_FRAME_DLC] = {0xA5, 0xA5, 0xA5, 0xA5, 0xA5, 0xA5, 0xA5, 0xA5};
        assert_int_equal(can_frame_encode_steering_cmd_raw(bad[i], true, 0, f),
                         CAN_FRAME_OUT_OF_RANGE);
        for (size_t b = 0; b < CAN_FRAME_DLC; ++b) {
            assert_int_equal(f[b], 0xA5); /* untouched */
        }
    }
}

static struct latctl_latctl_status_t encode_status(const can_latctl_status_t *st)
{
    uint8_t f[CAN_FRAME_DLC];
    assert_int_equal(can_frame_encode_latctl_status(st, 5, f), CAN_FRAME_OK);
    assert_true(can_checksum_matches(LATCTL_LATCTL_STATUS_FRAME_ID, f));
    struct latctl_latctl_status_t m;
    assert_int_equal(latctl_latctl_status_unpack(&m, f, sizeof f), 0);
    assert_int_equal(m.counter, 5);
    return m;
}

static void status_saturates_errors_and_sends_nan_as_zero(void **state)
{
    (void)state;
    const can_latctl_status_t normal = {.state = CAN_STATE_ACTIVE, .faults = 0x2041,
                                        .lat_error_m = -0.1234f, .heading_error_rad = 0.05f};
    struct latctl_latctl_status_t m = encode_status(&normal);
    assert_int_equal(m.state, 2);
    assert_int_equal(m.faults, 0x2041);
    assert_int_equal(m.lat_error, -123);
    assert_int_equal(m.heading_error, 500);

    const can_latctl_status_t wild = {.state = CAN_STATE_FAULT, .faults = 0xFFFF,
                                      .lat_error_m = 1e9f, .heading_error_rad = -INFINITY};
    m = encode_status(&wild);
    assert_int_equal(m.faults, 0xFFFF);
    assert_int_equal(m.lat_error, 32767);
    assert_int_equal(m.heading_error, -31416);

    const can_latctl_status_t nan = {.state = CAN_STATE_INIT, .lat_error_m = NAN,
                                     .heading_error_rad = NAN};
    m = encode_status(&nan);
    assert_int_equal(m.lat_error, 0);
    assert_int_equal(m.heading_error, 0);
}

static void status_refuses_unknown_state(void **state)
{
    (void)state;
    /* 4 is past the VAL_ table; 0x103 would pass as FAULT (3) if cut to the 8-bit field */
    const unsigned states[] = {4u, 15u, 255u, 0x103u, 0x10000u};
    for (size_t i = 0; i < sizeof states / sizeof states[0]; ++i) {
        uint8_t f[CAN_FRAME_DLC] = {0xA5, 0xA5, 0xA5, 0xA5, 0xA5, 0xA5, 0xA5, 0xA5};
        const can_latctl_status_t st = {.state = (can_latctl_state_t)states[i]};
        assert_int_equal(can_frame_encode_latctl_status(&st, 0, f), CAN_FRAME_OUT_OF_RANGE);
        assert_int_equal(f[0], 0xA5);
    }
}

static struct latctl_latctl_engage_status_t encode_engage(const can_latctl_engage_status_t *st)
{
    uint8_t f[CAN_FRAME_DLC];
    assert_int_equal(can_frame_encode_latctl_engage_status(st, 0x1E, f), CAN_FRAME_OK);
    assert_true(can_checksum_matches(LATCTL_LATCTL_ENGAGE_STATUS_FRAME_ID, f));
    struct latctl_latctl_engage_status_t m;
    assert_int_equal(latctl_latctl_engage_status_unpack(&m, f, sizeof f), 0);
    assert_int_equal(m.counter, 0xE); /* 0x1E & 15 */
    return m;
}

static void engage_status_rounds_and_saturates_to_the_dbc(void **state)
{
    (void)state;
    /* ENGAGE_BLEND (0.01) [0|1], ACTUATOR_RESIDUAL (0.0001) [-3.2767|3.2767],
     * ENVELOPE_CLAMP_COUNT [0|65535]: the expected raw values are the nearest steps, computed
     * here in double, or the range ends */
    const can_latctl_engage_status_t normal = {.reason = CAN_REASON_DRIVER_OVERRIDE,
                                               .envelope_clamp = true,
                                               .envelope_clamp_count = 65534,
                                               .engage_blend = 0.556f,
                                               .actuator_residual_rad = -0.12346f};
    struct latctl_latctl_engage_status_t m = encode_engage(&normal);
    assert_int_equal(m.inactive_reason, 8);
    assert_int_equal(m.envelope_clamp, 1);
    assert_int_equal(m.envelope_clamp_count, 65534);
    assert_int_equal(m.engage_blend, lround((double)0.556f / 0.01));
    assert_int_equal(m.actuator_residual, lround((double)-0.12346f / 1e-4));

    static const struct {
        uint32_t count;
        float blend, residual;
        unsigned count_raw, blend_raw;
        int residual_raw;
    } edges[] = {
        {65535u, 1.0f, 3.2767f, 65535u, 100u, 32767},
        {65536u, 1.7f, 5.0f, 65535u, 100u, 32767},
        {UINT32_MAX, -0.5f, -INFINITY, 65535u, 0u, -32767},
        {0u, NAN, NAN, 0u, 0u, 0},
        {1u, 0.004f, -3.2767f, 1u, 0u, -32767},
    };
    for (size_t i = 0; i < sizeof edges / sizeof edges[0]; ++i) {
        const can_latctl_engage_status_t st = {.reason = CAN_REASON_NONE,
                                               .envelope_clamp_count = edges[i].count,
                                               .engage_blend = edges[i].blend,
                                               .actuator_residual_rad = edges[i].residual};
        m = encode_engage(&st);
        assert_int_equal(m.inactive_reason, 0);
        assert_int_equal(m.envelope_clamp, 0);
        assert_int_equal(m.envelope_clamp_count, edges[i].count_raw);
        assert_int_equal(m.engage_blend, edges[i].blend_raw);
        assert_int_equal(m.actuator_residual, edges[i].residual_raw);
    }
}

static void engage_status_refuses_unknown_reason(void **state)
{
    (void)state;
    /* 13 is past the VAL_ table; 0x105 would pass as FAULT (5) if cut to 8 bits */
    const unsigned reasons[] = {13u, 31u, 255u, 0x105u};
    for (size_t i = 0; i < sizeof reasons / sizeof reasons[0]; ++i) {
        uint8_t f[CAN_FRAME_DLC] = {0xA5, 0xA5, 0xA5, 0xA5, 0xA5, 0xA5, 0xA5, 0xA5};
        const can_latctl_engage_status_t st = {.reason = (can_inactive_reason_t)reasons[i]};
        assert_int_equal(can_frame_encode_latctl_engage_status(&st, 0, f), CAN_FRAME_OUT_OF_RANGE);
        assert_int_equal(f[0], 0xA5);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(decodes_speed_in_si),
        cmocka_unit_test(decodes_pose_to_exact_millimetres),
        cmocka_unit_test(unknown_ids_are_refused),
        cmocka_unit_test(wrong_length_is_bad_dlc),
        cmocka_unit_test(every_single_bit_flip_is_a_bad_checksum),
        cmocka_unit_test(out_of_range_names_the_signal),
        cmocka_unit_test(steering_status_decodes_and_names_its_out_of_range_signal),
        cmocka_unit_test(ids_and_names_of_inputs),
        cmocka_unit_test(steering_cmd_rounds_to_nearest_and_fills_counter_and_checksum),
        cmocka_unit_test(steering_cmd_refuses_out_of_range_and_non_finite),
        cmocka_unit_test(status_saturates_errors_and_sends_nan_as_zero),
        cmocka_unit_test(steer_angle_resolution_and_raw_values_are_the_dbc_factor),
        cmocka_unit_test(steering_cmd_raw_is_sent_exactly_or_refused),
        cmocka_unit_test(status_refuses_unknown_state),
        cmocka_unit_test(engage_status_rounds_and_saturates_to_the_dbc),
        cmocka_unit_test(engage_status_refuses_unknown_reason),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
