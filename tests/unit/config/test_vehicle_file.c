/* test_vehicle_file.c — cmocka tests of the vehicle-file parser (firmware/config/vehicle_file.h).
 * The oracle is the text itself: each test writes a file with a known defect (or none) and
 * checks the parse result or that the error names the key and the line. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "libc_fault.h"
#include "vehicle_file.h"
#include "vehicle_file_load.h"

/* A valid file, one key per line (line numbers below are 1-based indices into this). */
static const char *const BASE[] = {
    "# test vehicle",      /* 1 */
    "m = 1412",            /* 2 */
    "iz = 1536.7",         /* 3 */
    "a = 1.015",           /* 4 */
    "b = 1.895",           /* 5 */
    "cf = -110000",        /* 6 */
    "cr = -1.1e5",         /* 7 */
    "q = [1, 2.5, 0, 4]",  /* 8 */
    "r = 10",              /* 9 */
    "method = \"dare\"",   /* 10 */
    "ts = 0.01",           /* 11 */
    "v_min = 0.01",        /* 12 */
    "v_max = 50",          /* 13 */
    "grid = \"auto\"",     /* 14 */
    "max_steer = 0.6",     /* 15 */
    "max_steer_rate = 0.4",/* 16 */
    "preview_time = 0.0",  /* 17 */
    "theta_ref = \"apollo\"", /* 18 */
    "engage_speed = 0.3",  /* 19 */
    "actuator_delay = 0.03", /* 20 */
    "actuator_lag = 0.1",  /* 21 */
};
#define N_BASE (sizeof BASE / sizeof BASE[0])

static char text[4096];
static char err[256];
static vehicle_file_t vf;

/* BASE with line `line` (1-based; 0 = none) replaced by `repl` (NULL deletes it), plus `extra`. */
static const char *edited(unsigned line, const char *repl, const char *extra)
{
    text[0] = '\0';
    for (unsigned i = 0; i < N_BASE; i++) {
        const char *l = (i + 1u == line) ? repl : BASE[i];
        if (l != NULL) {
            strcat(text, l);
            strcat(text, "\n");
        }
    }
    if (extra != NULL) {
        strcat(text, extra);
    }
    return text;
}

/* exact float32 equality, bit for bit (the parser must round each value once, to nearest) */
static bool f32_is(float got, float want) { return memcmp(&got, &want, sizeof got) == 0; }

static bool parse(const char *t) { return vehicle_file_parse(t, strlen(t), "v.toml", &vf, err, sizeof err); }

static void expect_error(const char *t, const char *needle)
{
    assert_false(parse(t));
    if (strstr(err, needle) == NULL) {
        fail_msg("error \"%s\" lacks \"%s\"", err, needle);
    }
    assert_null(strchr(err, '\n'));
    /* a failed parse leaves nothing half-filled */
    assert_true(f32_is(vf.vehicle.m_kg, 0.0f) && f32_is(vf.r[0], 0.0f));
}

static void test_valid_file_parses_every_key(void **state)
{
    (void)state;
    assert_true(parse(edited(0, NULL, NULL)));
    assert_string_equal(err, "");
    assert_true(f32_is(vf.vehicle.m_kg, 1412.0f));
    assert_true(f32_is(vf.vehicle.iz_kg_m2, 1536.7f));
    assert_true(f32_is(vf.vehicle.a_m, 1.015f));
    assert_true(f32_is(vf.vehicle.b_m, 1.895f));
    assert_true(f32_is(vf.vehicle.cf_n_rad, -110000.0f));
    assert_true(f32_is(vf.vehicle.cr_n_rad, -110000.0f));
    assert_int_equal(vf.n_weights, 1);
    assert_true(f32_is(vf.weight_speeds_m_s[0], 0.0f));
    assert_true(f32_is(vf.q[0][0], 1.0f) && f32_is(vf.q[0][1], 2.5f) && f32_is(vf.q[0][2], 0.0f) &&
                f32_is(vf.q[0][3], 4.0f));
    assert_true(f32_is(vf.r[0], 10.0f) && f32_is(vf.r[1], 0.0f));
    assert_true(f32_is(vf.actuator_delay_s, 0.03f) && f32_is(vf.actuator_lag_s, 0.1f));
    assert_int_equal(vf.method, LAT_METHOD_DARE);
    assert_true(f32_is(vf.ts_s, 0.01f));
    assert_true(f32_is(vf.v_min_m_s, 0.01f) && f32_is(vf.v_max_m_s, 50.0f));
    assert_int_equal(vf.grid, VEHICLE_GRID_AUTO);
    assert_true(f32_is(vf.grid_step_m_s, 0.0f));
    assert_true(f32_is(vf.vehicle.max_steer_rad, 0.6f));
    assert_true(f32_is(vf.vehicle.max_steer_rate_rad_s, 0.4f));
    assert_true(f32_is(vf.vehicle.preview_time_s, 0.0f));
    assert_int_equal(vf.vehicle.theta_ref, LAT_THETA_REF_APOLLO);
    assert_true(f32_is(vf.vehicle.engage_speed_m_s, 0.3f));
    /* the optional keys take their documented defaults */
    assert_true(f32_is(vf.vehicle.max_feedback_lat_error_m, 0.3f));
    assert_true(f32_is(vf.min_delay_margin_s, 0.05f));
    assert_true(f32_is(vf.min_stiffness_factor_low, 0.7f) &&
                f32_is(vf.min_stiffness_factor_high, 1.4f));
    const vehicle_integration_t *g = &vf.integration;
    assert_true(f32_is(g->engage_blend_time_s, 1.0f) && f32_is(g->engage_max_lat_error_m, 1.0f));
    assert_true(f32_is(g->engage_max_heading_error_rad, 0.2f));
    assert_true(f32_is(g->driver_torque_threshold_nm, 1.5f));
    assert_true(f32_is(g->driver_override_time_s, 0.1f) && f32_is(g->driver_release_time_s, 1.0f));
    assert_true(f32_is(g->actuator_mismatch_tolerance_rad, 0.05f));
    assert_true(f32_is(g->actuator_mismatch_time_s, 0.3f));
    assert_true(f32_is(g->max_lat_accel_m_s2, 3.5886f) && f32_is(g->max_lat_jerk_m_s3, 5.0f));
}

