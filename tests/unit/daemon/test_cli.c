/*
 * test_cli.c — latctld's command line (platform/linux/daemon/cli.h): every option taken into the
 * config, every malformed one refused with one line naming the option and the value, then the
 * usage; --help and --version on `out`. The expected texts are written out here, not taken from
 * cli.c. (tests/python/test_latctld_cli.py runs the binary for the exit codes.)
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "cli.h"

/** One parse with `out` and `err` captured in memory. */
typedef struct {
    daemon_cli_result_t result;
    daemon_config_t cfg;
    char *out;
    char *err;
} parse_t;

static parse_t parse(int argc, const char *const *args)
{
    char *argv[32];
    assert_true(argc < 32);
    argv[0] = (char *)"latctld";
    for (int i = 0; i < argc; i++) {
        argv[i + 1] = (char *)args[i];
    }
    argv[argc + 1] = NULL;
    parse_t p;
    memset(&p, 0, sizeof p);
    size_t out_len = 0, err_len = 0;
    FILE *out = open_memstream(&p.out, &out_len);
    FILE *err = open_memstream(&p.err, &err_len);
    assert_non_null(out);
    assert_non_null(err);
    p.result = cli_parse(argc + 1, argv, &p.cfg, out, err);
    assert_int_equal(fclose(out), 0);
    assert_int_equal(fclose(err), 0);
    return p;
}

static void parse_free(parse_t *p)
{
    free(p->out);
    free(p->err);
}

#define PARSE(...)                                                                   \
    parse((int)(sizeof((const char *[]){__VA_ARGS__}) / sizeof(const char *)),       \
          (const char *const[]){__VA_ARGS__})

static const char USAGE_FIRST[] = "usage: latctld [--can IFACE]";

/** A usage error: CLI_USAGE, nothing on out, `line` then the usage on err. */
static void expect_usage_error(parse_t p, const char *line)
{
    assert_int_equal(p.result, CLI_USAGE);
    assert_string_equal(p.out, "");
    const size_t n = strlen(line);
    assert_true(strlen(p.err) > n);
    if (strncmp(p.err, line, n) != 0 || p.err[n] != '\n') {
        fail_msg("stderr %s\nexpected first line %s", p.err, line);
    }
    assert_memory_equal(p.err + n + 1, USAGE_FIRST, sizeof USAGE_FIRST - 1);
    parse_free(&p);
}

static void test_no_arguments_give_the_documented_defaults(void **state)
{
    (void)state;
    parse_t p = parse(0, NULL);
    assert_int_equal(p.result, CLI_RUN);
    assert_string_equal(p.out, "");
    assert_string_equal(p.err, "");
    assert_string_equal(p.cfg.can_iface, "vcan0");
    assert_string_equal(p.cfg.vehicle_path, "tables/sedan.toml");
    assert_string_equal(p.cfg.table_path, "tables/sedan.bin");
    assert_string_equal(p.cfg.traj_name, "/latctl_traj");
    assert_int_equal(p.cfg.rate_hz, 100);
    assert_int_equal(p.cfg.trigger, TRIGGER_TIMER);
    assert_null(p.cfg.trace_path);
    assert_null(p.cfg.lcm_url);
    assert_int_equal(p.cfg.traj_stale_ms, 1000);
    assert_int_equal(p.cfg.engage_hold_ms, 500);
    assert_true(p.cfg.realtime);
    assert_int_equal(p.cfg.rt_priority, 50);
    assert_int_equal(daemon_config_cycle_ns(&p.cfg), 10000000);
    parse_free(&p);
}

