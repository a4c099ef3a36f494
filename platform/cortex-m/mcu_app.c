/* mcu_app.c — the MCU main loop around the app (see mcu_app.h). */
#include "mcu_app.h"

#include <stdbool.h>
#include <stdio.h>
#include <string.h>

#include "cycle.h"
#include "fault_bits.h"
#include "flash_mem_dev.h"
#include "flash_slots.h"
#include "lat_table.h"
#include "mcu_stream.h"
#include "vehicle_file.h"

/* Static limits of this image: a vehicle file is ~3 KiB of text, a trajectory a few thousand
 * points (a 16-byte point per 0.5 m: 2 km), a gain table at most a slot. */
#define MCU_VEHICLE_MAX_BYTES 8192u
#define MCU_MAX_POINTS 4096u
#define MCU_TABLE_MAX_BYTES 32768u

static char vehicle_text[MCU_VEHICLE_MAX_BYTES];
static vehicle_file_t vehicle;
static uint32_t table_words[MCU_TABLE_MAX_BYTES / 4u]; /* lat_table_open wants 4-byte alignment */
static lat_table_t table;
static lat_traj_point_t points[MCU_MAX_POINTS];
static app_cycle_t cycle;

static void set_err(char *err, uint32_t err_len, const char *what)
{
    if (err_len > 0u) {
        (void)snprintf(err, err_len, "%s", what);
    }
}

static bool load_table(const uint8_t *flash, uint32_t flash_bytes, mcu_app_report_t *report)
{
    const flash_dev_t dev = flash_mem_dev(flash, flash_bytes);
    flash_slots_t scan;
    if (flash_slots_scan(&dev, &scan) != FLASH_OK) {
        return false;
    }
    /* the newest valid slot first, then the other one (as latctld's table_source does) */
    const uint32_t order[FLASH_SLOT_COUNT] = {scan.active, 1u - scan.active};
    for (uint32_t i = 0; i < FLASH_SLOT_COUNT; i++) {
        const uint32_t s = order[i];
        char why[8];
        if (scan.slot[s].state == FLASH_SLOT_VALID &&
            flash_slots_read_payload(&dev, &scan, s, table_words, sizeof table_words) == FLASH_OK &&
            lat_table_open(&table, table_words, scan.slot[s].payload_bytes) == LAT_TABLE_OK &&
            vehicle_file_matches_table(&vehicle, &table, why, sizeof why)) {
            report->table_slot = s;
            report->table_sequence = scan.slot[s].sequence;
            return true;
        }
    }
    return false;
}

static bool send(const frame_port_t *out, const app_frame_t *f)
{
    mcu_stream_frame_t r;
    memset(&r, 0, sizeof r);
    r.id = f->id;
    r.len = f->len;
    memcpy(r.data, f->data, sizeof r.data);
    return out->write(out->ctx, &r, sizeof r);
}

mcu_app_status_t mcu_app_run(const frame_port_t *in, const frame_port_t *out,
                             const uint8_t *flash, uint32_t flash_bytes,
                             const mcu_app_clock_t *clock, mcu_app_report_t *report, char *err,
                             uint32_t err_len)
{
    memset(report, 0, sizeof *report);
    mcu_stream_header_t h;
    if (!in->read(in->ctx, &h, sizeof h) || h.magic != MCU_STREAM_MAGIC ||
        h.version != MCU_STREAM_VERSION || h.vehicle_bytes > MCU_VEHICLE_MAX_BYTES ||
        h.n_points < 2u || h.n_points > MCU_MAX_POINTS || h.cycle_ns <= 0 || h.hold_ns < 0) {
        set_err(err, err_len, "stream header");
        return MCU_APP_BAD_STREAM;
    }
    const uint32_t padded = (h.vehicle_bytes + 3u) & ~3u;
    if (padded > MCU_VEHICLE_MAX_BYTES || !in->read(in->ctx, vehicle_text, padded) ||
        !in->read(in->ctx, points, h.n_points * (uint32_t)sizeof points[0])) {
        set_err(err, err_len, "stream: vehicle file or trajectory");
        return MCU_APP_BAD_STREAM;
    }
    if (!vehicle_file_parse(vehicle_text, h.vehicle_bytes, "vehicle", &vehicle, err, err_len)) {
        return MCU_APP_BAD_VEHICLE;
    }
    if (!load_table(flash, flash_bytes, report)) {
        set_err(err, err_len, "no flash slot holds a table for this vehicle file");
        return MCU_APP_NO_TABLE;
    }
    if (!app_cycle_init(&cycle, &vehicle, &table, h.cycle_ns, h.hold_ns)) {
        set_err(err, err_len, "vehicle file: no envelope or actuator monitor");
        return MCU_APP_BAD_VEHICLE;
    }
    /* the id latctld's first accepted shm snapshot gets does not matter: any id starts the
     * core's search afresh */
    const lat_traj_t traj = {points, h.n_points, h.origin_x_mm, h.origin_y_mm, 1u};
    uint32_t sample_ticks = 0;
    for (uint32_t i = 0; i < h.n_frames; i++) {
        mcu_stream_frame_t f;
        if (!in->read(in->ctx, &f, sizeof f) || f.len > 8u) {
            set_err(err, err_len, "stream: frame");
            return MCU_APP_BAD_STREAM;
        }
        report->frames_in++;
        const int64_t t_ns = (int64_t)report->cycles * h.cycle_ns;
        const uint32_t t0 = clock != NULL ? clock->now() : 0u;
        const bool closes = app_frame_rx_handle(&cycle.rx, &cycle.inputs, f.id, f.data, f.len,
                                                t_ns);
        static app_cycle_output_t co;
        if (closes) {
            app_cycle_run(&cycle, t_ns, &traj, 0u, &co);
        }
        if (clock != NULL) {
            sample_ticks += clock->since(t0);
        }
        if (!closes) {
            continue;
        }
        report->app_ticks += sample_ticks;
        if (report->cycles == 0u) {
            report->first_cycle_ticks = sample_ticks;
        } else if (sample_ticks > report->max_cycle_ticks) {
            report->max_cycle_ticks = sample_ticks;
        }
        sample_ticks = 0;
        report->cycles++;
        if (!send(out, &co.steering) || !send(out, &co.status) || !send(out, &co.engage_status)) {
            set_err(err, err_len, "output write");
            return MCU_APP_WRITE_FAILED;
        }
    }
    app_frame_t final_frame;
    app_output_build_final(&cycle.out, &final_frame);
    if (!send(out, &final_frame)) {
        set_err(err, err_len, "output write");
        return MCU_APP_WRITE_FAILED;
    }
    return MCU_APP_OK;
}