/* Every optional key, given, lands in its field (distinct values so a swap shows). */
static void test_optional_keys_given(void **state)
{
    (void)state;
    assert_true(parse(edited(0, NULL,
                             "max_feedback_lat_error = 0.25\n"
                             "min_delay_margin = 0.07\n"
                             "min_stiffness_factor_range = [0.5, 2]\n"
                             "engage_blend_time = 1.5\n"
                             "engage_max_lat_error = 0.8\n"
                             "engage_max_heading_error = 0.15\n"
                             "driver_torque_threshold = 2.5\n"
                             "driver_override_time = 0.2\n"
                             "driver_release_time = 1.25\n"
                             "actuator_mismatch_tolerance = 0.04\n"
                             "actuator_mismatch_time = 0.35\n"
                             "max_lat_accel = 3.25\n"
                             "max_lat_jerk = 4.5\n")));
    assert_true(f32_is(vf.vehicle.max_feedback_lat_error_m, 0.25f));
    assert_true(f32_is(vf.min_delay_margin_s, 0.07f));
    assert_true(f32_is(vf.min_stiffness_factor_low, 0.5f) &&
                f32_is(vf.min_stiffness_factor_high, 2.0f));
    const vehicle_integration_t *g = &vf.integration;
    assert_true(f32_is(g->engage_blend_time_s, 1.5f) && f32_is(g->engage_max_lat_error_m, 0.8f));
    assert_true(f32_is(g->engage_max_heading_error_rad, 0.15f));
    assert_true(f32_is(g->driver_torque_threshold_nm, 2.5f));
    assert_true(f32_is(g->driver_override_time_s, 0.2f) && f32_is(g->driver_release_time_s, 1.25f));
    assert_true(f32_is(g->actuator_mismatch_tolerance_rad, 0.04f));
    assert_true(f32_is(g->actuator_mismatch_time_s, 0.35f));
    assert_true(f32_is(g->max_lat_accel_m_s2, 3.25f) && f32_is(g->max_lat_jerk_m_s3, 4.5f));
}

static void test_optional_key_ranges(void **state)
{
    (void)state;
    expect_error(edited(0, NULL, "max_feedback_lat_error = 0\n"),
                 "v.toml:22: key 'max_feedback_lat_error': must be > 0");
    expect_error(edited(0, NULL, "min_delay_margin = -0.01\n"), "v.toml:22: key 'min_delay_margin'");
    expect_error(edited(0, NULL, "min_stiffness_factor_range = [1.2, 1.4]\n"),
                 "v.toml:22: key 'min_stiffness_factor_range': must be [lo, hi] with lo <= 1 <= hi");
    expect_error(edited(0, NULL, "min_stiffness_factor_range = [0.7]\n"),
                 "v.toml:22: key 'min_stiffness_factor_range': expected exactly 2 numbers");
    expect_error(edited(0, NULL, "min_stiffness_factor_range = [0, 1.4]\n"),
                 "key 'min_stiffness_factor_range': must be in (0, 10]");
    expect_error(edited(0, NULL, "engage_blend_time = 11\n"), "key 'engage_blend_time': must be in [0, 10]");
    expect_error(edited(0, NULL, "engage_max_lat_error = 0\n"), "key 'engage_max_lat_error'");
    expect_error(edited(0, NULL, "engage_max_heading_error = 4\n"), "key 'engage_max_heading_error'");
    expect_error(edited(0, NULL, "driver_torque_threshold = -1\n"), "key 'driver_torque_threshold'");
    expect_error(edited(0, NULL, "driver_override_time = -1\n"), "key 'driver_override_time'");
    expect_error(edited(0, NULL, "driver_release_time = 20\n"), "key 'driver_release_time'");
    expect_error(edited(0, NULL, "actuator_mismatch_tolerance = 0\n"), "key 'actuator_mismatch_tolerance'");
    expect_error(edited(0, NULL, "actuator_mismatch_time = 0\n"), "key 'actuator_mismatch_time'");
    expect_error(edited(0, NULL, "max_lat_accel = 0\n"), "key 'max_lat_accel'");
    expect_error(edited(0, NULL, "max_lat_jerk = -5\n"), "key 'max_lat_jerk'");
}

