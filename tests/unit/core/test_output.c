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

/* A command exactly on a limit is not limited (the limits are strict: > max, < −max); the
 * values are exact in float so equality is reached. */
static void exactly_on_a_limit_is_not_flagged(void **state)
{
    (void)state;
    uint32_t flags = 0;
    assert_near(lat_output_limit(0.5f, 0.375f, 0.5f, 0.25f, 0.5f, &flags), 0.5, 0.0);
    assert_near(lat_output_limit(-0.5f, -0.375f, 0.5f, 0.25f, 0.5f, &flags), -0.5, 0.0);
    /* one rate step of 0.125 from 0.25, both ways */
    assert_near(lat_output_limit(0.375f, 0.25f, 1.0f, 0.25f, 0.5f, &flags), 0.375, 0.0);
    assert_near(lat_output_limit(0.125f, 0.25f, 1.0f, 0.25f, 0.5f, &flags), 0.125, 0.0);
    assert_near(lat_output_limit_increment(-0.125f, 0.25f, 1.0f, 0.25f, 0.5f, &flags), 0.125, 0.0);
    assert_near(lat_output_limit_increment(-0.25f, -0.25f, 0.5f, 1.0f, 0.5f, &flags), -0.5, 0.0);
    assert_int_equal(flags, 0);
}

/* Δu = −(k_d·clamp(e_d)·α + k_ḋ·ė_d·α + k_φ·(e_φ − e_φss)·α + k_φ̇·φ̇_e·α + k_δ·(δ̂ − δ_ss)
 *        + Σ_{i<n_delay} k_{5+i}·(c_i − δ_ss)), in double; gains beyond 5 + n_delay are set
 * and must not enter. */
static void increment_uses_exactly_its_gains(void **state)
{
    (void)state;
    float k[LAT_MAX_GAINS];
    for (unsigned i = 0; i < LAT_MAX_GAINS; i++) {
        k[i] = 0.1f * (float)(i + 1);
    }
    float hist[LAT_MAX_DELAY_STATES];
    for (unsigned i = 0; i < LAT_MAX_DELAY_STATES; i++) {
        hist[i] = 0.02f * (float)i - 0.1f;
    }
    const float e[LAT_N_STATES] = { 0.8f, -0.3f, 0.05f, 0.02f };
    const lat_output_augmented_t in = {
        .e = e, .e_phi_ss_rad = 0.01f, .e_d_max_m = 0.5f,
        .blend = 0.75f, .delta_hat_rad = 0.04f, .delta_ss_rad = 0.03f, .hist_rad = hist,
        .n_delay = 3,
    };
    const double a = 0.75, ss = (double)0.03f;
    double fb = (double)k[0] * 0.5 * a + (double)k[1] * (double)-0.3f * a +
                (double)k[2] * ((double)0.05f - (double)0.01f) * a + (double)k[3] * (double)0.02f * a +
                (double)k[4] * ((double)0.04f - ss);
    for (unsigned i = 0; i < 3; i++) {
        fb += (double)k[5 + i] * ((double)hist[i] - ss);
    }
    assert_near(lat_output_increment(k, &in), -fb, 1e-6);
}

int run_output_tests(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(command_is_minus_k_e_plus_ff),
        cmocka_unit_test(within_limits_passes_unflagged),
        cmocka_unit_test(angle_clamp_acts_and_flags),
        cmocka_unit_test(rate_limit_acts_and_flags),
        cmocka_unit_test(increment_limits_rate_then_angle),
        cmocka_unit_test(exactly_on_a_limit_is_not_flagged),
        cmocka_unit_test(increment_uses_exactly_its_gains),
    };
    return cmocka_run_group_tests_name("output", tests, NULL, NULL);
}
