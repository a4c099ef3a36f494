/*
 * mcu_main.c — the Cortex-M image's entry (platform/cortex-m/rt/startup.c calls main): the app
 * replays
 * the frame stream mcu-in.bin and writes its frames to mcu-out.bin (semihosting files in the
 * directory qemu runs in), reports on the console and exits with the run's status. The app's
 * share of every sample (its frames and its cycle, not the semihosting I/O) is counted with
 * SysTick: instructions under qemu -icount shift=0 (systick_meter.h).
 */
#include "flash_region.h"
#include "mcu_app.h"
#include "semihost.h"
#include "semihost_file.h"
#include "systick_meter.h"

int main(void)
{
    semihost_file_t in, out;
    if (!semihost_file_open(&in, "mcu-in.bin", false) ||
        !semihost_file_open(&out, "mcu-out.bin", true)) {
        semihost_write0("mcu: cannot open mcu-in.bin / mcu-out.bin\n");
        return 1;
    }
    const frame_port_t rx = semihost_file_port(&in), tx = semihost_file_port(&out);
    mcu_app_report_t rep;
    char err[128];
    systick_meter_start();
    const mcu_app_clock_t clock = {systick_meter_now, systick_meter_since};
    const mcu_app_status_t st = mcu_app_run(&rx, &tx, latctl_flash_region,
                                            latctl_flash_region_bytes, &clock, &rep, err,
                                            sizeof err);
    semihost_file_close(&out);
    semihost_file_close(&in);
    if (st != MCU_APP_OK) {
        semihost_write0("mcu: ");
        semihost_write0(err);
        semihost_write0("\n");
        return 1;
    }
    semihost_write0("mcu: table from slot ");
    semihost_write0(rep.table_slot == 0u ? "A" : "B");
    semihost_write0(", ");
    semihost_write_int(rep.frames_in);
    semihost_write0(" frames in, ");
    semihost_write_int(rep.cycles);
    semihost_write0(" cycles\n");
    semihost_write0("mcu: app instructions per cycle (qemu -icount shift=0): mean ");
    semihost_write_int((int64_t)(systick_meter_instructions(rep.app_ticks) / rep.cycles));
    semihost_write0(", max ");
    semihost_write_int((int64_t)systick_meter_instructions(rep.max_cycle_ticks));
    semihost_write0(", first ");
    semihost_write_int((int64_t)systick_meter_instructions(rep.first_cycle_ticks));
    semihost_write0("\n");
    return 0;
}
