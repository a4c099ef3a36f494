# mk/06-libc-fault.mk — libc calls that fail on demand in a test program (tests/unit/common/:
# libc_fault.h), for the error paths no real file, folder or device reaches (a read failing after
# its open succeeded, close reporting EIO, malloc or pthread_create failing). A module's tests
# add LIBC_FAULT_SRC to their sources, LIBC_FAULT_INC to their flags and LIBC_FAULT_LDFLAGS to
# their libraries: ld's --wrap routes those calls of the program's own objects through it.
LIBC_FAULT_SRC := tests/unit/common/libc_fault.c
LIBC_FAULT_INC := -Itests/unit/common
LIBC_FAULT_LDFLAGS := -Wl,--wrap=malloc,--wrap=calloc,--wrap=pthread_create,--wrap=read \
                      -Wl,--wrap=pread,--wrap=pwrite,--wrap=fstat,--wrap=close
