/* mps2-an386.ld — qemu-system-arm -M mps2-an386 (Cortex-M4F): 4 MiB SSRAM1 at 0 as flash,
 * 4 MiB SSRAM2/3 at 0x20000000 as RAM. */
MEMORY
{
    FLASH (rx) : ORIGIN = 0x00000000, LENGTH = 4M
    RAM (rwx)  : ORIGIN = 0x20000000, LENGTH = 4M
}
INCLUDE sections.ld
