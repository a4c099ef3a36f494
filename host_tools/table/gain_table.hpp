// gain_table.hpp — a gain table being built: segments, solved rows, their certificates, and
// its file image in the format of firmware/core/lat_table.h.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "certificate.hpp"
#include "gain_problem.hpp"

extern "C" {
#include "lat_table.h"
}

namespace latctl {

/** One uniform piece of the grid, as stored (float32 fields, like the file). */
struct GridSegment {
    float v0_m_s;
    float dv_m_s;
    uint32_t n_points;
};

/** Row j's speed: computed in double from the stored float32 fields, as the core reads them. */
inline double row_speed(const GridSegment &s, uint32_t j)
{
    return double(s.v0_m_s) + double(j) * double(s.dv_m_s);
}

/** A K per row, or the first speed that failed and why. */
struct SolvedRows {
    bool ok = false;
    int n_gains = 0;
    std::vector<float> k;          ///< n_rows × n_gains, float32 as stored
    double max_residual = 0.0;     ///< largest relative residual over the rows
    double max_residual_speed = 0.0;
    double bad_speed = 0.0;
    std::string error;
};

/** Solve K at every row speed of `segments` (rows of consecutive segments are not shared). */
SolvedRows solve_rows(const GainProblem &gp, const std::vector<GridSegment> &segments);

/**
 * The certificate of every row, at its grid speed, for the gains as stored (float32 widened):
 * what the controller will run. Rows are independent; they are shared out over the machine's
 * cores (the result does not depend on how). Cost: certify() per row.
 */
std::vector<Certificate> certify_rows(const GainProblem &gp,
                                      const std::vector<GridSegment> &segments,
                                      const SolvedRows &rows);

/** A file image: 4-byte aligned storage (the core reads rows in place), `bytes` long. */
struct TableImage {
    std::vector<uint32_t> words;
    size_t bytes = 0;
    const uint8_t *data() const { return reinterpret_cast<const uint8_t *>(words.data()); }
};

/**
 * Serialise the header (from the vehicle file's float32 values and the actuator coefficients),
 * rows (n_gains each), the certificate (one per row; empty = placeholder rows {0, 0, 1, 1},
 * for images that only test interpolation) and CRC-32.
 */
TableImage table_image(const vehicle_file_t &vf, const std::vector<GridSegment> &segments,
                       const SolvedRows &rows, const std::vector<Certificate> &certificate);

/** Total file size for n_rows rows of n_gains gains. */
constexpr size_t table_bytes(size_t n_rows, size_t n_gains)
{
    return LAT_TABLE_HEADER_BYTES + (4u * n_gains + LAT_TABLE_CERT_BYTES) * n_rows + 4u;
}

/** Read a table file (at most 64 MiB) into an aligned image; false and a message on failure. */
bool read_table_file(const std::string &path, TableImage *out, std::string *why);

/** Write an image to `path`; false and a message on failure. */
bool write_table_file(const std::string &path, const TableImage &img, std::string *why);

}  // namespace latctl
