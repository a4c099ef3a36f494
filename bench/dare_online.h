/*
 * dare_online.h — the gain solved online, each cycle, as Apollo's lateral controller does it:
 * the error model at the current speed, discretised with the bilinear (Tustin) transform
 * Ad = (I − A·ts/2)⁻¹·(I + A·ts/2), Bd = B·ts, then the discrete Riccati equation iterated from
 * P = Q until the largest change of P is below a tolerance or an iteration cap is hit, and
 * K = (R + BdᵀPBd)⁻¹·BdᵀPAd. Benchmark code only (double precision, not part of the firmware):
 * it is the baseline the offline table is measured against.
 */
#ifndef DARE_ONLINE_H
#define DARE_ONLINE_H

#include <stdbool.h>

#include "lat_types.h"

typedef struct {
    double ad[LAT_N_STATES][LAT_N_STATES];
    double bd[LAT_N_STATES];
} dare_model_t;

typedef struct {
    double k[LAT_N_STATES];
    unsigned iterations; /**< Riccati steps taken */
    double last_change;  /**< max |P_next − P| of the last step */
    bool converged;      /**< stopped by the tolerance, not the cap */
} dare_gain_t;

/** Tustin-discretised model at vx (> 0) with sample time ts_s; false if vx ≤ 0 or singular. */
bool dare_tustin_model(const lat_vehicle_t *veh, float vx_m_s, double ts_s, dare_model_t *out);

/** Iterate P ← AᵀPA − AᵀPB(R + BᵀPB)⁻¹BᵀPA + Q from P = Q (diagonal q, scalar r). */
dare_gain_t dare_solve(const dare_model_t *m, const double q[LAT_N_STATES], double r,
                       double tolerance, unsigned max_iterations);

#endif /* DARE_ONLINE_H */
