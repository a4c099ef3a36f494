/*
 * nor_sim.h — a NOR flash in RAM for the slot tests, with simulated power loss.
 *
 * Programming ANDs bits (a program can only clear them), erase sets bytes to 0xFF, and both
 * consume a byte budget: when it runs out mid-operation the byte being programmed is left torn
 * (one of the bits it should clear still set), the call fails and every later call fails too (the power is gone). Misaligned
 * programs fail, so the slot logic's granularity handling is checked as well.
 */
#ifndef NOR_SIM_H
#define NOR_SIM_H

#include <stdbool.h>
#include <stdint.h>

#include "flash_dev.h"

enum { NOR_SIM_UNLIMITED = -1 };

typedef struct {
    flash_dev_t dev;      /**< dev.ctx points to this struct */
    uint8_t *mem;         /**< the medium, caller-owned, size dev.size_bytes */
    long budget;          /**< bytes erased or programmed before power fails; -1 unlimited */
    bool dead;            /**< power failed */
    bool fail_reads;      /**< make every read fail */
    long reads_left;      /**< reads that succeed before every later one fails; -1 unlimited */
    long stuck_offset;    /**< a byte whose programming is silently lost; -1 none */
} nor_sim_t;

/** Set up `s` over `mem` (not cleared: the caller decides the initial content). */
void nor_sim_init(nor_sim_t *s, uint8_t *mem, uint32_t size_bytes, uint32_t erase_bytes,
                  uint32_t write_bytes);

#endif /* NOR_SIM_H */
