/* report_semihost.c — report.h over ARM semihosting (platform/cortex-m/rt/semihost.h). */
#include "report.h"

#include "semihost.h"

void report_text(const char *text) { semihost_write0(text); }

void report_int(int64_t value) { semihost_write_int(value); }
