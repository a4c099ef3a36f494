/*
 * coreq_test.h — the fixed-point core's cmocka groups (test_main.c runs them all). The shared
 * helpers (random source, sedan, table builder, analytic paths) are the float core's test
 * support (tests/unit/core/core_test.h), linked in unchanged.
 */
#ifndef COREQ_TEST_H
#define COREQ_TEST_H

#include "../core/core_test.h"

int run_fixed_tests(void);
int run_trig_tests(void);
int run_table_q_tests(void);
int run_nearest_q_tests(void);
int run_cycle_q_tests(void);
int run_predict_q_tests(void);
int run_convert_q_tests(void);
int run_errors_q_tests(void);
int run_cycle_aug_q_tests(void);

/** A Q value as a double (for comparisons with a double oracle). */
static inline double q_to_double(int64_t v, unsigned frac) { return ldexp((double)v, -(int)frac); }

#endif /* COREQ_TEST_H */
