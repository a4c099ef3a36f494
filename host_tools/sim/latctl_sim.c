/* latctl_sim.c — latctld's frame-trigger cycle in-process (see latctl_sim.h). */
#include "latctl_sim.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cycle.h"
#include "fault_bits.h"
#include "lat_table.h"
#include "traj_shm_check.h"
#include "vehicle_file.h"
#include "vehicle_file_load.h"

/* A gain table is a few KiB; anything this large is not one. */
#define SIM_TABLE_MAX_BYTES (1u << 20)

struct latctl_sim {
    vehicle_file_t vf;
    void *table_bytes; /* owned; the table's view points into it */
    lat_table_t table;
    int64_t cycle_ns;
    uint64_t samples;  /* closed samples: frame mode's clock */
    app_cycle_t cycle;
    lat_traj_point_t *points; /* owned; NULL until a trajectory is set */
    lat_traj_t traj;
};

/** The whole file at `path` in a malloc'd buffer (malloc's alignment suits lat_table_open). */
static void *read_file(const char *path, size_t *len, char *err, size_t err_len)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        snprintf(err, err_len, "table: %s: cannot open: %s", path, strerror(errno));
        return NULL;
    }
    void *buf = malloc(SIM_TABLE_MAX_BYTES);
    size_t n = buf != NULL ? fread(buf, 1, SIM_TABLE_MAX_BYTES, f) : 0;
    const bool too_big = buf != NULL && n == SIM_TABLE_MAX_BYTES && fgetc(f) != EOF;
    const bool failed = buf == NULL || ferror(f) != 0 || too_big;
    fclose(f);
    if (failed) {
        snprintf(err, err_len, "table: %s: %s", path,
                 buf == NULL ? "out of memory" : too_big ? "larger than 1 MiB" : "read error");
        free(buf);
        return NULL;
    }
    *len = n;
    return buf;
}

latctl_sim_t *latctl_sim_create(const char *vehicle_path, const char *table_path, uint32_t rate_hz,
                                uint32_t engage_hold_ms, char *err, size_t err_len)
{
    if (rate_hz < 1u || rate_hz > 1000u) {
        snprintf(err, err_len, "rate %u Hz: must be 1..1000", (unsigned)rate_hz);
        return NULL;
    }
    latctl_sim_t *sim = calloc(1, sizeof *sim);
    if (sim == NULL) {
        snprintf(err, err_len, "out of memory");
        return NULL;
    }
    if (!vehicle_file_load(vehicle_path, &sim->vf, err, err_len)) {
        free(sim);
        return NULL;
    }
    size_t len = 0;
    sim->table_bytes = read_file(table_path, &len, err, err_len);
    if (sim->table_bytes == NULL) {
        free(sim);
        return NULL;
    }
    const lat_table_status_t st = lat_table_open(&sim->table, sim->table_bytes, len);
    char why[160];
    if (st != LAT_TABLE_OK) {
        snprintf(err, err_len, "table: %s: %s", table_path, lat_table_status_name(st));
    } else if (!vehicle_file_matches_table(&sim->vf, &sim->table, why, sizeof why)) {
        snprintf(err, err_len, "table: %s was not solved for %s: %s", table_path, vehicle_path,
                 why);
    } else {
        /* latctld's own rounding of the period (daemon_cycle_ns) */
        sim->cycle_ns = (1000000000ll + rate_hz / 2u) / (int64_t)rate_hz;
        if (app_cycle_init(&sim->cycle, &sim->vf, &sim->table, sim->cycle_ns,
                           (int64_t)engage_hold_ms * 1000000ll)) {
            return sim;
        }
        snprintf(err, err_len, "vehicle file %s: no safety envelope or actuator monitor from its "
                               "figures", vehicle_path);
    }
    latctl_sim_destroy(sim);
    return NULL;
}

bool latctl_sim_set_trajectory(latctl_sim_t *sim, int32_t origin_x_mm, int32_t origin_y_mm,
                               const lat_traj_point_t *points, uint32_t count, char *err,
                               size_t err_len)
{
    uint32_t bad = 0;
    const traj_shm_status_t st =
        count < 2u ? TRAJ_SHM_BAD_COUNT : traj_shm_check_points(points, count, &bad);
    if (st != TRAJ_SHM_OK) {
        snprintf(err, err_len, "trajectory: %s at point %u", traj_shm_status_name(st),
                 (unsigned)bad);
        return false;
    }
    lat_traj_point_t *copy = malloc(count * sizeof *copy);
    if (copy == NULL) {
        snprintf(err, err_len, "trajectory: out of memory");
        return false;
    }
    memcpy(copy, points, count * sizeof *copy);
    free(sim->points);
    sim->points = copy;
    /* a new id tells the core its search window belongs to another trajectory */
    sim->traj = (lat_traj_t){copy, count, origin_x_mm, origin_y_mm, sim->traj.id + 2u};
    return true;
}

static void copy_frame(latctl_sim_frame_t *dst, const app_frame_t *src)
{
    dst->can_id = src->id;
    dst->len = src->len;
    memcpy(dst->data, src->data, sizeof dst->data);
}

bool latctl_sim_frame(latctl_sim_t *sim, uint32_t can_id, const uint8_t *data, size_t len,
                      latctl_sim_output_t *out)
{
    const int64_t t_ns = (int64_t)sim->samples * sim->cycle_ns;
    if (!app_frame_rx_handle(&sim->cycle.rx, &sim->cycle.inputs, can_id, data, len, t_ns)) {
        return false;
    }
    app_cycle_output_t co; /* app_cycle_run zeroes the result when the core did not run */
    const bool have_traj = sim->points != NULL;
    app_cycle_run(&sim->cycle, t_ns, have_traj ? &sim->traj : NULL,
                  have_traj ? 0u : (uint16_t)FAULT_NO_TRAJ, &co);
    sim->samples++;
    copy_frame(&out->steering, &co.steering);
    copy_frame(&out->status, &co.status);
    copy_frame(&out->engage_status, &co.engage_status);
    out->state = (uint32_t)co.state;
    out->faults = co.faults;
    out->core_ran = co.core_ran ? 1u : 0u;
    out->flags = co.result.flags;
    out->delta_rad = co.result.delta_rad;
    out->delta_ff_rad = co.result.delta_ff_rad;
    out->e_d_m = co.result.e[LAT_E_D];
    out->e_phi_rad = co.result.e[LAT_E_PHI];
    return true;
}

void latctl_sim_destroy(latctl_sim_t *sim)
{
    if (sim != NULL) {
        free(sim->points);
        free(sim->table_bytes);
        free(sim);
    }
}
