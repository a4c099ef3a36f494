/*
 * builtin_table.h — the default gain table linked into the program, as an MCU image holds it.
 *
 * builtin_table.S places tables/sedan.bin (LATCTL_BUILTIN_TABLE_PATH at build time) at the start
 * of a read-only section of its own, LATCTL_BUILTIN_TABLE_SECTION, padded with zeros to exactly
 * LATCTL_BUILTIN_TABLE_CAPACITY bytes. The table's own header (total_bytes at offset 8) says how
 * much of it is the table, so a built program takes another table without relinking:
 *
 *   cp other.bin pad.bin && truncate -s 65536 pad.bin
 *   objcopy --update-section .latctl_gain_table=pad.bin latctld latctld.other
 *
 * (The name is not ".rodata.*": the host linker would merge that into .rodata and objcopy could
 * no longer find it. An MCU linker script places the section wherever its flash map wants.)
 */
#ifndef BUILTIN_TABLE_H
#define BUILTIN_TABLE_H

#ifndef __ASSEMBLER__
#include <stdint.h>
#endif

#define LATCTL_BUILTIN_TABLE_SECTION ".latctl_gain_table"
#define LATCTL_BUILTIN_TABLE_CAPACITY 65536 /* bytes; no suffix: builtin_table.S uses it too */

#ifndef __ASSEMBLER__
/** The section's bytes: a gain table image then zero padding. 16-byte aligned, read-only. */
extern const uint8_t latctl_builtin_table[LATCTL_BUILTIN_TABLE_CAPACITY];
#endif

#endif /* BUILTIN_TABLE_H */
