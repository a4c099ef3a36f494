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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_valid_frames_fill_the_sample_and_heading_closes_it, setup),
        cmocka_unit_test_setup(test_bad_checksum_is_dropped_and_reported_once, setup),
        cmocka_unit_test_setup(test_out_of_range_and_bad_dlc_are_range_errors, setup),
        cmocka_unit_test_setup(test_five_counter_errors_fault_until_clean_again, setup),
        cmocka_unit_test_setup(test_repeated_counter_discards_the_data, setup),
        cmocka_unit_test_setup(test_a_timed_out_stream_restarts_its_counter, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
