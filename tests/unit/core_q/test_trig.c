/* test_trig.c — latq_sincos against libm's double sin/cos over every quadrant. */
#include "coreq_test.h"
#include "latq_fixed.h"
#include "latq_trig.h"

/* the bound latq_trig.h states */
#define TRIG_MAX_ERR 2e-9

static double check(latq_bam_t a, double *worst)
{
    const double rad = (double)latq_bam_signed(a) * (M_PI / 2147483648.0);
    const latq_sincos_t r = latq_sincos(a);
    const double es = fabs(q_to_double(r.sin_q30, LATQ_UNIT_FRAC) - sin(rad));
    const double ec = fabs(q_to_double(r.cos_q30, LATQ_UNIT_FRAC) - cos(rad));
    *worst = fmax(*worst, fmax(es, ec));
    return fmax(es, ec);
}

static void sweep_is_within_the_stated_error(void **state)
{
    (void)state;
    double worst = 0.0;
    for (uint32_t i = 0; i < (1u << 20); i++) {
        assert_true(check(i * 4096u + (i * 2654435761u) % 4096u, &worst) <= TRIG_MAX_ERR);
    }
    /* quadrant edges and the ends of each reduction interval */
    for (uint32_t q = 0; q < 8; q++) {
        for (int d = -2; d <= 2; d++) {
            assert_true(check(q * 0x20000000u + (uint32_t)d, &worst) <= TRIG_MAX_ERR);
        }
    }
    print_message("latq_sincos: max error %.3g\n", worst);
}

static void exact_points(void **state)
{
    (void)state;
    const latq_sincos_t z = latq_sincos(0);
    assert_int_equal(z.sin_q30, 0);
    assert_int_equal(z.cos_q30, 1 << 30);
    const latq_sincos_t h = latq_sincos(0x40000000u);
    assert_int_equal(h.sin_q30, 1 << 30);
    assert_int_equal(h.cos_q30, 0);
    const latq_sincos_t p = latq_sincos(0x80000000u);
    assert_int_equal(p.sin_q30, 0);
    assert_int_equal(p.cos_q30, -(1 << 30));
}

int run_trig_tests(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sweep_is_within_the_stated_error),
        cmocka_unit_test(exact_points),
    };
    return cmocka_run_group_tests_name("trig", tests, NULL, NULL);
}
