/* test_cycle_aug_q.c — the dare-actuator law in Q against the float core (lat_cycle_run, itself
 * checked against the float64 reference), cycle by cycle over a drive with the caller's blend,
 * measured angles, a hold and slow cycles; and its parts (increment, limits, target, actuator)
 * against their equations in double. */
#include <string.h>

#include "coreq_test.h"
#include "lat_cycle.h"
#include "lat_target.h"
#include "latq_actuator.h"
#include "latq_cycle.h"
#include "latq_fixed.h"
#include "latq_output.h"
#include "latq_target.h"
#include "latq_traj.h"
#include "latq_vehicle.h"

#define N_PTS 800u
#define DELTA_BOUND 5e-5 /* rad: the fixed core's agreement (firmware/core_q/README.md) */

/* e_d, e_d_dot, e_phi, e_phi_dot, x_delta, then the history: stable signs, modest sizes */
static double aug_gain(double v, unsigned i)
{
    static const double k[] = { 0.05, 0.02, 0.4, 0.02, 0.3, 0.05, 0.04, 0.03, 0.02, 0.01 };
    return k[i < 10 ? i : 9] * (1.0 + 0.01 * v);
}

typedef struct {
    uint32_t words[4096];
    lat_table_t ft;
    int32_t gains[64 * LAT_MAX_GAINS];
    latq_table_t table;
    lat_traj_point_t fpts[N_PTS];
    latq_traj_point_t qpts[N_PTS];
    lat_traj_t ftraj;
    latq_traj_t traj;
    lat_vehicle_t fveh;
    latq_vehicle_t veh;
} aug_fixture_t;

static int setup_aug(void **state)
{
    static aug_fixture_t f;
    memset(&f, 0, sizeof f);
    const test_segment_t seg[] = { { 0.5, 0.5, 60 } };
    const size_t len = test_table_build_method(f.words, sizeof f.words, seg, 1,
                                               LAT_METHOD_DARE_ACTUATOR, 0.035, aug_gain);
    if (lat_table_open(&f.ft, f.words, len) != LAT_TABLE_OK ||
        !latq_table_init(&f.ft, f.gains, 64 * LAT_MAX_GAINS, &f.table)) {
        return -1;
    }
    const test_path_t lane = { TEST_PATH_LANE_CHANGE, 0 };
    test_path_points(&lane, 0.0, 0.5, N_PTS, 0.0, NULL, f.fpts);
    f.ftraj = (lat_traj_t){ f.fpts, N_PTS, -3000, 5000, 11 };
    f.fveh = test_sedan();
    f.fveh.max_feedback_lat_error_m = 0.3f;
    f.fveh.preview_time_s = 0.05f;
    if (latq_traj_init(&f.ftraj, f.qpts, N_PTS, &f.traj, NULL) != LATQ_TRAJ_OK ||
        !latq_vehicle_init(&f.fveh, &f.veh)) {
        return -1;
    }
    *state = &f;
    return 0;
}

/* the car near the path at arc position u: offset and heading error vary slowly */
static lat_state_t car_at(double u, double vx, int c)
{
    const test_path_t lane = { TEST_PATH_LANE_CHANGE, 0 };
    const test_path_sample_t p = test_path_at(&lane, u);
    const double off = 0.6 * sin(0.013 * c), dh = 0.04 * cos(0.021 * c);
    const double x = p.x - off * sin(p.theta), y = p.y + off * cos(p.theta);
    return (lat_state_t){ (int32_t)lround(x * 1000.0) - 3000, (int32_t)lround(y * 1000.0) + 5000,
                          (float)(p.theta + dh), (float)vx, (float)(0.2 * sin(0.05 * c)),
                          (float)(vx * p.kappa + 0.01 * sin(0.07 * c)) };
}

