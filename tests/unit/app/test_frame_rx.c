/* test_frame_rx.c — input frames in: checks, counter policy, what closes a sample
 * (firmware/app/frame_rx.h). Frames are packed by the DBC-generated codec. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "app_test_frames.h"
#include "fault_bits.h"
#include "frame_rx.h"

#define T 10000000ll

typedef struct {
    app_frame_rx_t rx;
    app_inputs_t in;
} fixture_t;

static int setup(void **state)
{
    static fixture_t f;
    app_frame_rx_init(&f.rx);
    app_inputs_init(&f.in, 3 * T);
    *state = &f;
    return 0;
}

static bool feed(fixture_t *f, test_frame_t fr, int64_t t)
{
    return app_frame_rx_handle(&f->rx, &f->in, fr.id, fr.data, fr.len, t);
}

static void test_valid_frames_fill_the_sample_and_heading_closes_it(void **state)
{
    fixture_t *f = *state;
    assert_false(feed(f, test_vehicle_speed(22.22, -1.5, 0, false), 0));
    assert_false(feed(f, test_yaw_rate(-0.1234, 0, false), 0));
    assert_false(feed(f, test_pose_xy(-12345.678, 23456.789, 0, false), 0));
    assert_true(feed(f, test_pose_heading(3.1, 0, false), 0));
    const lat_state_t *s = app_inputs_sample(&f->in);
    assert_float_equal(s->vx_m_s, 22.22, 1e-5);
    assert_float_equal(s->vy_m_s, -1.5, 1e-6);
    assert_float_equal(s->yaw_rate_rad_s, -0.1234, 1e-6);
    assert_int_equal(s->x_mm, -12345678);
    assert_int_equal(s->y_mm, 23456789);
    assert_float_equal(s->phi_rad, 3.1, 1e-6);
    assert_int_equal(app_frame_rx_take_faults(&f->rx, 0), 0);
    assert_int_equal(f->rx.frames_ok, 4);
}

static void test_bad_checksum_is_dropped_and_reported_once(void **state)
{
    fixture_t *f = *state;
    (void)feed(f, test_vehicle_speed(5.0, 0.0, 0, false), 0);
    (void)feed(f, test_vehicle_speed(9.0, 0.0, 1, true), T);
    assert_float_equal(app_inputs_sample(&f->in)->vx_m_s, 5.0, 1e-6);
    assert_int_equal(app_frame_rx_take_faults(&f->rx, 0), FAULT_CHECKSUM_ERROR);
    assert_int_equal(app_frame_rx_take_faults(&f->rx, 0), 0); /* taken: gone */
    assert_string_equal(f->rx.last_problem, "VEHICLE_SPEED: bad CHECKSUM");
    /* a corrupt POSE_HEADING still closes the sample (frame trigger runs the cycle) */
    assert_true(feed(f, test_pose_heading(0.0, 0, true), T));
    assert_int_equal(app_frame_rx_take_faults(&f->rx, 0), FAULT_CHECKSUM_ERROR);
}

static void test_out_of_range_and_bad_dlc_are_range_errors(void **state)
{
    fixture_t *f = *state;
    (void)feed(f, test_vehicle_speed(70.5, 0.0, 0, false), 0); /* DBC range -10..70 */
    assert_int_equal(f->in.seen[INPUT_STREAM_SPEED], false);
    assert_int_equal(app_frame_rx_take_faults(&f->rx, 0), FAULT_RANGE_ERROR);
    assert_string_equal(f->rx.last_problem, "VEHICLE_SPEED: out of range: VX");
    test_frame_t shorty = test_yaw_rate(0.1, 0, false);
    shorty.len = 7;
    (void)feed(f, shorty, 0);
    assert_int_equal(app_frame_rx_take_faults(&f->rx, 0), FAULT_RANGE_ERROR);
    assert_false(f->in.seen[INPUT_STREAM_YAW_RATE]);
}