static void test_actuator_keys(void **state)
{
    (void)state;
    expect_error(edited(20, "actuator_delay = -0.01", NULL),
                 "v.toml:20: key 'actuator_delay': must be in [0, 0.16]");
    expect_error(edited(20, "actuator_delay = 0.17", NULL), "v.toml:20: key 'actuator_delay'");
    expect_error(edited(21, "actuator_lag = 0", NULL),
                 "v.toml:21: key 'actuator_lag': must be in [0.00499999989, 2]");
    expect_error(edited(21, "actuator_lag = 2.5", NULL), "v.toml:21: key 'actuator_lag'");
    assert_true(parse(edited(20, "actuator_delay = 0", NULL)));
    assert_true(parse(edited(20, "actuator_delay = 0.16", NULL)));
    assert_true(parse(edited(21, "actuator_lag = 0.005", NULL)));
    /* 0.16 s at 5 ms is 32 periods: more history than the core keeps; at 10 ms, 16 fit */
    assert_true(parse(edited(11, "ts = 0.005", NULL)));
    char *d = strstr(text, "actuator_delay = 0.03");
    assert_non_null(d);
    memcpy(d, "actuator_delay = 0.16", 21);
    expect_error(text, "v.toml:20: key 'actuator_delay': 0.159999996 s is 32 periods of ts = "
                       "0.00499999989 s, more than the 16 the controller keeps");
    assert_true(parse(edited(10, "method = \"dare-actuator\"", NULL)));
    assert_int_equal(vf.method, LAT_METHOD_DARE_ACTUATOR);
}

static void test_weight_schedule(void **state)
{
    (void)state;
    /* one q row for all speeds, one r per speed */
    assert_true(parse(edited(9, "r = [0.1, 0.1, 0.2]", "weight_speeds = [0, 20, 50]\n")));
    assert_int_equal(vf.n_weights, 3);
    assert_true(f32_is(vf.weight_speeds_m_s[1], 20.0f) && f32_is(vf.weight_speeds_m_s[2], 50.0f));
    for (unsigned w = 0; w < 3; w++) {
        assert_true(f32_is(vf.q[w][1], 2.5f) && f32_is(vf.q[w][3], 4.0f));
    }
    assert_true(f32_is(vf.r[0], 0.1f) && f32_is(vf.r[2], 0.2f) && f32_is(vf.r[3], 0.0f));
    /* a q row per speed, one r for all */
    assert_true(parse(edited(8, "q = [[1, 0, 1, 0], [0.5, 0, 2, 0]]", "weight_speeds = [5, 30]\n")));
    assert_int_equal(vf.n_weights, 2);
    assert_true(f32_is(vf.q[0][0], 1.0f) && f32_is(vf.q[1][0], 0.5f) && f32_is(vf.q[1][2], 2.0f));
    assert_true(f32_is(vf.r[0], 10.0f) && f32_is(vf.r[1], 10.0f));
    assert_true(parse(edited(8, "q = [ [1, 0, 1, 0] ]", "weight_speeds = [5, 30]\n")));
    assert_true(f32_is(vf.q[1][2], 1.0f));
    /* the errors */
    expect_error(edited(8, "q = [[1, 0, 1, 0], [0.5, 0, 2, 0]]", NULL),
                 "v.toml:8: key 'q': one value per speed needs weight_speeds");
    expect_error(edited(9, "r = [1, 2]", NULL), "v.toml:9: key 'r': one value per speed needs weight_speeds");
    expect_error(edited(8, "q = [[1, 0, 1, 0], [0.5, 0, 2, 0]]", "weight_speeds = [5, 30, 40]\n"),
                 "v.toml:8: key 'q': expected 1 or 3 rows, one per weight speed (got 2)");
    expect_error(edited(9, "r = [1, 2]", "weight_speeds = [5, 30, 40]\n"),
                 "v.toml:9: key 'r': expected 1 or 3 numbers, one per weight speed (got 2)");
    expect_error(edited(0, NULL, "weight_speeds = [5, 5]\n"),
                 "v.toml:22: key 'weight_speeds': must be strictly increasing (element 2 is 5 after 5)");
    expect_error(edited(0, NULL, "weight_speeds = [0, 1, 2, 3, 4, 5, 6, 7, 8]\n"),
                 "v.toml:22: key 'weight_speeds': more than 8 numbers");
    expect_error(edited(0, NULL, "weight_speeds = [-1]\n"), "key 'weight_speeds': must be in [0, 100]");
    expect_error(edited(0, NULL, "weight_speeds = []\n"), "key 'weight_speeds': element 1: expected a number");
    expect_error(edited(8, "q = [[1, 0, 1, 0], [1, 0, 1]]", "weight_speeds = [5, 30]\n"),
                 "v.toml:8: key 'q': expected exactly 4 numbers in [ ] (got 3)");
    expect_error(edited(8, "q = [[1, 0, 1, 0] [1, 0, 1, 0]]", "weight_speeds = [5, 30]\n"),
                 "v.toml:8: key 'q': expected ',' or ']' after row 1");
    expect_error(edited(9, "r = [1, 0]", "weight_speeds = [5, 30]\n"), "v.toml:9: key 'r': must be > 0");
}

