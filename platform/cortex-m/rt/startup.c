/*
 * startup.c — the minimal Cortex-M run-time for the test images: the vector table, a reset
 * handler that copies .data from flash, zeroes .bss, turns the FPU on when the build has one,
 * calls main() and reports its result over semihosting; every fault ends the run as failed.
 * Symbols come from sections.ld.
 */
#include <stdint.h>
#include <string.h>

#include "semihost.h"

extern uint32_t __data_load[], __data_start[], __data_end[], __bss_start[], __bss_end[];
extern uint32_t __stack_top[];

int main(void);

_Noreturn void reset_handler(void);
_Noreturn void fault_handler(void);

_Noreturn void fault_handler(void)
{
    semihost_write0("fault: the test image crashed\n");
    semihost_exit(false);
}

_Noreturn void reset_handler(void)
{
#if defined(__ARM_FP)
    /* CPACR: full access to coprocessors 10 and 11 (the FPU) before any float instruction */
    volatile uint32_t *const cpacr = (volatile uint32_t *)0xE000ED88u;
    *cpacr |= 0xFu << 20;
    __asm__ volatile("dsb\n\tisb" ::: "memory");
#endif
    memcpy(__data_start, __data_load, (size_t)((char *)__data_end - (char *)__data_start));
    memset(__bss_start, 0, (size_t)((char *)__bss_end - (char *)__bss_start));
    semihost_exit(main() == 0);
}

/* initial SP, reset, then NMI … SysTick (ARMv6-M and ARMv7-M share the first 16 entries) */
__attribute__((section(".vectors"), used)) static void (*const vectors[16])(void) = {
    (void (*)(void))(uintptr_t)__stack_top,
    reset_handler,
    fault_handler, /* NMI */
    fault_handler, /* HardFault */
    fault_handler, /* MemManage (v7-M) */
    fault_handler, /* BusFault (v7-M) */
    fault_handler, /* UsageFault (v7-M) */
    0, 0, 0, 0,
    fault_handler, /* SVCall */
    fault_handler, /* DebugMonitor */
    0,
    fault_handler, /* PendSV */
    fault_handler, /* SysTick */
};
