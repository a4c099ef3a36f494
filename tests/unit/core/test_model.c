/* test_model.c — A and B of the error model against values worked out by hand. */
#include "core_test.h"

#include <string.h>

#include "lat_model.h"

/* Sedan: cf + cr = −220 000, a·cf − b·cr = 96 800, a²·cf + b²·cr = −508 340.225 (N/rad·m^k). */
static void sedan_at_10_m_s(void **state)
{
    (void)state;
    const lat_vehicle_t v = test_sedan();
    lat_model_t mdl;
    assert_true(lat_model_at(&v, 10.0f, &mdl));
    const double a[4][4] = {
        { 0, 1, 0, 0 },
        { 0, -15.580736543909348, 155.80736543909347, 6.855524079320114 },
        { 0, 0, 0, 1 },
        { 0, 6.299212598425198, -62.99212598425198, -33.0798138869005 },
    };
    const double b[4] = { 0, 77.90368271954674, 0, 72.65569076592698 };
    for (unsigned r = 0; r < 4; r++) {
        for (unsigned c = 0; c < 4; c++) {
            assert_near(mdl.a[r][c], a[r][c], 2e-6 * (1.0 + fabs(a[r][c])));
        }
        assert_near(mdl.b[r], b[r], 2e-6 * (1.0 + fabs(b[r])));
    }
}

static void speed_terms_scale_with_inverse_speed(void **state)
{
    (void)state;
    const lat_vehicle_t v = test_sedan();
    lat_model_t mdl;
    assert_true(lat_model_at(&v, 0.5f, &mdl));
    assert_near(mdl.a[1][1], -311.61473087818695, 1e-3);
    assert_near(mdl.a[1][3], 137.1104815864023, 1e-3);
    assert_near(mdl.a[3][1], 125.98425196850395, 1e-3);
    assert_near(mdl.a[3][3], -661.59627773801, 1e-3);
    /* the speed-independent entries do not change */
    assert_near(mdl.a[1][2], 155.80736543909347, 1e-4);
    assert_near(mdl.a[3][2], -62.99212598425198, 1e-4);
}

static void refuses_zero_reverse_and_nan(void **state)
{
    (void)state;
    const lat_vehicle_t v = test_sedan();
    const float bad[] = { 0.0f, -0.0f, -3.0f, NAN, INFINITY };
    for (unsigned i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        lat_model_t mdl;
        memset(&mdl, 0x5A, sizeof mdl);
        assert_false(lat_model_at(&v, bad[i], &mdl));
        assert_near(mdl.a[0][1], 0.0, 0.0);
        assert_near(mdl.b[1], 0.0, 0.0);
    }
}

int run_model_tests(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sedan_at_10_m_s),
        cmocka_unit_test(speed_terms_scale_with_inverse_speed),
        cmocka_unit_test(refuses_zero_reverse_and_nan),
    };
    return cmocka_run_group_tests_name("model", tests, NULL, NULL);
}
