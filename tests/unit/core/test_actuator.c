/* test_actuator.c — the actuator model's next angle for every whole-period delay m, and the
 * command history push; the oracle is the model's equation in double. */
#include "core_test.h"

#include "lat_actuator.h"

/* δ[k+1] = φ·δ[k] + g0·u[k−m] + g1·u[k−m−1], u[k] the command of this cycle, u[k−j] the
 * history's entry j − 1; a command older than the history (m = LAT_MAX_DELAY_STATES, where
 * g1 = 0 by construction) counts as 0. */
static void next_angle_for_every_delay(void **state)
{
    (void)state;
    /* the history is LAT_MAX_DELAY_STATES commands: the sentinel after it is never read */
    float buf[LAT_MAX_DELAY_STATES + 1];
    float *hist = buf;
    for (unsigned i = 0; i < LAT_MAX_DELAY_STATES; i++) {
        hist[i] = 0.01f * (float)(i + 1) * (i % 2u == 0u ? 1.0f : -1.0f);
    }
    buf[LAT_MAX_DELAY_STATES] = 1e6f;
    const float u = 0.3f, delta = -0.07f;
    for (uint32_t m = 0; m <= LAT_MAX_DELAY_STATES; m++) {
        const lat_actuator_model_t model = { 0.9f, 0.07f, 0.03f, m };
        const double u_m = m == 0u ? u : hist[m - 1u];
        const double u_m1 = m < LAT_MAX_DELAY_STATES ? hist[m] : 0.0;
        const double expected = 0.9 * (double)(float)delta + (double)0.07f * u_m +
                                (double)0.03f * u_m1;
        assert_near(lat_actuator_next_rad(&model, delta, u, hist), expected, 1e-7);
    }
}

static void push_shifts_the_history(void **state)
{
    (void)state;
    float hist[LAT_MAX_DELAY_STATES];
    for (unsigned i = 0; i < LAT_MAX_DELAY_STATES; i++) {
        hist[i] = (float)i;
    }
    lat_actuator_push(hist, -1.0f);
    assert_near(hist[0], -1.0, 0.0);
    for (unsigned i = 1; i < LAT_MAX_DELAY_STATES; i++) {
        assert_near(hist[i], i - 1.0, 0.0); /* the oldest (15) falls out */
    }
}

int run_actuator_tests(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(next_angle_for_every_delay),
        cmocka_unit_test(push_shifts_the_history),
    };
    return cmocka_run_group_tests_name("actuator", tests, NULL, NULL);
}
