/* flash_region.S — the table flash region (flash_region.h). Built with
 * -DLATCTL_FLASH_IMAGE_PATH='"build/mcu/flash.img"' (a latctl-flash slot image). */
        .section .rodata.latctl_flash_region, "a"
        .balign 16
        .global latctl_flash_region
        .type latctl_flash_region, %object
latctl_flash_region:
        .incbin LATCTL_FLASH_IMAGE_PATH
latctl_flash_region_end:
        .size latctl_flash_region, latctl_flash_region_end - latctl_flash_region

        .section .rodata.latctl_flash_region_bytes, "a"
        .balign 4
        .global latctl_flash_region_bytes
        .type latctl_flash_region_bytes, %object
latctl_flash_region_bytes:
        .word latctl_flash_region_end - latctl_flash_region
        .size latctl_flash_region_bytes, 4

#if defined(__linux__) && defined(__ELF__)
        .section .note.GNU-stack, "", %progbits
#endif
