/*
 * report.h — how the vector runner prints: semihosting on the Cortex-M images
 * (report_semihost.c), stdio on the host twin (report_host.c). No float formatting, so the M0
 * image needs no printf.
 */
#ifndef ARM_REPORT_H
#define ARM_REPORT_H

#include <stdint.h>

void report_text(const char *text);
void report_int(int64_t value);

#endif /* ARM_REPORT_H */
