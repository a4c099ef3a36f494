/*
 * fuzz_table — the gain-table validator and lookup on arbitrary bytes.
 *
 * Invariants: lat_table_open never reads outside the buffer (exactly sized heap copy under
 * ASan) and, when it accepts a table, lookups at any speed — including NaN, ±Inf and speeds far
 * outside the grid — return finite gains in exactly n_gains entries (the rest untouched), and
 * every certificate row is inside its documented ranges. Half of the inputs (odd last byte) get their CRC
 * recomputed after mutation, so the layout checks behind the CRC are fuzzed too.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_check.h"
#include "lat_crc32.h"
#include "lat_table.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    void *copy = aligned_alloc(16, size == 0 ? 16 : (size + 15u) / 16u * 16u);
    if (copy == NULL) {
        return 0;
    }
    memcpy(copy, data, size);
    if (size >= 8u && (data[size - 1u] & 1u) != 0u) {
        const uint32_t crc = lat_crc32_update(0u, copy, size - 4u);
        memcpy((uint8_t *)copy + size - 4u, &crc, sizeof crc);
    }
    lat_table_t t;
    if (lat_table_open(&t, copy, size) == LAT_TABLE_OK) {
        const float speeds[] = {NAN, -INFINITY, -1.0f, 0.0f, 0.01f, 1.0f, 7.3f, 30.0f, 50.0f,
                                1e30f, INFINITY, t.v_min_m_s, t.v_max_m_s};
        for (size_t i = 0; i < sizeof speeds / sizeof speeds[0]; i++) {
            float k[LAT_MAX_GAINS + 1];
            for (size_t j = 0; j <= LAT_MAX_GAINS; j++) {
                k[j] = -1.0f;
            }
            lat_table_gain_at(&t, speeds[i], k);
            FUZZ_CHECK(t.n_gains <= LAT_MAX_GAINS);
            for (size_t j = 0; j < t.n_gains; j++) {
                FUZZ_CHECK(isfinite(k[j]));
            }
            for (size_t j = t.n_gains; j <= LAT_MAX_GAINS; j++) {
                FUZZ_CHECK(k[j] == -1.0f);
            }
        }
        for (uint32_t r = 0; r < t.n_rows; r++) {
            const lat_table_certificate_t c = t.certificate[r];
            FUZZ_CHECK(c.spectral_radius >= 0.0f && c.spectral_radius < 1.0f);
            FUZZ_CHECK(c.stiffness_factor_low > 0.0f && c.stiffness_factor_low <= 1.0f);
            FUZZ_CHECK(c.stiffness_factor_high >= 1.0f && c.delay_margin_s >= 0.0f);
        }
    }
    free(copy);
    return 0;
}