static void test_other_choices(void **state)
{
    (void)state;
    edited(18, "theta_ref = \"seed\"", NULL);
    /* edited() changes one line: change method by hand */
    char *m = strstr(text, "method = \"dare\"");
    assert_non_null(m);
    memcpy(m, "method = \"care\"", strlen("method = \"care\""));
    assert_true(parse(text));
    assert_int_equal(vf.method, LAT_METHOD_CARE);
    assert_int_equal(vf.vehicle.theta_ref, LAT_THETA_REF_SEED);
}

static void test_comments_blank_lines_crlf_tabs(void **state)
{
    (void)state;
    const char *t = "\r\n# header\r\n\t\r\n";
    strcpy(text, t);
    for (unsigned i = 0; i < N_BASE; i++) {
        strcat(text, "  ");
        strcat(text, BASE[i]);
        strcat(text, "\t# trailing comment\r\n");
    }
    assert_true(vehicle_file_parse(text, strlen(text), "v.toml", &vf, err, sizeof err));
    assert_true(f32_is(vf.vehicle.engage_speed_m_s, 0.3f));
    /* no final newline is fine too */
    edited(0, NULL, "# last line without newline");
    assert_true(parse(text));
}

static void test_every_missing_key_is_named(void **state)
{
    (void)state;
    for (unsigned line = 2; line <= N_BASE; line++) {
        char key[32];
        const size_t n = strcspn(BASE[line - 1u], " ");
        memcpy(key, BASE[line - 1u], n);
        key[n] = '\0';
        char needle[64];
        snprintf(needle, sizeof needle, "v.toml: missing key '%s'", key);
        expect_error(edited(line, NULL, NULL), needle);
    }
}

static void test_unknown_and_duplicate_keys(void **state)
{
    (void)state;
    expect_error(edited(0, NULL, "Iz = 3\n"), "v.toml:22: unknown key 'Iz'");
    expect_error(edited(0, NULL, "wheelbase = 2.9\n"), "v.toml:22: unknown key 'wheelbase'");
    expect_error(edited(0, NULL, "m = 1500\n"), "v.toml:22: key 'm': duplicate (first set on line 2)");
    expect_error(edited(0, NULL, "[vehicle]\n"), "v.toml:22: expected 'key = value'");
}

static void test_ranges_name_key_and_line(void **state)
{
    (void)state;
    expect_error(edited(4, "a = 0", NULL), "v.toml:4: key 'a': must be > 0 (got 0)");
    expect_error(edited(5, "b = -1.9", NULL), "v.toml:5: key 'b': must be > 0");
    expect_error(edited(6, "cf = 110000", NULL), "v.toml:6: key 'cf': must be < 0 (got 110000)");
    expect_error(edited(7, "cr = 0", NULL), "v.toml:7: key 'cr': must be < 0");
    expect_error(edited(7, "cr = -0", NULL), "v.toml:7: key 'cr': must be < 0");
    expect_error(edited(2, "m = 0", NULL), "v.toml:2: key 'm'");
    expect_error(edited(3, "iz = -5", NULL), "v.toml:3: key 'iz'");
    expect_error(edited(8, "q = [1, 1, -1, 1]", NULL), "v.toml:8: key 'q': must be >= 0 (got -1)");
    expect_error(edited(9, "r = 0", NULL), "v.toml:9: key 'r': must be > 0");
    expect_error(edited(9, "r = 1e-60", NULL), "v.toml:9: key 'r': must be > 0");
    expect_error(edited(11, "ts = 0", NULL), "v.toml:11: key 'ts': must be in (0, 1]");
    expect_error(edited(11, "ts = 1.5", NULL), "v.toml:11: key 'ts'");
    expect_error(edited(12, "v_min = 0", NULL), "v.toml:12: key 'v_min'");
    expect_error(edited(13, "v_max = 0.005", NULL), "v.toml:13: key 'v_max': must be > v_min");
    expect_error(edited(13, "v_max = 150", NULL), "v.toml:13: key 'v_max': must be in (0, 100]");
    expect_error(edited(15, "max_steer = 2", NULL), "v.toml:15: key 'max_steer'");
    expect_error(edited(16, "max_steer_rate = 0", NULL), "v.toml:16: key 'max_steer_rate'");
    expect_error(edited(17, "preview_time = -0.1", NULL), "v.toml:17: key 'preview_time'");
    expect_error(edited(19, "engage_speed = 0.001", NULL),
                 "v.toml:19: key 'engage_speed': must be in [v_min, v_max]");
    expect_error(edited(19, "engage_speed = 60", NULL), "v.toml:19: key 'engage_speed'");
    expect_error(edited(6, "cf = -1e39", NULL), "v.toml:6: key 'cf'"); /* beyond float32 */
    /* beyond double: strtod's ERANGE. An overflow is no number at all; an underflow reads as
     * 0, which the key's own range then judges */
    expect_error(edited(6, "cf = -1e400", NULL), "v.toml:6: key 'cf'");
    expect_error(edited(4, "a = 1e-400", NULL), "v.toml:4: key 'a': must be > 0 (got 0)");
    assert_true(parse(edited(17, "preview_time = 1e-400", NULL)));
    assert_true(f32_is(vf.vehicle.preview_time_s, 0.0f));
    /* edges that are allowed */
    assert_true(parse(edited(17, "preview_time = 5", NULL)));
    assert_true(parse(edited(11, "ts = 1", NULL)));
    assert_true(parse(edited(19, "engage_speed = 0.01", NULL)));
}