static void test_five_counter_errors_fault_until_clean_again(void **state)
{
    fixture_t *f = *state;
    uint8_t c = 0;
    (void)feed(f, test_yaw_rate(0.0, c, false), 0);
    for (int i = 1; i <= 5; i++) {
        c = (uint8_t)((c + 2) % 16); /* a skip each time: data used, an error counted */
        (void)feed(f, test_yaw_rate(0.01 * i, c, false), i * T);
        const uint16_t bits = app_frame_rx_take_faults(&f->rx, 0);
        assert_int_equal(bits, i < 5 ? 0 : FAULT_COUNTER_ERROR);
        assert_float_equal(app_inputs_sample(&f->in)->yaw_rate_rad_s, 0.01f * (float)i, 1e-6f);
    }
    for (int i = 1; i <= 5; i++) {
        c = (uint8_t)((c + 1) % 16);
        (void)feed(f, test_yaw_rate(0.0, c, false), (5 + i) * T);
        assert_int_equal(app_frame_rx_take_faults(&f->rx, 0), i < 5 ? FAULT_COUNTER_ERROR : 0);
    }
}

static void test_repeated_counter_discards_the_data(void **state)
{
    fixture_t *f = *state;
    (void)feed(f, test_vehicle_speed(5.0, 0.0, 7, false), 0);
    (void)feed(f, test_vehicle_speed(6.0, 0.0, 7, false), T);
    assert_float_equal(app_inputs_sample(&f->in)->vx_m_s, 5.0, 1e-6);
    assert_int_equal(f->in.last_ns[INPUT_STREAM_SPEED], 0);
    assert_string_equal(f->rx.last_problem, "VEHICLE_SPEED: COUNTER REPEAT");
}

static void test_a_timed_out_stream_restarts_its_counter(void **state)
{
    fixture_t *f = *state;
    (void)feed(f, test_vehicle_speed(5.0, 0.0, 0, false), 0);
    (void)app_frame_rx_take_faults(&f->rx, FAULT_SPEED_TIMEOUT); /* the cycle saw a timeout */
    for (int i = 0; i < 5; i++) {
        /* a sender coming back with any counter: FIRST, then in sequence: no error */
        (void)feed(f, test_vehicle_speed(5.0, 0.0, (uint8_t)(9 + i), false), (10 + i) * T);
        assert_int_equal(app_frame_rx_take_faults(&f->rx, 0), 0);
    }
    assert_int_equal(f->rx.counter[CAN_INPUT_VEHICLE_SPEED].errors_total, 0);
}

static void test_a_frame_of_another_id_is_ignored(void **state)
{
    fixture_t *f = *state;
    static const uint32_t ids[] = {LATCTL_STEERING_CMD_FRAME_ID, 0x0u, 0x7FFu};
    for (size_t i = 0; i < 3; i++) {
        test_frame_t other = test_pose_heading(0.5, 0, false);
        other.id = ids[i]; /* an output of ours, or no ID of the DBC: nothing to judge */
        assert_false(feed(f, other, 0));
    }
    assert_int_equal(app_frame_rx_take_faults(&f->rx, 0), 0);
    assert_int_equal(f->rx.frames_ok, 0);
    assert_int_equal(f->rx.frames_rejected, 0);
    assert_string_equal(f->rx.last_problem, "");
    assert_int_equal(f->in.unpaired_halves, 0);
}

/** A valid frame of input `kind` with COUNTER c. */
static test_frame_t frame_of(can_input_kind_t kind, uint8_t c)
{
    switch (kind) {
    case CAN_INPUT_VEHICLE_SPEED:
        return test_vehicle_speed(5.0, 0.0, c, false);
    case CAN_INPUT_YAW_RATE:
        return test_yaw_rate(0.0, c, false);
    case CAN_INPUT_POSE_XY:
        return test_pose_xy(1.0, 2.0, c, false);
    case CAN_INPUT_POSE_HEADING:
        return test_pose_heading(0.0, c, false);
    case CAN_INPUT_STEERING_STATUS:
        return test_steering_status(0.0, 0.0, 2u, c, false);
    case CAN_INPUT_ADAS_REQUEST:
    case CAN_INPUT_KINDS:
        break;
    }
    return test_adas_request(true, c, false);
}

