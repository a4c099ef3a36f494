/* test_predict.c — the constant-velocity prediction step. */
#include "core_test.h"

#include "lat_predict.h"

static void zero_or_negative_horizon_is_identity(void **state)
{
    (void)state;
    const lat_pose_t p = { 12.5f, -3.25f, 2.0f };
    const float horizons[] = { 0.0f, -0.1f, NAN };
    for (unsigned i = 0; i < 3; i++) {
        const lat_pose_t q = lat_predict_pose(p, 20.0f, 1.0f, 0.3f, horizons[i]);
        assert_near(q.x_m, p.x_m, 0.0);
        assert_near(q.y_m, p.y_m, 0.0);
        assert_near(q.phi_rad, p.phi_rad, 0.0);
    }
}

static void moves_along_heading_in_body_axes(void **state)
{
    (void)state;
    /* heading +y: vx moves north, a positive (leftward) vy moves west */
    const lat_pose_t p = { 1.0f, 2.0f, (float)(M_PI / 2.0) };
    const lat_pose_t q = lat_predict_pose(p, 10.0f, 2.0f, 0.4f, 0.5f);
    assert_near(q.x_m, 1.0 - 2.0 * 0.5, 1e-5);
    assert_near(q.y_m, 2.0 + 10.0 * 0.5, 1e-5);
    assert_near(q.phi_rad, M_PI / 2.0 + 0.2, 1e-6);
    /* heading 30°: displacement is the body velocity rotated by 30° */
    const lat_pose_t r = { 0.0f, 0.0f, (float)(M_PI / 6.0) };
    const lat_pose_t s = lat_predict_pose(r, 4.0f, -1.0f, 0.0f, 0.25f);
    const double c = cos(M_PI / 6.0), sn = sin(M_PI / 6.0);
    assert_near(s.x_m, (4.0 * c + 1.0 * sn) * 0.25, 1e-6);
    assert_near(s.y_m, (-1.0 * c + 4.0 * sn) * 0.25, 1e-6);
    assert_near(s.phi_rad, M_PI / 6.0, 1e-7);
}

int run_predict_tests(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(zero_or_negative_horizon_is_identity),
        cmocka_unit_test(moves_along_heading_in_body_axes),
    };
    return cmocka_run_group_tests_name("predict", tests, NULL, NULL);
}
