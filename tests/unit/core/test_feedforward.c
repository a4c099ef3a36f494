/* test_feedforward.c — δ_f against values worked out by hand from the formula. */
#include "core_test.h"

#include "lat_feedforward.h"

static void sedan_values(void **state)
{
    (void)state;
    const lat_vehicle_t v = test_sedan();
    const float k_a[LAT_N_STATES] = { 0.3f, 0.05f, 0.6f, 0.01f }; /* only k3 = K(3) enters */
    assert_near(lat_feedforward_rad(&v, 20.0f, 0.01f, k_a), 0.04400263980006248, 2e-7);
    const float k_b[LAT_N_STATES] = { 9.0f, 9.0f, 1.3f, 9.0f };
    assert_near(lat_feedforward_rad(&v, 5.0f, -0.02f, k_b), -0.013781130896594813, 2e-7);
    /* reverse speed: only vx² enters */
    assert_near(lat_feedforward_rad(&v, -5.0f, -0.02f, k_b), -0.013781130896594813, 2e-7);
}

static void kinematic_limit_and_straight_road(void **state)
{
    (void)state;
    const lat_vehicle_t v = test_sedan();
    const float k0[LAT_N_STATES] = { 1.0f, 1.0f, 0.0f, 1.0f };
    /* k3 = 0 and vx → 0: the Ackermann angle κ·(a + b) */
    assert_near(lat_feedforward_rad(&v, 0.01f, 0.05f, k0), 0.05 * 2.91, 1e-6);
    assert_near(lat_feedforward_rad(&v, 30.0f, 0.0f, k0), 0.0, 0.0);
}

int run_feedforward_tests(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sedan_values),
        cmocka_unit_test(kinematic_limit_and_straight_road),
    };
    return cmocka_run_group_tests_name("feedforward", tests, NULL, NULL);
}
