/* test_angle.c — wrapping to (−π, π]. */
#include "core_test.h"

#include "lat_angle.h"

static void inside_is_unchanged(void **state)
{
    (void)state;
    const float inside[] = { 0.0f, 1.0f, -1.0f, 3.14159f, -3.14159f, LAT_PI_F };
    for (unsigned i = 0; i < sizeof inside / sizeof inside[0]; i++) {
        assert_near(lat_angle_wrap(inside[i]), inside[i], 0.0);
    }
}

static void boundaries_and_known_values(void **state)
{
    (void)state;
    /* −π_f (just below −π) is outside the range: it moves by the exact 2π, to just below π */
    assert_near(lat_angle_wrap(-LAT_PI_F), -(double)LAT_PI_F + 2.0 * M_PI, 2.5e-7);
    assert_true(lat_angle_wrap(-LAT_PI_F) <= LAT_PI_F);
    assert_near(lat_angle_wrap(3.1f + 3.1f), 6.2 - 2.0 * M_PI, 1e-6);
    assert_near(lat_angle_wrap(-6.2f), 2.0 * M_PI - 6.2, 1e-6);
    assert_near(lat_angle_wrap(7.0f * (float)M_PI / 2.0f), -M_PI / 2.0, 2e-6);
    assert_near(lat_angle_wrap(100.0f), 100.0 - 32.0 * M_PI, 1e-5);
    assert_true(isnan(lat_angle_wrap(NAN)));
    assert_true(isnan(lat_angle_wrap(INFINITY)));
}

/* Oracle: the wrapped value is in range and differs from the input by a whole number of turns
 * (checked in double). */
static void random_angles_land_in_range(void **state)
{
    (void)state;
    test_rng_t rng = { 7 };
    for (int n = 0; n < 100000; n++) {
        const float a = (float)test_rng_uniform(&rng, -1000.0, 1000.0);
        const float w = lat_angle_wrap(a);
        assert_true(w > -LAT_PI_F && w <= LAT_PI_F);
        /* a whole number of exact turns removed, to within float rounding of the result */
        const double removed = (double)a - (double)w;
        assert_near(removed, 2.0 * M_PI * round(removed / (2.0 * M_PI)), 1e-6);
    }
}

/* Near the odd multiples of π the reduction lands on the range's edge and its final
 * correction decides the side (0x1.2d97c8p+3f, just above 3π, reduces to ≤ −π_f first;
 * −25135.8828125f to > π_f): every float within 40 ulps of (2k+1)π is in range and a whole
 * number of turns away (in double). |k| ≤ 4090 keeps the angles below 4096 turns, where the
 * reduction is exact to float rounding. */
static void odd_multiples_of_pi_land_in_range(void **state)
{
    (void)state;
    for (int k = -4090; k <= 4090; k++) {
        float a = (float)((2.0 * k + 1.0) * M_PI);
        for (int s = 0; s < 40; s++) {
            a = nextafterf(a, -INFINITY);
        }
        for (int s = 0; s < 80; s++, a = nextafterf(a, INFINITY)) {
            const float w = lat_angle_wrap(a);
            if (!(w > -LAT_PI_F && w <= LAT_PI_F)) {
                fail_msg("wrap(%.9g) = %.9g", (double)a, (double)w);
            }
            const double removed = (double)a - (double)w;
            assert_near(removed, 2.0 * M_PI * round(removed / (2.0 * M_PI)), 1e-6);
        }
    }
    assert_near(lat_angle_wrap(0x1.2d97c8p+3f), 0x1.2d97c8p+3 - 2.0 * M_PI, 1e-6);
    assert_near(lat_angle_wrap(-25135.8828125f), -25135.8828125 + 8000.0 * M_PI, 1e-6);
}

int run_angle_tests(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(inside_is_unchanged),
        cmocka_unit_test(boundaries_and_known_values),
        cmocka_unit_test(random_angles_land_in_range),
        cmocka_unit_test(odd_multiples_of_pi_land_in_range),
    };
    return cmocka_run_group_tests_name("angle", tests, NULL, NULL);
}