static void test_bad_syntax(void **state)
{
    (void)state;
    static const char *const bad_numbers[] = {"1.", ".5", "inf", "nan", "0x10", "1e", "--1",
                                              "1_000", "\"1\"", "", "1.2.3", "true"};
    for (size_t i = 0; i < sizeof bad_numbers / sizeof bad_numbers[0]; i++) {
        char line[64];
        snprintf(line, sizeof line, "r = %s", bad_numbers[i]);
        assert_false(parse(edited(9, line, NULL)));
        if (strstr(err, "v.toml:9: key 'r'") == NULL) {
            fail_msg("'%s' gave \"%s\"", line, err);
        }
    }
    expect_error(edited(9, "r 10", NULL), "v.toml:9: key 'r': expected '='");
    expect_error(edited(9, "r = 10 20", NULL), "v.toml:9: key 'r': unexpected text after the value");
    expect_error(edited(10, "method = care", NULL),
                 "v.toml:10: key 'method': expected \"care\", \"dare\" or \"dare-actuator\"");
    expect_error(edited(10, "method = \"care", NULL), "v.toml:10: key 'method'");
    expect_error(edited(10, "method = \"lqr\"", NULL), "(got \"lqr\")");
    expect_error(edited(10, "method = \"ca\\re\"", NULL), "v.toml:10: key 'method'");
    expect_error(edited(10, "method = 1", NULL), "v.toml:10: key 'method'");
    expect_error(edited(8, "q = [1, 1, 1]", NULL), "v.toml:8: key 'q': expected exactly 4 numbers");
    expect_error(edited(8, "q = [1, 1, 1, 1, 1]", NULL), "v.toml:8: key 'q': more than 4 numbers");
    expect_error(edited(8, "q = 1", NULL), "v.toml:8: key 'q': expected [n, ...]");
    expect_error(edited(8, "q = [1, x, 1, 1]", NULL), "v.toml:8: key 'q': element 2");
    expect_error(edited(8, "q = [1, 1, 1, 1", NULL), "v.toml:8: key 'q'");
    assert_true(parse(edited(8, "q = [ 1 ,2,3 , 4 ]  # spaced", NULL)));
    const char nul[] = "m = 1412\n\0";
    assert_false(vehicle_file_parse(nul, sizeof nul - 1u, "v.toml", &vf, err, sizeof err));
    assert_non_null(strstr(err, "v.toml:2: NUL byte"));
}

