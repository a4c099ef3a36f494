// grid_design.hpp — choosing the table's speed grid, and measuring how well the core's linear
// interpolation on it reproduces the exact gains.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "gain_table.hpp"

namespace latctl {

/** Check speeds per grid cell: fractions 0, 1/20, …, 19/20 of every cell, plus v_max. */
constexpr int kChecksPerCell = 20;

/**
 * Worst interpolation error of table `t` (through the core's lat_table_gain_at, float32) against
 * the exact double-precision gains at the check speeds, per gain relative to scale[i] (its
 * largest |value|). `ok` is false, with the speed, when an exact solve fails. With stop_above
 * finite the check stops at the first speed whose error exceeds it (`stopped`; max_error is
 * then that error, a lower bound of the worst): the auto grid only asks "within tolerance?".
 */
struct InterpolationError {
    bool ok = false;
    bool stopped = false;   ///< ended at an error above stop_above
    double max_error = 0.0;
    double at_speed = 0.0;
    int gain = 0;           ///< 0-based index of the worst gain
    size_t checks = 0;      ///< speeds checked
    double bad_speed = 0.0;
    std::string why;
};

InterpolationError interpolation_error(const GainProblem &gp, const lat_table_t &t,
                                       const Gains &scale, double stop_above = INFINITY);

/** A grid, or why none could be made. */
struct GridDesign {
    bool ok = false;
    std::vector<GridSegment> segments;
    std::string error;
};

/** One segment from v_min to v_max with spacing step (which must divide the range). */
GridDesign uniform_grid(double v_min, double v_max, double step);

/**
 * The segmented grid (≤ LAT_TABLE_MAX_SEGMENTS segments, uniform within each) with the fewest
 * rows found whose interpolation error is ≤ tolerance, within max_rows rows.
 * Boundaries: dynamic programming over candidate speeds on a curvature estimate
 * (cell error ≈ h²/8·|k''|); then each segment's point count is the smallest that passes the
 * exact check above (bisection) on a one-segment image opened by lat_table_open, so the result
 * is verified through the core, not estimated.
 * Cost: a few tens of thousands of Riccati solves (about a second).
 */
GridDesign auto_grid(const vehicle_file_t &vf, const GainProblem &gp, const Gains &scale,
                     double tolerance, size_t max_rows);

}  // namespace latctl
