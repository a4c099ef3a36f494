/*
 * mcu_app.h — the MCU's main loop around the portable app, as latctld --trigger frame runs it:
 *   start-up: the vehicle file parsed (vehicle_file_parse), the gain table from the newest valid
 *             A/B slot of the flash region (flash_slots_scan/read_payload over flash_mem_dev,
 *             lat_table_open, vehicle_file_matches_table; the other valid slot if the newest
 *             does not open), app_cycle_init
 *   per input frame: app_frame_rx_handle at t = closed samples × cycle period; on a closing
 *             POSE_HEADING app_cycle_run, and its three frames go out
 *   at the end of the stream: the shutdown STEERING_CMD (app_output_build_final)
 * Everything it owns is static (no heap); the frames come and go through a frame_port_t.
 */
#ifndef MCU_APP_H
#define MCU_APP_H

#include <stdint.h>

#include "frame_port.h"

typedef enum {
    MCU_APP_OK = 0,
    MCU_APP_BAD_STREAM,   /**< header, sizes or a read failed */
    MCU_APP_BAD_VEHICLE,  /**< the vehicle file does not parse, or makes no envelope */
    MCU_APP_NO_TABLE,     /**< no slot holds a table that opens and matches the vehicle file */
    MCU_APP_WRITE_FAILED,
} mcu_app_status_t;

/** A time source for the per-cycle cost (NULL in mcu_app_run: not measured). */
typedef struct {
    uint32_t (*now)(void);              /**< a counter value */
    uint32_t (*since)(uint32_t start);  /**< ticks since `start` (one block) */
} mcu_app_clock_t;

/** What a run did (for the report). */
typedef struct {
    uint32_t frames_in;
    uint32_t cycles;
    uint32_t table_slot;      /**< 0 = A, 1 = B */
    uint32_t table_sequence;
    uint64_t app_ticks;       /**< clock ticks in the app (app_frame_rx_handle + app_cycle_run), the
                                   ports' I/O excluded */
    uint32_t first_cycle_ticks; /**< the first sample (the fixed core converts the table
                                     and trajectory there) */
    uint32_t max_cycle_ticks; /**< the costliest later sample: its frames + its cycle */
} mcu_app_report_t;

/**
 * Run the stream from `in` to its end, frames to `out`. `flash`/`flash_bytes`: the slot
 * image. `clock` (may be NULL) measures the app's part of each sample. `err` gets a short
 * reason on failure.
 */
mcu_app_status_t mcu_app_run(const frame_port_t *in, const frame_port_t *out,
                             const uint8_t *flash, uint32_t flash_bytes,
                             const mcu_app_clock_t *clock, mcu_app_report_t *report, char *err,
                             uint32_t err_len);

#endif /* MCU_APP_H */