static void test_grammar_edges(void **state)
{
    (void)state;
    /* signs and exponents in every spelling the grammar allows */
    assert_true(parse(edited(2, "m = +1412", NULL)));
    assert_true(f32_is(vf.vehicle.m_kg, 1412.0f));
    assert_true(parse(edited(7, "cr = -1.1E+5", NULL)));
    assert_true(f32_is(vf.vehicle.cr_n_rad, -110000.0f));
    assert_true(parse(edited(7, "cr = -11E4", NULL)));
    assert_true(f32_is(vf.vehicle.cr_n_rad, -110000.0f));
    /* a number strtod makes infinite is no number; one beyond float32 is out of range */
    expect_error(edited(6, "cf = -1e400", NULL), "v.toml:6: key 'cf': expected a number");
    expect_error(edited(2, "m = 1e39", NULL), "v.toml:2: key 'm': must be > 0 (got 1e+39)");
    expect_error(edited(2, "m = x", NULL), "v.toml:2: key 'm': expected a number");
    /* a number token of 40 characters or more is refused, not cut */
    expect_error(edited(9, "r = 1.000000000000000000000000000000000000001", NULL),
                 "v.toml:9: key 'r': expected a number");
    assert_true(parse(edited(9, "r = 1.00000000000000000000000000000000001", NULL))); /* 39 */
    /* a key alone, an '=' without a value, an opened list or string without the rest */
    expect_error(edited(2, "m", NULL), "v.toml:2: key 'm': expected '=' after the key");
    expect_error(edited(8, "q =", NULL), "v.toml:8: key 'q': expected [n, ...]");
    expect_error(edited(8, "q = [", NULL), "v.toml:8: key 'q': element 1: expected a number");
    expect_error(edited(8, "q = [[1, 0, 1, 0]", "weight_speeds = [5, 30]\n"),
                 "v.toml:8: key 'q': expected ',' or ']' after row 1");
    expect_error(edited(8, "q = [1, 1, 1, 1 1]", NULL),
                 "v.toml:8: key 'q': expected ',' or ']' after element 4");
    expect_error(edited(10, "method =", NULL), "v.toml:10: key 'method': expected \"care\"");
    /* a control character inside a string ends nothing: the string is refused */
    expect_error(edited(10, "method = \"ca\x01re\"", NULL), "v.toml:10: key 'method'");
    /* a wrong choice of a two-choice key lists the two */
    expect_error(edited(14, "grid = \"fine\"", NULL),
                 "v.toml:14: key 'grid': expected \"auto\" or \"uniform\" (got \"fine\")");
    /* long wrong values and keys are quoted to their first 32 characters */
    expect_error(edited(10, "method = \"dare-actuator-with-a-very-long-name-indeed\"", NULL),
                 "(got \"dare-actuator-with-a-very-long-n\")");
    expect_error(edited(0, NULL, "a_key_that_is_far_longer_than_any_real_one = 1\n"),
                 "v.toml:22: unknown key 'a_key_that_is_far_longer_than_an' (");
    /* digits, '-' and the characters around the letter ranges in a key */
    expect_error(edited(0, NULL, "x9-y = 1\n"), "v.toml:22: unknown key 'x9-y'");
    expect_error(edited(0, NULL, "m~ = 1\n"), "v.toml:22: key 'm': duplicate");
    expect_error(edited(0, NULL, "@ = 1\n"), "v.toml:22: expected 'key = value'");
    /* more rows of q than weight speeds can ever be */
    expect_error(edited(8, "q = [[1, 0, 1, 0], [1, 0, 1, 0], [1, 0, 1, 0], [1, 0, 1, 0], "
                           "[1, 0, 1, 0], [1, 0, 1, 0], [1, 0, 1, 0], [1, 0, 1, 0], [1, 0, 1, 0]]",
                        NULL),
                 "v.toml:8: key 'q': more than 8 rows");
    /* min_stiffness_factor_range must hold 1 from either side */
    expect_error(edited(0, NULL, "min_stiffness_factor_range = [1.2, 1.4]\n"),
                 "v.toml:22: key 'min_stiffness_factor_range': must be [lo, hi] with lo <= 1 <= hi "
                 "(got [1.20000005, 1.39999998])");
    expect_error(edited(0, NULL, "min_stiffness_factor_range = [0.5, 0.9]\n"),
                 "key 'min_stiffness_factor_range': must be [lo, hi]");
    /* an error buffer of length 0 is never written */
    char none[4] = {'x', 'x', 'x', 'x'};
    const char *t = edited(6, "cf = 110000", NULL);
    assert_false(vehicle_file_parse(t, strlen(t), "v.toml", &vf, none, 0));
    assert_int_equal(none[0], 'x');
}

static void test_grid_settings(void **state)
{
    (void)state;
    expect_error(edited(14, "grid = \"uniform\"", NULL),
                 "v.toml: missing key 'grid_step' (required with grid = \"uniform\")");
    expect_error(edited(0, NULL, "grid_step = 0.01\n"),
                 "v.toml:22: key 'grid_step': only allowed with grid = \"uniform\"");
    assert_true(parse(edited(14, "grid = \"uniform\"", "grid_step = 0.01\n")));
    assert_int_equal(vf.grid, VEHICLE_GRID_UNIFORM);
    assert_true(f32_is(vf.grid_step_m_s, 0.01f));
    expect_error(edited(14, "grid = \"uniform\"", "grid_step = 0.03\n"),
                 "v.toml:22: key 'grid_step': must divide");
    expect_error(edited(14, "grid = \"uniform\"", "grid_step = 100\n"), "key 'grid_step'");
    expect_error(edited(14, "grid = \"uniform\"", "grid_step = 0\n"), "key 'grid_step': must be > 0");
}

static void test_error_buffer_is_bounded(void **state)
{
    (void)state;
    char small[12];
    memset(small, 'x', sizeof small);
    const char *t = edited(6, "cf = 110000", NULL);
    assert_false(vehicle_file_parse(t, strlen(t), "v.toml", &vf, small, sizeof small));
    assert_int_equal(strlen(small), sizeof small - 1u);
    assert_false(vehicle_file_parse(t, strlen(t), "v.toml", &vf, NULL, 0));
}

