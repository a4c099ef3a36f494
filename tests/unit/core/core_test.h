/*
 * core_test.h — what the core's cmocka test files share: the group runners, a float assertion
 * with a readable message, a deterministic random source, the default sedan and a gain-table
 * image builder that is independent of firmware/core (its CRC comes from zlib).
 */
#ifndef CORE_TEST_H
#define CORE_TEST_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>

#include "lat_table.h"
#include "lat_types.h"

/* Each test file exposes one group; test_main.c runs them all. */
int run_table_tests(void);
int run_table_bounds_tests(void);
int run_angle_tests(void);
int run_trig_tests(void);
int run_model_tests(void);
int run_predict_tests(void);
int run_nearest_tests(void);
int run_errors_tests(void);
int run_feedforward_tests(void);
int run_output_tests(void);
int run_cycle_tests(void);
int run_cycle_actuator_tests(void);
int run_actuator_tests(void);
int run_vehicle_tests(void);
int run_target_tests(void);

/** Fail the test unless |actual − expected| ≤ tol (compared in double). */
#define assert_near(actual, expected, tol)                                                     \
    do {                                                                                       \
        const double actual_ = (double)(actual), expected_ = (double)(expected);              \
        if (!(fabs(actual_ - expected_) <= (double)(tol))) {                                   \
            fail_msg("%s = %.9g, expected %.9g ± %.3g", #actual, actual_, expected_,           \
                     (double)(tol));                                                           \
        }                                                                                      \
    } while (0)

/** xorshift64* — the same sequence on every libc, so a failure can be replayed. */
typedef struct {
    uint64_t s;
} test_rng_t;

double test_rng_uniform(test_rng_t *rng, double lo, double hi);
double test_rng_gauss(test_rng_t *rng, double sigma);

/** The default vehicle of tables/sedan.toml with the limits the tests assume. */
lat_vehicle_t test_sedan(void);

/** A random valid chassis over the sweep's ranges (m 1000–2500 kg, Iz 1200–4500 kg·m², a, b
 *  1.0–1.8 m, |cf|, |cr| 60 000–200 000 N/rad), every other field the sedan's. */
lat_vehicle_t test_random_chassis(test_rng_t *rng);

/**
 * Oracle of lat_target_response_lead_m without its closed form: the single-track model's
 * [vy, r] equations solved in complex double at s = jω for ω = 1e-3 rad/s, a_y = s·vy + vx·r,
 * the group delay as −arg(a_y/δ)/ω (the phase is linear in ω there), times vx. Unclamped: the
 * caller applies the lead's zero floor and its oversteer cut (lat_target.h).
 */
double test_lateral_lead_m(const lat_vehicle_t *v, double vx);

/** One grid segment of a test table. */
typedef struct {
    double v0, dv;
    uint32_t n_points;
} test_segment_t;

/** Gain i (0..n_gains−1) the test table stores at grid speed v. */
typedef double (*test_gain_fn)(double v, unsigned i);

/**
 * Write a format-v2 CARE table (4 gains) with the given segments into buf (capacity cap_bytes,
 * 4-byte aligned) with the sedan's parameters, ts = 0.01 s, one weight row q = [1, 2, 3, 4],
 * r = 10, a 30 ms / 0.1 s actuator, rows gain(v), a certificate row {0.5, 0.1, 0.5, 2} per row
 * and a zlib CRC. Returns its length (0 if it does not fit).
 */
size_t test_table_build(uint32_t *buf, size_t cap_bytes, const test_segment_t *segs,
                        unsigned n_segs, test_gain_fn gain);

/**
 * The same for any method and actuator delay (lag 0.1 s, ts 0.01 s): the actuator fields are
 * computed here in double (m = whole periods of delay_s, θ the rest; n_delay = max(⌈D/ts⌉, 1)
 * and 5 + n_delay gains for LAT_METHOD_DARE_ACTUATOR; 4 gains and n_delay 0 otherwise).
 */
size_t test_table_build_method(uint32_t *buf, size_t cap_bytes, const test_segment_t *segs,
                               unsigned n_segs, lat_method_t method, double delay_s,
                               test_gain_fn gain);

/**
 * The same with n_delay and n_gains as given (the header's layout follows them, so a table
 * whose counts disagree with its method still has a consistent size): for the checks of
 * those counts.
 */
size_t test_table_build_layout(uint32_t *buf, size_t cap_bytes, const test_segment_t *segs,
                               unsigned n_segs, lat_method_t method, double delay_s,
                               uint32_t n_delay, uint32_t n_gains, test_gain_fn gain);

/** Recompute the trailing CRC (zlib) after a deliberate edit of a table image. */
void test_table_reseal(uint8_t *bytes, size_t len);

/** Analytic test paths, parametrised by u (arc length, or x for the lane change). */
typedef enum {
    TEST_PATH_STRAIGHT,    /**< heading 0.3 rad through the origin */
    TEST_PATH_CIRCLE,      /**< left turn of radius r from the origin, heading 0 at u = 0 */
    TEST_PATH_LANE_CHANGE, /**< y = 1.75·(1 − cos(2πx/120)): a 3.5 m lane change every 60 m */
} test_path_shape_t;

typedef struct {
    test_path_shape_t shape;
    double radius_m; /**< TEST_PATH_CIRCLE only */
} test_path_t;

typedef struct {
    double x, y, theta, kappa;
} test_path_sample_t;

test_path_sample_t test_path_at(const test_path_t *path, double u);

/** Sample points at u = u0 + i·du (i < n), adding N(0, noise_m) to x and y of each. */
void test_path_points(const test_path_t *path, double u0, double du, uint32_t n, double noise_m,
                      test_rng_t *rng, lat_traj_point_t *out);

/** Oracle for the nearest point: brute force over all n, float arithmetic, lowest index wins. */
uint32_t test_nearest_brute_force(const lat_traj_point_t *pts, uint32_t n, float x, float y);

void test_put_u16(uint8_t *p, uint32_t v);
void test_put_u32(uint8_t *p, uint32_t v);
void test_put_f32(uint8_t *p, float v);

#endif /* CORE_TEST_H */