static void dare_actuator_cycle_follows_the_float_core(void **state)
{
    aug_fixture_t *f = *state;
    lat_ctx_t fc;
    latq_ctx_t qc;
    lat_cycle_reset(&fc);
    latq_cycle_reset(&qc);
    assert_int_equal(qc.blend_q30, 1 << 30);
    double u = 20.0, worst = 0.0;
    unsigned limited = 0, held = 0;
    for (int c = 0; c < 1500; c++) {
        /* slow (below engage) now and then, else 8..20 m/s */
        const double vx = (c / 100) % 5 == 3 && c % 100 < 10 ? 0.5 : 14.0 + 6.0 * sin(0.004 * c);
        u += vx * 0.01;
        const lat_state_t s = car_at(u, vx, c);
        /* the caller's blend ramps over the first 200 cycles, beyond 1 (clamped) after */
        const double blend = c < 200 ? c / 200.0 : (c < 400 ? 1.25 : 1.0);
        fc.blend = (float)blend;
        qc.blend_q30 = (int32_t)lround(ldexp(blend, 30));
        /* a measured angle every third cycle, near the last output */
        const bool measured = c % 3 == 0;
        const float meas = fc.last_delta_rad + 0.002f * (float)sin(0.3 * c);
        fc.measured_valid = qc.measured_valid = measured;
        fc.measured_delta_rad = meas;
        qc.measured_delta_q28 = (int32_t)lround(ldexp(meas, 28));
        if (c == 700) { /* not steering for a moment: held at the wheel's angle */
            lat_cycle_hold(&fc, 0.05f);
            latq_cycle_hold(&qc, (int32_t)lround(ldexp(0.05f, 24)));
            const int32_t held_q24 = (int32_t)lround(ldexp(0.05f, 24));
            assert_int_equal(qc.last_delta_q24, held_q24);
            for (uint32_t i = 0; i < LAT_MAX_DELAY_STATES; i++) {
                assert_int_equal(qc.cmd_hist_q28[i], held_q24 * 16); /* Q24 widened to Q28 */
            }
        }
        lat_result_t fr;
        latq_result_t qr;
        const uint32_t ff = lat_cycle_run(&fc, &f->fveh, &f->ft, &f->ftraj, &s, 0.01f, &fr);
        const uint32_t qf = latq_cycle_run(&qc, &f->veh, &f->table, &f->traj, &s, 0.01f, &qr);
        assert_int_equal(qf, ff);
        assert_int_equal(qr.saturations, 0);
        assert_int_equal(qr.match_index, fr.match_index);
        assert_int_equal(qr.preview_index, fr.preview_index);
        const double d = fabs(q_to_double(qr.delta_q24, LATQ_DELTA_FRAC) - fr.delta_rad);
        worst = fmax(worst, d);
        assert_true(d <= DELTA_BOUND);
        assert_near(q_to_double(qr.delta_ff_q24, LATQ_DELTA_FRAC), fr.delta_ff_rad, DELTA_BOUND);
        /* c_0 + Δu before the limits, as the float core's */
        assert_near(q_to_double(qr.delta_unlimited_q24, LATQ_DELTA_FRAC), fr.delta_unlimited_rad,
                    DELTA_BOUND);
        assert_near(q_to_double(qr.act_delta_q28, LATQ_ANGLE_FRAC), fr.act_delta_rad, DELTA_BOUND);
        assert_near(q_to_double(qc.act_pred_q28, LATQ_ANGLE_FRAC), fc.act_pred_rad, DELTA_BOUND);
        limited += (qf & (LAT_FLAG_RATE_LIMIT | LAT_FLAG_ANGLE_LIMIT)) != 0u;
        held += (qf & LAT_FLAG_BELOW_ENGAGE) != 0u;
    }
    print_message("dare-actuator Q vs float: worst |Δδ| %.2e rad\n", worst);
    assert_true(limited > 0 && held > 0); /* both the limits and the holds were driven */
}

/* ---------------------------------------------------------------- the parts */

static int32_t q_of(double v, unsigned frac) { return (int32_t)llround(ldexp(v, (int)frac)); }

