/* test_vehicle.c — lat_vehicle_valid: the sedan passes, each field out of its range fails. */
#include "core_test.h"

#include <stddef.h>

#include "lat_vehicle.h"

typedef struct {
    const char *name;
    size_t offset;   /* of the float field */
    float bad[3];    /* values it must refuse (NAN-padded when fewer) */
    float edge_good; /* the edge of its range that is still accepted, or NAN for none */
} field_case_t;

#define FIELD(f) #f, offsetof(lat_vehicle_t, f)

static const field_case_t fields[] = {
    { FIELD(a_m), { 0.0f, -1.0f, INFINITY }, NAN },
    { FIELD(b_m), { 0.0f, -1.0f, INFINITY }, NAN },
    { FIELD(cf_n_rad), { 0.0f, 1.0f, -INFINITY }, NAN },
    { FIELD(cr_n_rad), { 0.0f, 1.0f, -INFINITY }, NAN },
    { FIELD(m_kg), { 0.0f, -1.0f, INFINITY }, NAN },
    { FIELD(iz_kg_m2), { 0.0f, -1.0f, INFINITY }, NAN },
    { FIELD(max_steer_rad), { 0.0f, -0.1f, INFINITY }, NAN },
    { FIELD(max_steer_rate_rad_s), { 0.0f, -0.1f, INFINITY }, NAN },
    { FIELD(preview_time_s), { -0.001f, INFINITY, NAN }, 0.0f },
    { FIELD(engage_speed_m_s), { INFINITY, -INFINITY, NAN }, -1.0f },
};

static void each_field_is_checked(void **state)
{
    (void)state;
    const lat_vehicle_t good = test_sedan();
    assert_true(lat_vehicle_valid(&good));
    for (size_t c = 0; c < sizeof fields / sizeof fields[0]; c++) {
        lat_vehicle_t v = good;
        float *field = (float *)(void *)((char *)&v + fields[c].offset);
        for (unsigned i = 0; i < 3; i++) {
            *field = fields[c].bad[i];
            if (lat_vehicle_valid(&v)) {
                fail_msg("%s = %g accepted", fields[c].name, (double)fields[c].bad[i]);
            }
        }
        *field = NAN;
        assert_false(lat_vehicle_valid(&v));
        if (!isnan(fields[c].edge_good)) {
            *field = fields[c].edge_good;
            if (!lat_vehicle_valid(&v)) {
                fail_msg("%s = %g refused", fields[c].name, (double)fields[c].edge_good);
            }
        }
    }
}

static void theta_ref_is_a_known_mode(void **state)
{
    (void)state;
    lat_vehicle_t v = test_sedan();
    v.theta_ref = LAT_THETA_REF_APOLLO;
    assert_true(lat_vehicle_valid(&v));
    v.theta_ref = (lat_theta_ref_t)2;
    assert_false(lat_vehicle_valid(&v));
}

int run_vehicle_tests(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(each_field_is_checked),
        cmocka_unit_test(theta_ref_is_a_known_mode),
    };
    return cmocka_run_group_tests_name("vehicle", tests, NULL, NULL);
}