static void test_only_a_stream_s_own_timeout_restarts_its_counter(void **state)
{
    fixture_t *f = *state;
    /* the timeout bit of each input's stream (both pose halves are the pose, both integration
     * inputs the INTEGRATION_TIMEOUT) */
    static const uint16_t own[CAN_INPUT_KINDS] = {
        FAULT_SPEED_TIMEOUT, FAULT_YAW_RATE_TIMEOUT, FAULT_POSE_TIMEOUT, FAULT_POSE_TIMEOUT,
        FAULT_INTEGRATION_TIMEOUT, FAULT_INTEGRATION_TIMEOUT};
    static const uint16_t all = FAULT_SPEED_TIMEOUT | FAULT_YAW_RATE_TIMEOUT |
                                FAULT_POSE_TIMEOUT | FAULT_INTEGRATION_TIMEOUT;
    for (unsigned k = 0; k < CAN_INPUT_KINDS; k++) {
        const can_input_kind_t kind = (can_input_kind_t)k;
        app_frame_rx_init(&f->rx);
        (void)feed(f, frame_of(kind, 0), 0);
        /* every other stream timed out: this one's counter still expects 1, so 9 is a skip */
        (void)app_frame_rx_take_faults(&f->rx, (uint16_t)(all & ~own[k]));
        (void)feed(f, frame_of(kind, 9), T);
        assert_int_equal(f->rx.counter[k].errors_total, 1);
        /* its own timeout: the frame ending the gap starts the counter again */
        (void)app_frame_rx_take_faults(&f->rx, own[k]);
        (void)feed(f, frame_of(kind, 3), 2 * T);
        assert_int_equal(f->rx.counter[k].errors_total, 1);
    }
}

static void test_a_faulted_counter_stays_faulted_across_a_timeout(void **state)
{
    fixture_t *f = *state;
    uint8_t c = 0;
    (void)feed(f, test_yaw_rate(0.0, c, false), 0);
    for (int i = 1; i <= 5; i++) {
        c = (uint8_t)((c + 2) % 16);
        (void)feed(f, test_yaw_rate(0.0, c, false), i * T);
    }
    assert_int_equal(app_frame_rx_take_faults(&f->rx, 0), FAULT_COUNTER_ERROR);
    /* the stream goes quiet and times out: still COUNTER_ERROR, the score is not forgotten */
    assert_int_equal(app_frame_rx_take_faults(&f->rx, FAULT_YAW_RATE_TIMEOUT), FAULT_COUNTER_ERROR);
    /* it comes back with any counter (FIRST), then five in sequence clear it */
    c = 11;
    for (int i = 0; i < 6; i++) {
        (void)feed(f, test_yaw_rate(0.0, c, false), (20 + i) * T);
        c = (uint8_t)((c + 1) % 16);
        assert_int_equal(app_frame_rx_take_faults(&f->rx, 0), i < 5 ? FAULT_COUNTER_ERROR : 0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_valid_frames_fill_the_sample_and_heading_closes_it, setup),
        cmocka_unit_test_setup(test_bad_checksum_is_dropped_and_reported_once, setup),
        cmocka_unit_test_setup(test_out_of_range_and_bad_dlc_are_range_errors, setup),
        cmocka_unit_test_setup(test_five_counter_errors_fault_until_clean_again, setup),
        cmocka_unit_test_setup(test_repeated_counter_discards_the_data, setup),
        cmocka_unit_test_setup(test_a_timed_out_stream_restarts_its_counter, setup),
        cmocka_unit_test_setup(test_a_frame_of_another_id_is_ignored, setup),
        cmocka_unit_test_setup(test_only_a_stream_s_own_timeout_restarts_its_counter, setup),
        cmocka_unit_test_setup(test_a_faulted_counter_stays_faulted_across_a_timeout, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