static void increment_matches_the_law(void **state)
{
    (void)state;
    test_rng_t rng = { 31 };
    for (int n = 0; n < 20000; n++) {
        int32_t k[LAT_MAX_GAINS];
        double kd[LAT_MAX_GAINS];
        const uint32_t n_delay = (uint32_t)(n % (LAT_MAX_DELAY_STATES + 1));
        for (uint32_t i = 0; i < 5u + n_delay; i++) {
            k[i] = q_of(test_rng_uniform(&rng, -2.0, 2.0), LATQ_GAIN_FRAC);
            kd[i] = q_to_double(k[i], LATQ_GAIN_FRAC);
        }
        const latq_errors_t e = { .e_d_q16 = q_of(test_rng_uniform(&rng, -1, 1), 16),
                                  .e_d_dot_q20 = q_of(test_rng_uniform(&rng, -2, 2), 20),
                                  .e_phi_q29 = q_of(test_rng_uniform(&rng, -0.3, 0.3), 29),
                                  .e_phi_dot_q24 = q_of(test_rng_uniform(&rng, -0.5, 0.5), 24) };
        int32_t hist[LAT_MAX_DELAY_STATES];
        for (uint32_t i = 0; i < LAT_MAX_DELAY_STATES; i++) {
            hist[i] = q_of(test_rng_uniform(&rng, -0.4, 0.4), 28);
        }
        const latq_output_augmented_t x = {
            .e = &e, .e_phi_ss_q29 = q_of(test_rng_uniform(&rng, -0.05, 0.05), 29),
            .e_d_max_q16 = q_of(0.3, 16), .blend_q30 = q_of(test_rng_uniform(&rng, 0, 1), 30),
            .delta_hat_q28 = q_of(test_rng_uniform(&rng, -0.4, 0.4), 28),
            .delta_ss_q28 = q_of(test_rng_uniform(&rng, -0.1, 0.1), 28),
            .hist_q28 = hist, .n_delay = n_delay,
        };
        /* Δu = −K·x̃, x̃ = [α·clamp(e_d), α·ė_d, α·(e_φ − e_φ_ss), α·ė_φ, δ̂ − δ_ss, u_i − δ_ss] */
        const double a = q_to_double(x.blend_q30, 30), ss = q_to_double(x.delta_ss_q28, 28);
        const double e_max = q_to_double(x.e_d_max_q16, 16);
        const double ed = fmin(fmax(q_to_double(e.e_d_q16, 16), -e_max), e_max);
        double du = -(kd[0] * a * ed + kd[1] * a * q_to_double(e.e_d_dot_q20, 20) +
                      kd[2] * a * (q_to_double(e.e_phi_q29, 29) - q_to_double(x.e_phi_ss_q29, 29)) +
                      kd[3] * a * q_to_double(e.e_phi_dot_q24, 24) +
                      kd[4] * (q_to_double(x.delta_hat_q28, 28) - ss));
        for (uint32_t i = 0; i < n_delay; i++) {
            du -= kd[5 + i] * (q_to_double(hist[i], 28) - ss);
        }
        /* each α-weighted error is rounded to its own format (half an lsb), the sum to Q28 */
        const double tol = fabs(kd[0]) * ldexp(1, -17) + fabs(kd[1]) * ldexp(1, -21) +
                           fabs(kd[2]) * ldexp(1, -30) + fabs(kd[3]) * ldexp(1, -25) +
                           ldexp(1, -28) + 1e-12;
        uint32_t sat = 0;
        const int32_t got = latq_output_increment_q28(k, &x, &sat);
        assert_int_equal(sat, 0);
        assert_near(q_to_double(got, 28), du, tol);
    }
}

static void increment_limits_rate_then_angle(void **state)
{
    (void)state;
    test_rng_t rng = { 32 };
    const int32_t max_steer = q_of(0.5, 24), rate = q_of(0.8, 24), dt = q_of(0.01, 24);
    const double step = q_to_double(rate, 24) * q_to_double(dt, 24);
    for (int n = 0; n < 20000; n++) {
        const double du = test_rng_uniform(&rng, -0.03, 0.03), c0 = test_rng_uniform(&rng, -0.52, 0.52);
        uint32_t flags = 0, sat = 0;
        const int32_t u = latq_output_limit_increment_q28(q_of(du, 28), q_of(c0, 28), max_steer,
                                                          rate, dt, &flags, &sat);
        const double dul = fmin(fmax(q_to_double(q_of(du, 28), 28), -step), step);
        const double want = fmin(fmax(q_to_double(q_of(c0, 28), 28) + dul, -0.5), 0.5);
        assert_near(q_to_double(u, 28), want, 1e-8);
        const bool rate_hit = fabs(du) > step + 1e-8, angle_hit = fabs(c0 + dul) > 0.5 + 1e-8;
        if (rate_hit) {
            assert_true(flags & LAT_FLAG_RATE_LIMIT);
        } else if (fabs(du) < step - 1e-8) {
            assert_false(flags & LAT_FLAG_RATE_LIMIT);
        }
        if (angle_hit) {
            assert_true(flags & LAT_FLAG_ANGLE_LIMIT);
        } else if (fabs(c0 + dul) < 0.5 - 1e-8) {
            assert_false(flags & LAT_FLAG_ANGLE_LIMIT);
        }
        assert_int_equal(sat, 0);
    }
}

