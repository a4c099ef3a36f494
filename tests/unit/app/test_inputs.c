/* test_inputs.c — sample assembly and stream ages (firmware/app/inputs.h). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "fault_bits.h"
#include "inputs.h"

#define T 10000000ll /* 10 ms */
#define ALL_TIMEOUTS                                                                           \
    (FAULT_SPEED_TIMEOUT | FAULT_YAW_RATE_TIMEOUT | FAULT_POSE_TIMEOUT | FAULT_INTEGRATION_TIMEOUT)

static void feed_all(app_inputs_t *in, int64_t t, uint8_t c)
{
    app_inputs_on_speed(in, 12.5f, -0.25f, t);
    app_inputs_on_yaw_rate(in, 0.125f, t);
    app_inputs_on_pose_xy(in, 1000, -2000, c);
    assert_true(app_inputs_on_pose_heading(in, 0.5f, c, t));
    const can_steering_status_t st = {0.125f, -2.5f, CAN_EPS_READY};
    app_inputs_on_steering_status(in, &st, t);
    app_inputs_on_adas_request(in, true, t);
}

static void test_never_seen_streams_are_timed_out(void **state)
{
    (void)state;
    app_inputs_t in;
    app_inputs_init(&in, 3 * T);
    assert_int_equal(app_inputs_timeout_faults(&in, 0), ALL_TIMEOUTS);
    app_inputs_on_speed(&in, 1.0f, 0.0f, 0);
    assert_int_equal(app_inputs_timeout_faults(&in, 0),
                     FAULT_YAW_RATE_TIMEOUT | FAULT_POSE_TIMEOUT | FAULT_INTEGRATION_TIMEOUT);
    /* both integration streams must be there */
    app_inputs_on_adas_request(&in, false, 0);
    assert_int_equal(app_inputs_timeout_faults(&in, 0) & FAULT_INTEGRATION_TIMEOUT,
                     FAULT_INTEGRATION_TIMEOUT);
}

static void test_values_land_in_the_sample(void **state)
{
    (void)state;
    app_inputs_t in;
    app_inputs_init(&in, 3 * T);
    feed_all(&in, 0, 3);
    const lat_state_t *s = app_inputs_sample(&in);
    assert_int_equal(s->x_mm, 1000);
    assert_int_equal(s->y_mm, -2000);
    assert_float_equal(s->phi_rad, 0.5f, 0.0f);
    assert_float_equal(s->vx_m_s, 12.5f, 0.0f);
    assert_float_equal(s->vy_m_s, -0.25f, 0.0f);
    assert_float_equal(s->yaw_rate_rad_s, 0.125f, 0.0f);
    assert_float_equal(in.steering.road_wheel_angle_rad, 0.125f, 0.0f);
    assert_float_equal(in.steering.driver_torque_nm, -2.5f, 0.0f);
    assert_int_equal(in.steering.eps_state, CAN_EPS_READY);
    assert_true(in.engage);
    assert_int_equal(app_inputs_timeout_faults(&in, 0), 0);
}

static void test_timeout_is_strictly_more_than_three_cycles(void **state)
{
    (void)state;
    app_inputs_t in;
    app_inputs_init(&in, 3 * T);
    feed_all(&in, 100 * T, 0);
    assert_int_equal(app_inputs_timeout_faults(&in, 103 * T), 0);
    assert_int_equal(app_inputs_timeout_faults(&in, 103 * T + 1), ALL_TIMEOUTS);
    /* each stream ages on its own */
    app_inputs_on_yaw_rate(&in, 0.0f, 103 * T);
    assert_int_equal(app_inputs_timeout_faults(&in, 104 * T),
                     FAULT_SPEED_TIMEOUT | FAULT_POSE_TIMEOUT | FAULT_INTEGRATION_TIMEOUT);
}

static void test_pose_halves_pair_only_on_equal_counters(void **state)
{
    (void)state;
    app_inputs_t in;
    app_inputs_init(&in, 3 * T);
    feed_all(&in, 0, 5);
    /* a heading whose XY carries another counter: dropped, the pose keeps its old value and age */
    app_inputs_on_pose_xy(&in, 7000, 8000, 6);
    assert_false(app_inputs_on_pose_heading(&in, -1.0f, 7, T));
    assert_int_equal(app_inputs_sample(&in)->x_mm, 1000);
    assert_float_equal(app_inputs_sample(&in)->phi_rad, 0.5f, 0.0f);
    assert_int_equal(in.unpaired_halves, 2);
    assert_int_equal(app_inputs_timeout_faults(&in, 3 * T + 1) & FAULT_POSE_TIMEOUT,
                     FAULT_POSE_TIMEOUT);
    /* a heading with no XY before it */
    assert_false(app_inputs_on_pose_heading(&in, -1.0f, 8, 2 * T));
    assert_int_equal(in.unpaired_halves, 3);
    /* two XY halves in a row: the second one pairs */
    app_inputs_on_pose_xy(&in, 1, 2, 9);
    app_inputs_on_pose_xy(&in, 3, 4, 10);
    assert_true(app_inputs_on_pose_heading(&in, 0.25f, 10, 3 * T));
    assert_int_equal(in.unpaired_halves, 4);
    assert_int_equal(app_inputs_sample(&in)->x_mm, 3);
    assert_int_equal(app_inputs_sample(&in)->y_mm, 4);
    assert_int_equal(app_inputs_timeout_faults(&in, 3 * T) & FAULT_POSE_TIMEOUT, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_never_seen_streams_are_timed_out),
        cmocka_unit_test(test_values_land_in_the_sample),
        cmocka_unit_test(test_timeout_is_strictly_more_than_three_cycles),
        cmocka_unit_test(test_pose_halves_pair_only_on_equal_counters),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
