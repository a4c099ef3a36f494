/* test_main.c — runs every cmocka group of the core's unit tests; exit status = failures. */
#include "core_test.h"

int main(void)
{
    int failed = 0;
    failed += run_table_tests();
    failed += run_table_bounds_tests();
    failed += run_angle_tests();
    failed += run_trig_tests();
    failed += run_model_tests();
    failed += run_predict_tests();
    failed += run_nearest_tests();
    failed += run_errors_tests();
    failed += run_feedforward_tests();
    failed += run_output_tests();
    failed += run_cycle_tests();
    failed += run_cycle_actuator_tests();
    failed += run_actuator_tests();
    failed += run_vehicle_tests();
    failed += run_target_tests();
    return failed == 0 ? 0 : 1;
}
