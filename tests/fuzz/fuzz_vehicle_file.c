/*
 * fuzz_vehicle_file — the vehicle-file (TOML subset) parser on arbitrary text.
 *
 * Invariants: no crash or out-of-bounds read (the text is an exactly sized copy, not
 * NUL-terminated), the error message is always a terminated string, and a file the parser
 * accepts holds values inside the documented ranges.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_check.h"
#include "vehicle_file.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = malloc(size == 0 ? 1 : size);
    if (text == NULL) {
        return 0;
    }
    memcpy(text, data, size);
    static vehicle_file_t vf;
    char err[256];
    memset(err, 'x', sizeof err);
    if (vehicle_file_parse(text, size, "fuzz.toml", &vf, err, sizeof err)) {
        const lat_vehicle_t *v = &vf.vehicle;
        FUZZ_CHECK(v->a_m > 0.0f && v->b_m > 0.0f && v->m_kg > 0.0f && v->iz_kg_m2 > 0.0f);
        FUZZ_CHECK(v->cf_n_rad < 0.0f && v->cr_n_rad < 0.0f);
        FUZZ_CHECK(v->max_steer_rad > 0.0f && v->max_steer_rate_rad_s > 0.0f);
        FUZZ_CHECK(v->preview_time_s >= 0.0f && isfinite(v->preview_time_s));
        FUZZ_CHECK(vf.n_weights >= 1u && vf.n_weights <= LAT_TABLE_MAX_WEIGHTS);
        for (uint32_t w = 0; w < vf.n_weights; w++) {
            FUZZ_CHECK(vf.r[w] > 0.0f && isfinite(vf.r[w]));
            FUZZ_CHECK(w == 0u || vf.weight_speeds_m_s[w] > vf.weight_speeds_m_s[w - 1u]);
            for (int i = 0; i < LAT_N_STATES; i++) {
                FUZZ_CHECK(vf.q[w][i] >= 0.0f && isfinite(vf.q[w][i]));
            }
        }
        FUZZ_CHECK(vf.actuator_delay_s >= 0.0f && vf.actuator_delay_s <= 0.16f);
        FUZZ_CHECK(vf.actuator_lag_s >= 0.0049f && vf.actuator_lag_s <= 2.0f);
        FUZZ_CHECK(vf.actuator_delay_s <= (float)LAT_MAX_DELAY_STATES * vf.ts_s * 1.00001f);
        FUZZ_CHECK(v->max_feedback_lat_error_m > 0.0f && isfinite(v->max_feedback_lat_error_m));
        FUZZ_CHECK(vf.min_stiffness_factor_low > 0.0f && vf.min_stiffness_factor_low <= 1.0f);
        FUZZ_CHECK(vf.min_stiffness_factor_high >= 1.0f);
    } else {
        FUZZ_CHECK(memchr(err, '\0', sizeof err) != NULL);
    }
    free(text);
    return 0;
}
