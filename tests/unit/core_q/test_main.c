/* test_main.c — runs every cmocka group of the fixed-point core; exit status = failures. */
#include "coreq_test.h"

int main(void)
{
    return run_fixed_tests() + run_trig_tests() + run_table_q_tests() + run_nearest_q_tests() +
           run_cycle_q_tests() + run_predict_q_tests() + run_convert_q_tests() +
           run_errors_q_tests() + run_cycle_aug_q_tests();
}
