/* can_counter.c — 4-bit COUNTER checking with a leaky-bucket error score (see can_counter.h). */
#include "can_counter.h"

void can_counter_rx_reset(can_counter_rx_t *rx)
{
    *rx = (can_counter_rx_t){0};
}

void can_counter_rx_resync(can_counter_rx_t *rx)
{
    rx->have_last = false;
}

static can_counter_result_t classify(const can_counter_rx_t *rx, uint8_t counter)
{
    if (counter >= CAN_COUNTER_MODULUS) {
        return CAN_COUNTER_INVALID;
    }
    if (!rx->have_last) {
        return CAN_COUNTER_FIRST;
    }
    if (counter == can_counter_next(rx->last)) {
        return CAN_COUNTER_OK;
    }
    if (counter == rx->last) {
        return CAN_COUNTER_REPEAT;
    }
    /* One behind: the frame before the last one, delivered late (a skip of 14 would look the
     * same, and is far less likely than a reordering). */
    return can_counter_next(counter) == rx->last ? CAN_COUNTER_LATE : CAN_COUNTER_SKIP;
}

can_counter_result_t can_counter_rx_check(can_counter_rx_t *rx, uint8_t counter)
{
    const can_counter_result_t result = classify(rx, counter);
    if (result == CAN_COUNTER_OK) {
        if (rx->error_score > 0u) {
            rx->error_score--;
        }
        if (rx->error_score == 0u) {
            rx->faulted = false;
        }
    } else if (result != CAN_COUNTER_FIRST) {
        /* REPEAT, LATE, SKIP or INVALID: an error. The score stops at the fault level, so a
         * fault latched long ago clears after the same five good frames as a fresh one. */
        if (rx->error_score < CAN_COUNTER_FAULT_SCORE) {
            rx->error_score++;
        }
        if (rx->error_score >= CAN_COUNTER_FAULT_SCORE) {
            rx->faulted = true;
        }
        if (rx->errors_total < UINT32_MAX) {
            rx->errors_total++;
        }
    } else {
        /* FIRST: a stream that (re)starts is neither a good step nor an error */
    }
    /* An invalid value cannot be a reference for the next frame, nor can a late, older one. */
    if (result != CAN_COUNTER_INVALID && result != CAN_COUNTER_LATE) {
        rx->last = counter;
        rx->have_last = true;
    }
    return result;
}

bool can_counter_rx_faulted(const can_counter_rx_t *rx)
{
    return rx->faulted;
}

bool can_counter_result_usable(can_counter_result_t result)
{
    switch (result) {
    case CAN_COUNTER_FIRST:
    case CAN_COUNTER_OK:
    case CAN_COUNTER_SKIP:
        return true;
    case CAN_COUNTER_REPEAT:
    case CAN_COUNTER_LATE:
    case CAN_COUNTER_INVALID:
    default: /* not a result of can_counter_rx_check: its data is not to be trusted */
        return false;
    }
}

const char *can_counter_result_name(can_counter_result_t result)
{
    switch (result) {
    case CAN_COUNTER_FIRST:
        return "FIRST";
    case CAN_COUNTER_OK:
        return "OK";
    case CAN_COUNTER_REPEAT:
        return "REPEAT";
    case CAN_COUNTER_SKIP:
        return "SKIP";
    case CAN_COUNTER_INVALID:
        return "INVALID";
    case CAN_COUNTER_LATE:
        return "LATE";
    default: /* not a result */
        return "?";
    }
}

uint8_t can_counter_next(uint8_t counter)
{
    return (uint8_t)((counter + 1u) % CAN_COUNTER_MODULUS);
}
