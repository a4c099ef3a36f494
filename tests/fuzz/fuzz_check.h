/*
 * fuzz_check.h — the one assertion the fuzz targets use: a broken invariant prints what broke
 * and traps, which libFuzzer reports as a crash with the input that caused it.
 */
#ifndef FUZZ_CHECK_H
#define FUZZ_CHECK_H

#include <stdio.h>

#define FUZZ_CHECK(cond)                                                                       \
    do {                                                                                       \
        if (!(cond)) {                                                                         \
            fprintf(stderr, "invariant broken: %s (%s:%d)\n", #cond, __FILE__, __LINE__);      \
            __builtin_trap();                                                                  \
        }                                                                                      \
    } while (0)

#endif /* FUZZ_CHECK_H */
