// gain_problem.hpp — what one table solves: the vehicle, the weights and the method, read from
// a vehicle file, and the LQR gain K(vx) at any speed.
#pragma once

#include <array>
#include <vector>

extern "C" {
#include "vehicle_file.h"
}
#include "riccati.hpp"

namespace latctl {

struct GainProblem {
    VehicleParams vehicle;
    LqrWeights weights;
    lat_method_t method;
    double ts_s;
    double v_min_m_s, v_max_m_s;
};

/** The file's float32 values widened to double: a table's header alone reproduces its gains. */
GainProblem gain_problem_from(const vehicle_file_t &vf);

/** K at vx_m_s (> 0) by the CARE or the DARE of the ZOH model; see riccati.hpp for `ok`. */
RiccatiSolution solve_gain(const GainProblem &gp, double vx_m_s);

using Gains = std::array<double, LAT_N_STATES>;

/**
 * Each gain's largest |value| over [v_min, v_max], sampled at kScaleSamples geometrically spaced
 * speeds (the gains change fastest at low speed): the scale the interpolation error is relative to.
 * Returns false and the failing speed in *bad_speed when a solve fails.
 */
constexpr int kScaleSamples = 2001;
bool gain_scale(const GainProblem &gp, Gains *scale, double *bad_speed, std::string *why);

/** The geometric sample speeds used by gain_scale (and by the auto grid's curvature estimate). */
std::vector<double> geometric_speeds(double v_min, double v_max, int n);

}  // namespace latctl