static void lecture_limit_clamps_angle_then_rate_both_ways(void **state)
{
    (void)state;
    /* |δ| ≤ 0.5 rad first, then |δ − last| ≤ 0.8 rad/s · 0.01 s */
    const int32_t max_steer = q_of(0.5, 24), rate = q_of(0.8, 24), dt = q_of(0.01, 24);
    const struct {
        double delta, last, want;
        uint32_t flags;
    } cases[] = {
        { 0.7, 0.495, 0.5, LAT_FLAG_ANGLE_LIMIT },
        { -0.7, -0.495, -0.5, LAT_FLAG_ANGLE_LIMIT },
        { -0.7, 0.0, -0.008, LAT_FLAG_ANGLE_LIMIT | LAT_FLAG_RATE_LIMIT },
        { 0.1, 0.0, 0.008, LAT_FLAG_RATE_LIMIT },
        { -0.1, 0.0, -0.008, LAT_FLAG_RATE_LIMIT },
        { 0.005, 0.0, 0.005, 0 },
        { -0.005, 0.0, -0.005, 0 },
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        uint32_t flags = 0, sat = 0;
        const int32_t d = latq_output_limit_q24(q_of(cases[i].delta, 24), q_of(cases[i].last, 24),
                                                max_steer, rate, dt, &flags, &sat);
        assert_int_equal(flags, cases[i].flags);
        assert_int_equal(sat, 0);
        assert_near(q_to_double(d, 24), cases[i].want, 2.0 / 16777216.0); /* rate·dt in Q24 */
    }
}

/* exactly at a limit is inside it: the value passes and no flag is set */
static void a_command_exactly_at_a_limit_is_not_limited(void **state)
{
    (void)state;
    const int32_t max_steer = q_of(0.5, 24), rate = q_of(0.8, 24), dt = q_of(0.01, 24);
    uint32_t flags = 0, sat = 0;
    /* the lecture law: |δ| = max_steer, then δ − last = ± the step */
    assert_int_equal(latq_output_limit_q24(max_steer, max_steer, max_steer, rate, dt, &flags, &sat),
                     max_steer);
    assert_int_equal(latq_output_limit_q24(-max_steer, -max_steer, max_steer, rate, dt, &flags,
                                           &sat), -max_steer);
    assert_int_equal(flags, 0);
    const int32_t step24 = latq_mul(rate, dt, LATQ_RATE_FRAC + LATQ_TIME_FRAC - LATQ_DELTA_FRAC, &sat);
    assert_int_equal(latq_output_limit_q24(step24, 0, max_steer, rate, dt, &flags, &sat), step24);
    assert_int_equal(latq_output_limit_q24(-step24, 0, max_steer, rate, dt, &flags, &sat), -step24);
    assert_int_equal(flags, 0);
    /* the increment law: Δu = ± the step, then u = ± max_steer */
    const int32_t step28 = latq_mul(rate, dt, LATQ_RATE_FRAC + LATQ_TIME_FRAC - LATQ_ANGLE_FRAC, &sat);
    assert_int_equal(latq_output_limit_increment_q28(step28, 0, max_steer, rate, dt, &flags, &sat),
                     step28);
    assert_int_equal(latq_output_limit_increment_q28(-step28, 0, max_steer, rate, dt, &flags, &sat),
                     -step28);
    const int32_t max28 = max_steer * 16;
    assert_int_equal(latq_output_limit_increment_q28(step28, max28 - step28, max_steer, rate, dt,
                                                     &flags, &sat), max28);
    assert_int_equal(latq_output_limit_increment_q28(-step28, step28 - max28, max_steer, rate, dt,
                                                     &flags, &sat), -max28);
    assert_int_equal(flags, 0);
    assert_int_equal(sat, 0);
}