static void test_load_committed_sedan_and_missing_file(void **state)
{
    (void)state;
    /* tables/sedan.toml must hold the default vehicle (run from the repository root) */
    assert_true(vehicle_file_load("tables/sedan.toml", &vf, err, sizeof err));
    assert_true(f32_is(vf.vehicle.m_kg, 1412.0f) && f32_is(vf.vehicle.iz_kg_m2, 1536.7f));
    assert_true(f32_is(vf.vehicle.a_m, 1.015f) && f32_is(vf.vehicle.b_m, 1.895f));
    assert_true(f32_is(vf.vehicle.cf_n_rad, -110000.0f) && f32_is(vf.vehicle.cr_n_rad, -110000.0f));
    assert_true(f32_is(vf.v_min_m_s, 0.01f) && f32_is(vf.v_max_m_s, 50.0f));
    assert_false(vehicle_file_load("tables/no-such-file.toml", &vf, err, sizeof err));
    assert_non_null(strstr(err, "tables/no-such-file.toml: cannot open"));
}

/* A file of `bytes` bytes in a fresh temporary folder: comment lines, no key (the parser says
 * what is missing; the loader's own errors are about the file). The caller removes both. */
static const char *comment_file(char *dir, size_t dir_len, size_t bytes)
{
    (void)snprintf(dir, dir_len, "/tmp/test_vehicle_file.XXXXXX");
    assert_non_null(mkdtemp(dir));
    static char path[128];
    (void)snprintf(path, sizeof path, "%s/v.toml", dir);
    FILE *const f = fopen(path, "wb");
    assert_non_null(f);
    for (size_t i = 0; i < bytes; i++) {
        assert_int_equal(fputc(i % 64u == 63u ? '\n' : '#', f), i % 64u == 63u ? '\n' : '#');
    }
    assert_int_equal(fclose(f), 0);
    return path;
}

static void remove_file_and_dir(const char *path, const char *dir)
{
    assert_int_equal(unlink(path), 0);
    assert_int_equal(rmdir(dir), 0);
}

static void expect_load_error(const char *path, const char *needle)
{
    assert_false(vehicle_file_load(path, &vf, err, sizeof err));
    if (strstr(err, needle) == NULL || strncmp(err, path, strlen(path)) != 0) {
        fail_msg("error \"%s\" lacks \"%s: ... %s\"", err, path, needle);
    }
    assert_true(f32_is(vf.vehicle.m_kg, 0.0f)); /* nothing half-filled */
    /* the same failure with no room for a message: refused alike, nothing written */
    assert_false(vehicle_file_load(path, &vf, NULL, 0));
}

static void test_load_refuses_what_is_not_a_readable_file_of_the_right_size(void **state)
{
    (void)state;
    char dir[64];
    const char *path = comment_file(dir, sizeof dir, VEHICLE_FILE_MAX_BYTES + 1u);
    expect_load_error(path, "larger than 65536 bytes");
    remove_file_and_dir(path, dir);

    /* exactly the limit is read and parsed: the error is the parser's, about the keys */
    path = comment_file(dir, sizeof dir, VEHICLE_FILE_MAX_BYTES);
    expect_load_error(path, "missing key");
    assert_null(strstr(err, "larger than"));

    /* a folder opens (fopen only opens) but does not read */
    expect_load_error(dir, strerror(EISDIR));
    assert_non_null(strstr(err, "cannot read"));

    expect_load_error("tables/no-such-file.toml", strerror(ENOENT));

    /* the read buffer cannot be allocated: refused, the file closed (ASan: nothing leaks) */
    libc_fault_arm(LIBC_FAULT_ALLOC, 0, ENOMEM);
    assert_false(vehicle_file_load(path, &vf, err, sizeof err));
    assert_false(libc_fault_pending(LIBC_FAULT_ALLOC));
    char want[160];
    (void)snprintf(want, sizeof want, "%s: out of memory", path);
    assert_string_equal(err, want);
    libc_fault_arm(LIBC_FAULT_ALLOC, 0, ENOMEM);
    assert_false(vehicle_file_load(path, &vf, NULL, 0));
    assert_false(libc_fault_pending(LIBC_FAULT_ALLOC));
    remove_file_and_dir(path, dir);
}

static lat_table_t table_for(const vehicle_file_t *v)
{
    lat_table_t t;
    memset(&t, 0, sizeof t);
    t.params = (lat_table_params_t){
        .a_m = v->vehicle.a_m, .b_m = v->vehicle.b_m, .cf_n_rad = v->vehicle.cf_n_rad,
        .cr_n_rad = v->vehicle.cr_n_rad, .m_kg = v->vehicle.m_kg, .iz_kg_m2 = v->vehicle.iz_kg_m2,
        .ts_s = v->ts_s, .method = v->method, .actuator_delay_s = v->actuator_delay_s,
        .actuator_lag_s = v->actuator_lag_s, .n_weights = v->n_weights,
    };
    memcpy(t.params.weight_speeds_m_s, v->weight_speeds_m_s, sizeof t.params.weight_speeds_m_s);
    memcpy(t.params.q, v->q, sizeof t.params.q);
    memcpy(t.params.r, v->r, sizeof t.params.r);
    t.v_min_m_s = v->v_min_m_s;
    t.v_max_m_s = v->v_max_m_s;
    return t;
}