static void test_every_option_is_taken(void **state)
{
    (void)state;
    parse_t p = PARSE("--can", "can1", "--vehicle", "v.toml", "--table", "builtin", "--traj",
                      "planner", "--rate", "1000", "--trigger", "frame", "--trace", "t.csv",
                      "--lcm", "udpm://239.255.76.67:7667?ttl=0", "--traj-stale-ms", "0",
                      "--engage-hold-ms", "60000", "--no-rt", "--rt-priority", "99");
    assert_int_equal(p.result, CLI_RUN);
    assert_string_equal(p.err, "");
    assert_string_equal(p.cfg.can_iface, "can1");
    assert_string_equal(p.cfg.vehicle_path, "v.toml");
    assert_string_equal(p.cfg.table_path, "builtin");
    assert_string_equal(p.cfg.traj_name, "/planner"); /* the leading '/' is added */
    assert_int_equal(p.cfg.rate_hz, 1000);
    assert_int_equal(p.cfg.trigger, TRIGGER_FRAME);
    assert_string_equal(p.cfg.trace_path, "t.csv");
    assert_string_equal(p.cfg.lcm_url, "udpm://239.255.76.67:7667?ttl=0");
    assert_int_equal(p.cfg.traj_stale_ms, 0);
    assert_int_equal(p.cfg.engage_hold_ms, 60000);
    assert_false(p.cfg.realtime);
    assert_int_equal(p.cfg.rt_priority, 99);
    assert_int_equal(daemon_config_cycle_ns(&p.cfg), 1000000);
    parse_free(&p);
    /* the other ends of the ranges, and a name given with its '/' */
    p = PARSE("--rate", "1", "--trigger", "timer", "--traj", "/x", "--traj-stale-ms", "3600000",
              "--engage-hold-ms", "0", "--rt-priority", "1");
    assert_int_equal(p.result, CLI_RUN);
    assert_int_equal(p.cfg.rate_hz, 1);
    assert_int_equal(p.cfg.trigger, TRIGGER_TIMER);
    assert_string_equal(p.cfg.traj_name, "/x");
    assert_int_equal(p.cfg.traj_stale_ms, 3600000);
    assert_int_equal(p.cfg.engage_hold_ms, 0);
    assert_int_equal(p.cfg.rt_priority, 1);
    assert_int_equal(daemon_config_cycle_ns(&p.cfg), 1000000000);
    parse_free(&p);
}

static void test_cycle_time_rounds_to_the_nearest_ns(void **state)
{
    (void)state;
    daemon_config_t cfg = {.rate_hz = 3};   /* 333333333.33 ns */
    assert_int_equal(daemon_config_cycle_ns(&cfg), 333333333);
    cfg.rate_hz = 7;                        /* 142857142.86 ns */
    assert_int_equal(daemon_config_cycle_ns(&cfg), 142857143);
}

static void test_bad_interface_names(void **state)
{
    (void)state;
    expect_usage_error(PARSE("--can", ""), "latctld: --can: bad interface name ''");
    /* IFNAMSIZ is 16 with the NUL: 15 characters fit, 16 do not */
    parse_t p = PARSE("--can", "abcdefghijklmno");
    assert_int_equal(p.result, CLI_RUN);
    assert_string_equal(p.cfg.can_iface, "abcdefghijklmno");
    parse_free(&p);
    expect_usage_error(PARSE("--can", "abcdefghijklmnop"),
                       "latctld: --can: bad interface name 'abcdefghijklmnop'");
}

static void test_bad_trajectory_names(void **state)
{
    (void)state;
    expect_usage_error(PARSE("--traj", ""),
                       "latctld: --traj: bad shm name '' (one name, no '/' inside)");
    expect_usage_error(PARSE("--traj", "/a/b"),
                       "latctld: --traj: bad shm name '/a/b' (one name, no '/' inside)");
    /* traj_name holds 255 characters and the NUL: 254 after the added '/' fit, 255 do not */
    char name[300];
    memset(name, 'n', sizeof name);
    name[254] = '\0';
    parse_t p = PARSE("--traj", name);
    assert_int_equal(p.result, CLI_RUN);
    assert_int_equal(strlen(p.cfg.traj_name), 255);
    parse_free(&p);
    name[254] = 'n';
    name[255] = '\0';
    char line[400];
    snprintf(line, sizeof line, "latctld: --traj: bad shm name '%s' (one name, no '/' inside)",
             name);
    expect_usage_error(PARSE("--traj", name), line);
}