/* the lecture law's command −K·e + δ_ff against its equation in double */
static void lecture_command_matches_the_law(void **state)
{
    (void)state;
    test_rng_t rng = { 34 };
    for (int n = 0; n < 20000; n++) {
        int32_t k[LAT_N_STATES];
        double kd[LAT_N_STATES];
        for (unsigned i = 0; i < LAT_N_STATES; i++) {
            k[i] = q_of(test_rng_uniform(&rng, -3.0, 3.0), LATQ_GAIN_FRAC);
            kd[i] = q_to_double(k[i], LATQ_GAIN_FRAC);
        }
        const latq_errors_t e = { .e_d_q16 = q_of(test_rng_uniform(&rng, -2, 2), 16),
                                  .e_d_dot_q20 = q_of(test_rng_uniform(&rng, -2, 2), 20),
                                  .e_phi_q29 = q_of(test_rng_uniform(&rng, -0.3, 0.3), 29),
                                  .e_phi_dot_q24 = q_of(test_rng_uniform(&rng, -0.5, 0.5), 24) };
        const int32_t ff = q_of(test_rng_uniform(&rng, -0.3, 0.3), LATQ_DELTA_FRAC);
        const double want = q_to_double(ff, 24) -
                            (kd[0] * q_to_double(e.e_d_q16, 16) +
                             kd[1] * q_to_double(e.e_d_dot_q20, 20) +
                             kd[2] * q_to_double(e.e_phi_q29, 29) +
                             kd[3] * q_to_double(e.e_phi_dot_q24, 24));
        uint32_t sat = 0;
        const int32_t got = latq_output_command_q24(k, &e, ff, &sat);
        assert_int_equal(sat, 0);
        assert_near(q_to_double(got, 24), want, ldexp(1.0, -24)); /* the final rounding */
    }
}

static void preview_walks_the_path_length(void **state)
{
    aug_fixture_t *f = *state;
    for (uint32_t from = 0; from < N_PTS; from += 37) {
        /* metres, one lsb, and exactly the s of the points ahead (a point exactly at the
         * distance is the one previewed) */
        int32_t ds[60];
        unsigned nd = 0;
        for (double dist = -1.0; dist < 30.0; dist += 0.7) {
            ds[nd++] = q_of(dist, 16);
        }
        ds[nd++] = 0;
        ds[nd++] = 1;
        for (uint32_t a = 1; a <= 3 && from + a < N_PTS; a++) {
            ds[nd++] = (int32_t)(f->qpts[from + a].s_q16 - f->qpts[from].s_q16);
        }
        for (unsigned n = 0; n < nd; n++) {
            const int32_t d = ds[n];
            /* oracle: the first point at least d along s from `from`, or the last */
            uint32_t want = from;
            if (d > 0) {
                while (want + 1 < N_PTS && f->qpts[want].s_q16 - f->qpts[from].s_q16 < (uint32_t)d) {
                    want++;
                }
            }
            assert_int_equal(latq_target_preview_index(&f->traj, from, d), want);
            /* and s itself is the sum of the chords in double, within the Q16 rounding */
            double len = 0.0;
            for (uint32_t j = from; j < want; j++) {
                len += hypot((double)f->fpts[j + 1].x_m - f->fpts[j].x_m,
                             (double)f->fpts[j + 1].y_m - f->fpts[j].y_m);
            }
            assert_near(q_to_double(f->qpts[want].s_q16, 16) - q_to_double(f->qpts[from].s_q16, 16),
                        len, 2e-5 * (want - from + 1));
        }
    }
}

static void lead_matches_the_group_delay_and_the_float_core(void **state)
{
    (void)state;
    test_rng_t rng = { 41 };
    unsigned positive = 0, cut = 0;
    for (int n = 0; n < 4000; n++) {
        const lat_vehicle_t fv = test_random_chassis(&rng);
        latq_vehicle_t qv;
        assert_true(latq_vehicle_init(&fv, &qv));
        const double vx = test_rng_uniform(&rng, 0.5, 50.0);
        const int32_t vx_q20 = q_of(vx, LATQ_SPEED_FRAC);
        uint32_t sat = 0;
        const int32_t vx2_q16 = latq_mul(vx_q20, vx_q20, 2 * LATQ_SPEED_FRAC - LATQ_VX2_FRAC, &sat);
        const double got = q_to_double(latq_target_response_lead_q16(&qv, vx2_q16, &sat), 16);
        assert_int_equal(sat, 0);
        const double L = (double)fv.a_m + fv.b_m;
        const double ys = 1.0 + fv.m_kg / (L * L) *
                                    ((double)fv.a_m / fv.cr_n_rad - (double)fv.b_m / fv.cf_n_rad) *
                                    vx * vx;
        if (fabs(ys - 0.36) < 1e-5) {
            continue; /* the Q24 and double sides of the cut */
        }
        const double lead = ys <= 0.36 ? 0.0 : test_lateral_lead_m(&fv, vx);
        const double want = lead > 0.0 ? lead : 0.0;
        if ((ys <= 0.36 || lead < -1e-3) && fabs(got) > 0.0) {
            fail_msg("draw %d at %.2f m/s: lead %.3g m where it is cut or floored to exactly 0",
                     n, vx, got); /* not even one lsb */
        }
        cut += ys <= 0.36;
        positive += want > 0.0;
        /* the float conversions of A and K/L, vx² to Q16, the truncating division, b to Q16 */
        const double tol = 2e-6 * (want + fv.b_m) / (ys < 0.36 ? 1.0 : ys < 1.0 ? ys : 1.0) +
                           ldexp(3.0, -16);
        if (!(fabs(got - want) <= tol) ||
            !(fabs(got - lat_target_response_lead_m(&fv, (float)vx)) <= tol)) {
            fail_msg("draw %d at %.2f m/s: lead %.6f m, oracle %.6f m, float core %.6f m", n, vx,
                     got, want, (double)lat_target_response_lead_m(&fv, (float)vx));
        }
    }
    assert_true(positive > 1000u);
    assert_true(cut > 100u);
}

