/* test_output.c — δ = −K·e + δ_f, the angle clamp and the rate limit, and their flags. */
#include "core_test.h"

#include "lat_output.h"

static void command_is_minus_k_e_plus_ff(void **state)
{
    (void)state;
    const float k[LAT_N_STATES] = { 0.3f, 0.05f, 1.2f, 0.1f };
    const float e[LAT_N_STATES] = { 0.5f, -0.2f, 0.1f, 0.4f };
    /* −(0.15 − 0.01 + 0.12 + 0.04) + 0.02 */
    assert_near(lat_output_command(k, e, 0.02f), -0.28, 1e-7);
}

static void within_limits_passes_unflagged(void **state)
{
    (void)state;
    uint32_t flags = LAT_FLAG_FULL_SEARCH;
    assert_near(lat_output_limit(0.1f, 0.095f, 0.5f, 0.8f, 0.01f, &flags), 0.1f, 0.0);
    assert_int_equal(flags, LAT_FLAG_FULL_SEARCH); /* other bits kept, none added */
}

static void angle_clamp_acts_and_flags(void **state)
{
    (void)state;
    uint32_t flags = 0;
    assert_near(lat_output_limit(0.9f, 0.5f, 0.5f, 0.8f, 0.01f, &flags), 0.5, 0.0);
    assert_int_equal(flags, LAT_FLAG_ANGLE_LIMIT);
    flags = 0;
    assert_near(lat_output_limit(-2.0f, -0.495f, 0.5f, 0.8f, 0.01f, &flags), -0.5, 0.0);
    assert_int_equal(flags, LAT_FLAG_ANGLE_LIMIT);
}

static void rate_limit_acts_and_flags(void **state)
{
    (void)state;
    uint32_t flags = 0;
    /* 0.8 rad/s · 0.02 s = 0.016 rad per cycle */
    assert_near(lat_output_limit(0.3f, 0.1f, 0.5f, 0.8f, 0.02f, &flags), 0.116, 1e-7);
    assert_int_equal(flags, LAT_FLAG_RATE_LIMIT);
    flags = 0;
    assert_near(lat_output_limit(-0.3f, 0.1f, 0.5f, 0.8f, 0.02f, &flags), 0.084, 1e-7);
    assert_int_equal(flags, LAT_FLAG_RATE_LIMIT);
    /* both: clamp first (to 0.5), then the rate limit from 0 */
    flags = 0;
    assert_near(lat_output_limit(3.0f, 0.0f, 0.5f, 0.8f, 0.02f, &flags), 0.016, 1e-7);
    assert_int_equal(flags, LAT_FLAG_ANGLE_LIMIT | LAT_FLAG_RATE_LIMIT);
}

/* The increment law's limits: the rate on Δu first, then the angle on c0 + Δu. */
static void increment_limits_rate_then_angle(void **state)
{
    (void)state;
    uint32_t flags = LAT_FLAG_FULL_SEARCH;
    /* 0.8 rad/s · 0.02 s = 0.016 rad per cycle */
    assert_near(lat_output_limit_increment(0.01f, 0.2f, 0.5f, 0.8f, 0.02f, &flags),
                (double)(0.2f + 0.01f), 0.0);
    assert_int_equal(flags, LAT_FLAG_FULL_SEARCH);
    flags = 0;
    assert_near(lat_output_limit_increment(0.1f, 0.2f, 0.5f, 0.8f, 0.02f, &flags), 0.216, 1e-7);
    assert_int_equal(flags, LAT_FLAG_RATE_LIMIT);
    flags = 0;
    assert_near(lat_output_limit_increment(-0.1f, 0.2f, 0.5f, 0.8f, 0.02f, &flags), 0.184, 1e-7);
    assert_int_equal(flags, LAT_FLAG_RATE_LIMIT);
    /* within the rate, beyond the angle: clamped to ±max */
    flags = 0;
    assert_near(lat_output_limit_increment(0.01f, 0.495f, 0.5f, 0.8f, 0.02f, &flags), 0.5, 0.0);
    assert_int_equal(flags, LAT_FLAG_ANGLE_LIMIT);
    flags = 0;
    assert_near(lat_output_limit_increment(-0.01f, -0.495f, 0.5f, 0.8f, 0.02f, &flags), -0.5, 0.0);
    assert_int_equal(flags, LAT_FLAG_ANGLE_LIMIT);
    /* both */
    flags = 0;
    assert_near(lat_output_limit_increment(1.0f, 0.49f, 0.5f, 0.8f, 0.02f, &flags), 0.5, 0.0);
    assert_int_equal(flags, LAT_FLAG_ANGLE_LIMIT | LAT_FLAG_RATE_LIMIT);
    /* exactly on the limits: not flagged */
    flags = 0;
    assert_near(lat_output_limit_increment(0.25f, 0.25f, 0.5f, 25.0f, 0.01f, &flags), 0.5, 0.0);
    assert_int_equal(flags, 0);
}

int run_output_tests(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(command_is_minus_k_e_plus_ff),
        cmocka_unit_test(within_limits_passes_unflagged),
        cmocka_unit_test(angle_clamp_acts_and_flags),
        cmocka_unit_test(rate_limit_acts_and_flags),
        cmocka_unit_test(increment_limits_rate_then_angle),
    };
    return cmocka_run_group_tests_name("output", tests, NULL, NULL);
}