static void test_numbers_out_of_range_or_malformed(void **state)
{
    (void)state;
    expect_usage_error(PARSE("--rate", "1001"),
                       "latctld: --rate: '1001' is not an integer 1..1000 Hz");
    expect_usage_error(PARSE("--rate", "-5"), "latctld: --rate: '-5' is not an integer 1..1000 Hz");
    expect_usage_error(PARSE("--rate", " 5"), "latctld: --rate: ' 5' is not an integer 1..1000 Hz");
    expect_usage_error(PARSE("--rate", ""), "latctld: --rate: '' is not an integer 1..1000 Hz");
    /* beyond unsigned long: strtoul's ERANGE */
    expect_usage_error(PARSE("--rate", "99999999999999999999999"),
                       "latctld: --rate: '99999999999999999999999' is not an integer 1..1000 Hz");
    expect_usage_error(PARSE("--traj-stale-ms", "3600001"),
                       "latctld: --traj-stale-ms: '3600001' is not 0..3600000");
    expect_usage_error(PARSE("--traj-stale-ms", "1s"),
                       "latctld: --traj-stale-ms: '1s' is not 0..3600000");
    expect_usage_error(PARSE("--engage-hold-ms", "60001"),
                       "latctld: --engage-hold-ms: '60001' is not 0..60000");
    expect_usage_error(PARSE("--engage-hold-ms", "+5"),
                       "latctld: --engage-hold-ms: '+5' is not 0..60000");
    expect_usage_error(PARSE("--rt-priority", "0"), "latctld: --rt-priority: '0' is not 1..99");
    expect_usage_error(PARSE("--rt-priority", "100"), "latctld: --rt-priority: '100' is not 1..99");
}

static void test_other_usage_errors(void **state)
{
    (void)state;
    expect_usage_error(PARSE("--trigger", "tick"),
                       "latctld: --trigger: 'tick' is neither timer nor frame");
    expect_usage_error(PARSE("--lcm", ""), "latctld: --lcm: empty provider URL");
    expect_usage_error(PARSE("--bogus"), "latctld: unknown option '--bogus'");
    expect_usage_error(PARSE("-x"), "latctld: unknown option '-x'");
    expect_usage_error(PARSE("--no-rt=1"), "latctld: unknown option '--no-rt=1'");
    expect_usage_error(PARSE("--table"), "latctld: option '--table' needs an argument");
    expect_usage_error(PARSE("--no-rt", "a", "b"), "latctld: unexpected argument 'a'");
    /* the first bad option is the one named; later ones are not looked at */
    expect_usage_error(PARSE("--rate", "0", "--bogus"),
                       "latctld: --rate: '0' is not an integer 1..1000 Hz");
}

static void test_help_and_version_go_to_out(void **state)
{
    (void)state;
    parse_t p = PARSE("--help");
    assert_int_equal(p.result, CLI_DONE);
    assert_string_equal(p.err, "");
    assert_memory_equal(p.out, USAGE_FIRST, sizeof USAGE_FIRST - 1);
    assert_non_null(strstr(p.out, "exit status: 0 stopped by SIGINT/SIGTERM"));
    parse_free(&p);
    p = PARSE("-h", "--bogus"); /* the short form, and it stops before the bad option */
    assert_int_equal(p.result, CLI_DONE);
    assert_string_equal(p.err, "");
    assert_memory_equal(p.out, USAGE_FIRST, sizeof USAGE_FIRST - 1);
    parse_free(&p);
    p = PARSE("--version");
    assert_int_equal(p.result, CLI_DONE);
    assert_string_equal(p.out, "latctld " LATCTLD_VERSION "\n");
    assert_string_equal(p.err, "");
    parse_free(&p);
}

static void test_a_second_parse_starts_from_the_defaults(void **state)
{
    (void)state;
    parse_t p = PARSE("--rate", "50", "--no-rt");
    assert_int_equal(p.result, CLI_RUN);
    parse_free(&p);
    p = PARSE("--trace", "x.csv");
    assert_int_equal(p.result, CLI_RUN);
    assert_int_equal(p.cfg.rate_hz, 100);
    assert_true(p.cfg.realtime);
    assert_string_equal(p.cfg.trace_path, "x.csv");
    parse_free(&p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_no_arguments_give_the_documented_defaults),
        cmocka_unit_test(test_every_option_is_taken),
        cmocka_unit_test(test_cycle_time_rounds_to_the_nearest_ns),
        cmocka_unit_test(test_bad_interface_names),
        cmocka_unit_test(test_bad_trajectory_names),
        cmocka_unit_test(test_numbers_out_of_range_or_malformed),
        cmocka_unit_test(test_other_usage_errors),
        cmocka_unit_test(test_help_and_version_go_to_out),
        cmocka_unit_test(test_a_second_parse_starts_from_the_defaults),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