static void actuator_model_predicts_and_pushes(void **state)
{
    (void)state;
    test_rng_t rng = { 33 };
    for (int n = 0; n < 5000; n++) {
        const uint32_t m = (uint32_t)(n % (LAT_MAX_DELAY_STATES + 1));
        const latq_actuator_model_t model = { q_of(test_rng_uniform(&rng, 0.8, 1.0), 30),
                                              q_of(test_rng_uniform(&rng, 0.0, 0.2), 30),
                                              q_of(test_rng_uniform(&rng, 0.0, 0.2), 30), m };
        int32_t hist[LAT_MAX_DELAY_STATES];
        for (uint32_t i = 0; i < LAT_MAX_DELAY_STATES; i++) {
            hist[i] = q_of(test_rng_uniform(&rng, -0.5, 0.5), 28);
        }
        const int32_t delta = q_of(test_rng_uniform(&rng, -0.5, 0.5), 28);
        const int32_t u = q_of(test_rng_uniform(&rng, -0.5, 0.5), 28);
        /* δ[k+1] = φ·δ + g0·u[k−m] + g1·u[k−m−1], u[k−0] = u, beyond the history 0 */
        const double um = m == 0 ? q_to_double(u, 28) : q_to_double(hist[m - 1], 28);
        const double um1 = m < LAT_MAX_DELAY_STATES ? q_to_double(hist[m], 28) : 0.0;
        const double want = q_to_double(model.phi_q30, 30) * q_to_double(delta, 28) +
                            q_to_double(model.g0_q30, 30) * um + q_to_double(model.g1_q30, 30) * um1;
        uint32_t sat = 0;
        assert_near(q_to_double(latq_actuator_next_q28(&model, delta, u, hist, &sat), 28), want,
                    2e-9);
        assert_int_equal(sat, 0);
        int32_t pushed[LAT_MAX_DELAY_STATES];
        memcpy(pushed, hist, sizeof pushed);
        latq_actuator_push(pushed, u);
        assert_int_equal(pushed[0], u);
        assert_memory_equal(&pushed[1], hist, sizeof hist - sizeof hist[0]);
    }
}

static void hold_clamps_an_angle_the_q28_history_cannot_hold(void **state)
{
    (void)state;
    latq_ctx_t c;
    latq_cycle_reset(&c);
    latq_cycle_hold(&c, q_of(100.0, 24)); /* beyond ±8 rad */
    assert_int_equal(c.last_delta_q24, q_of(100.0, 24));
    assert_int_equal(c.act_delta_q28, INT32_MAX);
    assert_int_equal(c.cmd_hist_q28[LAT_MAX_DELAY_STATES - 1], INT32_MAX);
    latq_cycle_hold(&c, -q_of(100.0, 24));
    assert_int_equal(c.act_pred_q28, INT32_MIN);
}

int run_cycle_aug_q_tests(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(dare_actuator_cycle_follows_the_float_core, setup_aug),
        cmocka_unit_test(increment_matches_the_law),
        cmocka_unit_test(lead_matches_the_group_delay_and_the_float_core),
        cmocka_unit_test(increment_limits_rate_then_angle),
        cmocka_unit_test(lecture_limit_clamps_angle_then_rate_both_ways),
        cmocka_unit_test(a_command_exactly_at_a_limit_is_not_limited),
        cmocka_unit_test(lecture_command_matches_the_law),
        cmocka_unit_test_setup(preview_walks_the_path_length, setup_aug),
        cmocka_unit_test(actuator_model_predicts_and_pushes),
        cmocka_unit_test(hold_clamps_an_angle_the_q28_history_cannot_hold),
    };
    return cmocka_run_group_tests_name("cycle_aug_q", tests, NULL, NULL);
}
