/*
 * frame_rx.h — the one place input frames come in: decode and check, then feed the sample.
 *
 * For every data frame: can_frame_decode_input (DLC, CHECKSUM, DBC ranges), then the stream's
 * COUNTER with can_counter.h's policy (a repeat is discarded; five errors in a row fault the
 * stream until it is clean again), then inputs_on_*. What went wrong is kept as fault bits until
 * the next cycle takes them:
 *   CHECKSUM_ERROR  a frame failed its CRC-8 (frame dropped) — one bad frame is a fault
 *   RANGE_ERROR     a signal outside its DBC range, or a DLC other than 8 (frame dropped)
 *   COUNTER_ERROR   while any stream's counter checker is faulted
 * Pure logic over bytes: no sockets, so it is unit-tested with frames packed from the DBC.
 */
#ifndef APP_FRAME_RX_H
#define APP_FRAME_RX_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "can_counter.h"
#include "can_frames.h"
#include "inputs.h"

typedef struct {
    can_counter_rx_t counter[CAN_INPUT_KINDS];
    uint16_t event_faults;     /**< CHECKSUM/RANGE bits since the last app_frame_rx_take_faults */
    uint32_t frames_ok;        /**< frames whose data was used */
    uint32_t frames_rejected;  /**< checksum, range, DLC or counter-repeat rejections */
    char last_problem[96];     /**< the latest rejection, for the log ("" if none) */
} app_frame_rx_t;

void app_frame_rx_init(app_frame_rx_t *rx);

/**
 * Handle one data frame received at t_ns (daemon clock). Returns true when the frame is a
 * POSE_HEADING — valid or not — i.e. it closes the sample (frame trigger runs the cycle).
 * O(1).
 */
bool app_frame_rx_handle(app_frame_rx_t *rx, app_inputs_t *in, uint32_t can_id, const uint8_t *data,
                         size_t len, int64_t t_ns);

/**
 * The fault bits for this cycle: the checksum/range events since the last call (then cleared)
 * and COUNTER_ERROR while a stream is faulted. `timeouts` (FAULT_*_TIMEOUT bits from inputs) lets
 * the counter of a timed-out stream resync, so the frame ending a gap is not called a skip.
 */
uint16_t app_frame_rx_take_faults(app_frame_rx_t *rx, uint16_t timeouts);

#endif /* APP_FRAME_RX_H */
