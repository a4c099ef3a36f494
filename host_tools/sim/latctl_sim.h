/*
 * latctl_sim.h — latctld's frame-trigger cycle in-process: the product's own firmware/app cycle
 * (frame checks, sample assembly, fault state machine, core, output frames) behind a plain C API,
 * for the Python harness (ctypes; latctl/emulator/c_cycle.py) and its robustness sweep.
 *
 * It mirrors `latctld --trigger frame` and nothing more: the vehicle file and the table are read
 * and checked as the daemon checks them (vehicle_file_load, lat_table_open,
 * vehicle_file_matches_table); the trajectory is handed in already in the shm's local form and
 * checked with traj_shm_check_points; every input frame goes through app_frame_rx_handle at the
 * daemon's frame-mode time (closed samples × cycle time); a POSE_HEADING runs app_cycle_run with no
 * loop faults (no shm, no socket, no clock: a trajectory here is never stale). What it does not
 * have is latctld's I/O: sockets, shm polling, timers, trace, telemetry, SIGHUP reloads.
 *
 * Memory: latctl_sim_create allocates one object (the table bytes and the trajectory points are
 * copied into it); latctl_sim_destroy frees it. Not thread-safe per object; objects are
 * independent of one another.
 */
#ifndef LATCTL_SIM_H
#define LATCTL_SIM_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "lat_types.h"

typedef struct latctl_sim latctl_sim_t;

/** One classic CAN data frame (11-bit ID). */
typedef struct {
    uint32_t can_id;
    uint8_t len;
    uint8_t data[8];
} latctl_sim_frame_t;

/** What one cycle sent, and the few core figures the harness records (a fixed layout of its
 * own, so the ctypes mirror does not follow every change of lat_result_t). */
typedef struct {
    latctl_sim_frame_t steering; /**< STEERING_CMD, as latctld sends it */
    latctl_sim_frame_t status;   /**< LATCTL_STATUS */
    uint32_t state;              /**< can_latctl_state_t */
    uint32_t faults;             /**< FAULTS word of this cycle */
    uint32_t core_ran;           /**< 1 when the core ran (the figures below are valid) */
    uint32_t flags;              /**< lat_result_t.flags */
    float delta_rad;             /**< the core's δ after its limits, rad */
    float delta_ff_rad;          /**< its feedforward (steady-state) δ, rad */
    float e_d_m;                 /**< lateral error, m */
    float e_phi_rad;             /**< heading error, rad */
    latctl_sim_frame_t engage_status; /**< LATCTL_ENGAGE_STATUS (sent after LATCTL_STATUS) */
} latctl_sim_output_t;

/**
 * Read and check `vehicle_path` and `table_path` (a table file), set up the cycle at `rate_hz`
 * (1..1000; latctld --rate) with `engage_hold_ms` (latctld --engage-hold-ms). Returns NULL on
 * any failure, with one line in `err` naming the file and why (err may be NULL if err_len = 0).
 * The object has no trajectory yet (NO_TRAJ until latctl_sim_set_trajectory).
 */
latctl_sim_t *latctl_sim_create(const char *vehicle_path, const char *table_path, uint32_t rate_hz,
                                uint32_t engage_hold_ms, char *err, size_t err_len);

/**
 * Use `count` points (local frame, as in the trajectory shm: float32 x − origin, y − origin, θ,
 * κ) around the map origin (origin_x_mm, origin_y_mm) from the next cycle on; the points are
 * copied. Returns false (trajectory unchanged) when they fail the shm content checks or memory
 * runs out, with the reason in `err`. O(count).
 */
bool latctl_sim_set_trajectory(latctl_sim_t *sim, int32_t origin_x_mm, int32_t origin_y_mm,
                               const lat_traj_point_t *points, uint32_t count, char *err,
                               size_t err_len);

/**
 * One input frame, as received from the bus. Returns true when it closed a sample
 * (a POSE_HEADING, valid or not) and so ran a cycle: then `out` holds that cycle's frames and
 * figures; otherwise `out` is untouched. O(core cycle).
 */
bool latctl_sim_frame(latctl_sim_t *sim, uint32_t can_id, const uint8_t *data, size_t len,
                      latctl_sim_output_t *out);

/** Free the object (NULL is ignored). */
void latctl_sim_destroy(latctl_sim_t *sim);

#endif /* LATCTL_SIM_H */