static void test_matches_table(void **state)
{
    (void)state;
    assert_true(parse(edited(0, NULL, NULL)));
    char why[128];
    lat_table_t t = table_for(&vf);
    assert_true(vehicle_file_matches_table(&vf, &t, why, sizeof why));
    assert_string_equal(why, "");

    t.params.cf_n_rad = -100000.0f;
    assert_false(vehicle_file_matches_table(&vf, &t, why, sizeof why));
    assert_string_equal(why, "cf: table -100000, vehicle file -110000");

    t = table_for(&vf);
    t.params.q[0][2] = 0.5f;
    assert_false(vehicle_file_matches_table(&vf, &t, why, sizeof why));
    assert_string_equal(why, "q[1][3]: table 0.5, vehicle file 0");

    t = table_for(&vf);
    t.params.method = LAT_METHOD_CARE;
    assert_false(vehicle_file_matches_table(&vf, &t, why, sizeof why));
    assert_string_equal(why, "method: table care, vehicle file dare");

    t = table_for(&vf);
    t.v_max_m_s = 40.0f;
    assert_false(vehicle_file_matches_table(&vf, &t, why, sizeof why));
    assert_non_null(strstr(why, "v_max"));

    t = table_for(&vf);
    t.params.actuator_delay_s = 0.04f;
    assert_false(vehicle_file_matches_table(&vf, &t, why, sizeof why));
    assert_string_equal(why, "actuator_delay: table 0.0399999991, vehicle file 0.0299999993");

    t = table_for(&vf);
    t.params.actuator_lag_s = 0.2f;
    assert_false(vehicle_file_matches_table(&vf, &t, why, sizeof why));
    assert_non_null(strstr(why, "actuator_lag: table 0.2"));

    /* the weight schedule: row count, speeds, q rows and r, bit for bit */
    assert_true(parse(edited(9, "r = [0.1, 0.1, 0.2]", "weight_speeds = [0, 20, 50]\n")));
    t = table_for(&vf);
    assert_true(vehicle_file_matches_table(&vf, &t, why, sizeof why));
    t.params.n_weights = 2;
    assert_false(vehicle_file_matches_table(&vf, &t, why, sizeof why));
    assert_string_equal(why, "weight rows: table 2, vehicle file 3");
    t = table_for(&vf);
    t.params.weight_speeds_m_s[1] = 25.0f;
    assert_false(vehicle_file_matches_table(&vf, &t, why, sizeof why));
    assert_string_equal(why, "weight_speeds[2]: table 25, vehicle file 20");
    t = table_for(&vf);
    t.params.r[2] = nextafterf(0.2f, 1.0f);
    assert_false(vehicle_file_matches_table(&vf, &t, why, sizeof why));
    assert_non_null(strstr(why, "r[3]: table"));
    t = table_for(&vf);
    t.params.q[2][3] = 1.0f;
    assert_false(vehicle_file_matches_table(&vf, &t, why, sizeof why));
    assert_string_equal(why, "q[3][4]: table 1, vehicle file 4");

    /* the limits, preview and app figures are the controller's, not the table's */
    t = table_for(&vf);
    vf.vehicle.max_steer_rad = 0.5f;
    vf.vehicle.max_feedback_lat_error_m = 0.1f;
    vf.integration.max_lat_accel_m_s2 = 2.0f;
    assert_true(vehicle_file_matches_table(&vf, &t, why, sizeof why));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_valid_file_parses_every_key),
        cmocka_unit_test(test_optional_keys_given),
        cmocka_unit_test(test_optional_key_ranges),
        cmocka_unit_test(test_actuator_keys),
        cmocka_unit_test(test_weight_schedule),
        cmocka_unit_test(test_other_choices),
        cmocka_unit_test(test_comments_blank_lines_crlf_tabs),
        cmocka_unit_test(test_every_missing_key_is_named),
        cmocka_unit_test(test_unknown_and_duplicate_keys),
        cmocka_unit_test(test_ranges_name_key_and_line),
        cmocka_unit_test(test_bad_syntax),
        cmocka_unit_test(test_grammar_edges),
        cmocka_unit_test(test_grid_settings),
        cmocka_unit_test(test_error_buffer_is_bounded),
        cmocka_unit_test(test_load_committed_sedan_and_missing_file),
        cmocka_unit_test(test_load_refuses_what_is_not_a_readable_file_of_the_right_size),
        cmocka_unit_test(test_matches_table),
    };
    return cmocka_run_group_tests_name("vehicle_file", tests, NULL, NULL);
}
