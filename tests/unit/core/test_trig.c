/* test_trig.c — lat_trig's sin/cos against the C library's double sin/cos (the float64
 * oracle; tests/python/test_lat_trig.py runs numpy over 3·10^6 arguments). */
#include "core_test.h"

#include <string.h>

#include "lat_angle.h"
#include "lat_trig.h"

/* |got − exact| in units of the float32 spacing at |exact| */
static double ulp_error(float got, double exact)
{
    const float mag = fabsf((float)exact);
    const double spacing = (double)nextafterf(mag, INFINITY) - (double)mag;
    return fabs((double)got - exact) / spacing;
}

static void within_the_stated_ulp_bounds(void **state)
{
    (void)state;
    test_rng_t rng = { 11 };
    double worst_small = 0.0, worst_wide = 0.0;
    for (int n = 0; n < 200000; n++) {
        const float a = (float)test_rng_uniform(&rng, -100.0, 100.0);
        const float b = (float)test_rng_uniform(&rng, -LAT_TRIG_EXACT_RAD, LAT_TRIG_EXACT_RAD);
        const lat_sincos_t ra = lat_sincos(a), rb = lat_sincos(b);
        worst_small = fmax(worst_small, fmax(ulp_error(ra.sin, sin((double)a)),
                                             ulp_error(ra.cos, cos((double)a))));
        worst_wide = fmax(worst_wide, fmax(ulp_error(rb.sin, sin((double)b)),
                                           ulp_error(rb.cos, cos((double)b))));
    }
    assert_true(worst_small <= 1.6);
    assert_true(worst_wide <= 2.5);
}

static void quadrant_boundaries_and_special_values(void **state)
{
    (void)state;
    for (int k = -12; k <= 12; k++) {
        const float x0 = (float)(k * M_PI / 4.0);
        const float xs[3] = { nextafterf(x0, -INFINITY), x0, nextafterf(x0, INFINITY) };
        for (unsigned i = 0; i < 3; i++) {
            const lat_sincos_t r = lat_sincos(xs[i]);
            assert_true(ulp_error(r.sin, sin((double)xs[i])) <= 2.5);
            assert_true(ulp_error(r.cos, cos((double)xs[i])) <= 2.5);
            /* the single functions are the pair's fields, bit for bit */
            assert_true(memcmp(&(float){ lat_sin(xs[i]) }, &r.sin, sizeof r.sin) == 0);
            assert_true(memcmp(&(float){ lat_cos(xs[i]) }, &r.cos, sizeof r.cos) == 0);
        }
    }
    const lat_sincos_t z = lat_sincos(0.0f), nz = lat_sincos(-0.0f);
    assert_near(z.sin, 0.0, 0.0);
    assert_near(z.cos, 1.0, 0.0);
    assert_near(nz.sin, 0.0, 0.0);
    assert_near(nz.cos, 1.0, 0.0);
    const float bad[3] = { NAN, INFINITY, -INFINITY };
    for (unsigned i = 0; i < 3; i++) {
        assert_true(isnan(lat_sin(bad[i])) && isnan(lat_cos(bad[i])));
    }
}

static void beyond_the_exact_reduction_the_error_is_bounded_by_the_argument(void **state)
{
    (void)state;
    test_rng_t rng = { 12 };
    for (int n = 0; n < 20000; n++) {
        const double mag = pow(10.0, test_rng_uniform(&rng, log10(LAT_TRIG_EXACT_RAD), 6.0));
        const float x = (float)(n % 2 == 0 ? mag : -mag);
        const lat_sincos_t r = lat_sincos(x);
        const double bound = fabs((double)x) * ldexp(1.0, -23);
        assert_true(fabs((double)r.sin - sin((double)x)) <= bound);
        assert_true(fabs((double)r.cos - cos((double)x)) <= bound);
    }
}

/* lat_trig.h: beyond LAT_TRIG_EXACT_RAD the argument is first wrapped by lat_angle_wrap, so
 * the result has the bits of the wrapped argument's; at ±LAT_TRIG_EXACT_RAD itself the
 * reduction is still the exact one (within 2.5 ulp of float64). */
static void beyond_the_exact_range_the_argument_is_wrapped_first(void **state)
{
    (void)state;
    test_rng_t rng = { 13 };
    for (int n = 0; n < 5000; n++) {
        const double mag = pow(10.0, test_rng_uniform(&rng, log10(LAT_TRIG_EXACT_RAD), 7.0));
        float x = (float)(n % 2 == 0 ? mag : -mag);
        if (fabsf(x) <= LAT_TRIG_EXACT_RAD) {
            x = nextafterf(x, x > 0.0f ? INFINITY : -INFINITY);
        }
        const lat_sincos_t r = lat_sincos(x), w = lat_sincos(lat_angle_wrap(x));
        assert_memory_equal(&r, &w, sizeof r);
    }
    const float edges[] = { LAT_TRIG_EXACT_RAD, -LAT_TRIG_EXACT_RAD };
    for (unsigned i = 0; i < 2; i++) {
        const lat_sincos_t r = lat_sincos(edges[i]);
        const double s = sin((double)edges[i]), c = cos((double)edges[i]);
        assert_true(fabs((double)r.sin - s) <= 2.5 * (double)(nextafterf(fabsf((float)s), INFINITY) - fabsf((float)s)));
        assert_true(fabs((double)r.cos - c) <= 2.5 * (double)(nextafterf(fabsf((float)c), INFINITY) - fabsf((float)c)));
    }
}

int run_trig_tests(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(within_the_stated_ulp_bounds),
        cmocka_unit_test(quadrant_boundaries_and_special_values),
        cmocka_unit_test(beyond_the_exact_reduction_the_error_is_bounded_by_the_argument),
        cmocka_unit_test(beyond_the_exact_range_the_argument_is_wrapped_first),
    };
    return cmocka_run_group_tests_name("trig", tests, NULL, NULL);
}
