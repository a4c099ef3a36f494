/*
 * can_counter.h — the 4-bit rolling COUNTER of every latctl frame: checking a received stream,
 * and stepping a transmitted one.
 *
 * Policy (one can_counter_rx_t per received stream, i.e. per message ID):
 *  - The first frame after init/reset is accepted as is (CAN_COUNTER_FIRST): a sender that
 *    starts, or a stream that comes back after a timeout, is not an error.
 *  - Afterwards the expected value is (last + 1) mod 16:
 *      equal           -> CAN_COUNTER_OK
 *      equal to last   -> CAN_COUNTER_REPEAT: the same frame again (stuck or replaying sender);
 *                         the caller must DISCARD its data.
 *      last − 1        -> CAN_COUNTER_LATE: an older frame arriving after a newer one (out of
 *                         order); the caller must DISCARD it, and `last` stays the newer one.
 *      anything else   -> CAN_COUNTER_SKIP: 1..13 frames were lost (or a restart); the data is
 *                         fresh and may be used, the gap is an error.
 *    Except for LATE (and INVALID) the received value becomes `last`, so one lost frame is one
 *    error, not a permanent mismatch.
 *  - Error score (a leaky bucket, as openpilot's CAN parser does): +1 per REPEAT, LATE or SKIP,
 *    -1 per OK (never below 0). The stream is FAULTED once the score reaches
 *    CAN_COUNTER_FAULT_SCORE (5): five errors in a row from a clean stream, or a sustained error
 *    rate above one frame in two. It stays faulted until the score is back to 0 (at least five
 *    good frames in a row after the last error); the daemon's own re-engage delay comes on top.
 * Everything is O(1), no allocation, not thread-safe per instance (one owner per stream).
 */
#ifndef CAN_COUNTER_H
#define CAN_COUNTER_H

#include <stdbool.h>
#include <stdint.h>

/** COUNTER is 4 bits: values 0..15, +1 mod 16 per frame. */
#define CAN_COUNTER_MODULUS 16u

/** Error score at which a stream becomes faulted (see the policy above). */
#define CAN_COUNTER_FAULT_SCORE 5u

typedef enum {
    CAN_COUNTER_FIRST = 0,  /**< first frame since init/reset: accepted, not an error */
    CAN_COUNTER_OK = 1,     /**< last + 1 */
    CAN_COUNTER_REPEAT = 2, /**< equal to last: discard the frame; an error */
    CAN_COUNTER_SKIP = 3,   /**< neither: frames lost; data usable; an error */
    CAN_COUNTER_INVALID = 4, /**< value > 15 (cannot come from a 4-bit field): discard; an error */
    CAN_COUNTER_LATE = 5     /**< last − 1: an out-of-order older frame: discard; an error */
} can_counter_result_t;

/** Receive-side state of one stream. Zero-initialised == freshly reset. */
typedef struct {
    bool have_last;
    uint8_t last;
    uint8_t error_score;   /**< 0..CAN_COUNTER_FAULT_SCORE */
    bool faulted;
    uint32_t errors_total; /**< REPEAT + LATE + SKIP + INVALID since init (saturating) */
} can_counter_rx_t;

/** Forget the stream (the next frame is FIRST) and clear the fault and the score. */
void can_counter_rx_reset(can_counter_rx_t *rx);

/**
 * Forget only the last value: the next frame is FIRST, but the error score and fault stay.
 * Call when the stream timed out, so that the frame ending the gap is not counted as a skip.
 */
void can_counter_rx_resync(can_counter_rx_t *rx);

/** Classify `counter` against the stream, update the score and the fault. */
can_counter_result_t can_counter_rx_check(can_counter_rx_t *rx, uint8_t counter);

/** True while the stream is faulted (see the policy above). */
bool can_counter_rx_faulted(const can_counter_rx_t *rx);

/** True when the frame's data may be used: FIRST, OK or SKIP. */
bool can_counter_result_usable(can_counter_result_t result);

/** A static name for logs: "FIRST", "OK", "REPEAT", "SKIP", "INVALID". */
const char *can_counter_result_name(can_counter_result_t result);

/** The counter a sender puts in its next frame: (counter + 1) mod 16. */
uint8_t can_counter_next(uint8_t counter);

#endif /* CAN_COUNTER_H */
