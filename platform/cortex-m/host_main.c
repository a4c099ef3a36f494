/*
 * host_main.c — the MCU main loop (mcu_app.h) built for the host: the same stream and flash
 * image as files, stdio for the ports. Used to compare a Cortex-M image with the host's build
 * of the same app (the fixed-core Cortex-M0 against the host's fixed core).
 *   mcu-app-host FLASH.img IN.bin OUT.bin
 */
#include <stdio.h>
#include <stdlib.h>

#include "mcu_app.h"

static bool file_read(void *ctx, void *buf, uint32_t len)
{
    return fread(buf, 1, len, ctx) == len;
}

static bool file_write(void *ctx, const void *buf, uint32_t len)
{
    return fwrite(buf, 1, len, ctx) == len;
}

int main(int argc, char **argv)
{
    if (argc != 4) {
        fprintf(stderr, "usage: mcu-app-host FLASH.img IN.bin OUT.bin\n");
        return 1;
    }
    static uint8_t flash[1u << 20];
    FILE *img = fopen(argv[1], "rb");
    FILE *in = fopen(argv[2], "rb");
    FILE *out = fopen(argv[3], "wb");
    if (img == NULL || in == NULL || out == NULL) {
        perror("mcu-app-host");
        return 1;
    }
    const size_t n = fread(flash, 1, sizeof flash, img);
    fclose(img);
    const frame_port_t rx = {in, file_read, NULL}, tx = {out, NULL, file_write};
    mcu_app_report_t rep;
    char err[128];
    const mcu_app_status_t st = mcu_app_run(&rx, &tx, flash, (uint32_t)n, NULL, &rep, err,
                                            sizeof err);
    fclose(in);
    if (fclose(out) != 0 || st != MCU_APP_OK) {
        fprintf(stderr, "mcu-app-host: %s\n", st != MCU_APP_OK ? err : "write error");
        return 1;
    }
    printf("mcu-app-host: table from slot %c, %u frames in, %u cycles\n",
           rep.table_slot == 0u ? 'A' : 'B', (unsigned)rep.frames_in, (unsigned)rep.cycles);
    return 0;
}
