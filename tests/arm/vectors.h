/*
 * vectors.h — the test vectors the Cortex-M images and their host twin run (data generated into
 * build/gen/arm_vectors.c by tests/arm/make_vectors.py from the float64 reference).
 */
#ifndef ARM_VECTORS_H
#define ARM_VECTORS_H

#include <stdbool.h>
#include <stdint.h>

#include "lat_types.h"
#include "latq_types.h"

/** One state, the caller's per-cycle inputs, and what the float64 reference computed. */
typedef struct {
    lat_state_t state;
    bool fresh;                /**< reset the context before this row */
    bool hold;                 /**< lat_cycle_hold(hold_rad) before this row */
    bool measured;             /**< a measured road-wheel angle is given */
    float hold_rad, measured_rad, blend;
    int32_t hold_q24, measured_q28, blend_q30; /**< the same for the fixed core */
    float act_pred_rad;        /**< this cycle's δ as the model predicted it last cycle */
    float delta_rad;           /**< output after limits */
    float delta_unlimited_rad; /**< −K·e + δ_f */
    float e[LAT_N_STATES];
    uint32_t index;
    uint32_t flags;
} arm_vector_t;

extern const uint32_t arm_table_words[]; /**< the gain table file, little-endian words */
extern const uint32_t arm_table_bytes;
extern int32_t arm_gains_q24[];          /**< storage for the fixed core's gains */
extern const uint32_t arm_gains_capacity;
extern latq_traj_point_t arm_points_q[]; /**< storage for its trajectory */
extern const uint32_t arm_points_capacity;
extern const lat_traj_t arm_traj;
extern const lat_vehicle_t arm_vehicle;
extern const float arm_dt_s;
extern const arm_vector_t arm_vectors[];
extern const uint32_t arm_vector_count;

#endif /* ARM_VECTORS_H */
