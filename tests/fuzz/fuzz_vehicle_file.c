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
        FUZZ_CHECK(vf.r > 0.0f && isfinite(vf.r));
        for (int i = 0; i < LAT_N_STATES; i++) {
            FUZZ_CHECK(vf.q[i] >= 0.0f && isfinite(vf.q[i]));
        }
    } else {
        FUZZ_CHECK(memchr(err, '\0', sizeof err) != NULL);
    }
    free(text);
    return 0;
}
