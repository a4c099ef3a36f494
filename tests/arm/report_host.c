/* report_host.c — report.h over stdio, for the host build of the vector runner. */
#include "report.h"

#include <inttypes.h>
#include <stdio.h>

void report_text(const char *text) { fputs(text, stdout); }

void report_int(int64_t value) { printf("%" PRId64, value); }
