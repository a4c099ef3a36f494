/*
 * vehicle_file_load.h — a vehicle file from the file system (the portable parser is
 * firmware/config/vehicle_file.h; an MCU gets its text from elsewhere).
 */
#ifndef VEHICLE_FILE_LOAD_H
#define VEHICLE_FILE_LOAD_H

#include <stdbool.h>
#include <stddef.h>

#include "vehicle_file.h"

/** Largest vehicle file read, bytes. */
#define VEHICLE_FILE_MAX_BYTES 65536u

/**
 * Read the file at `path` (at most VEHICLE_FILE_MAX_BYTES) and parse it as vehicle_file_parse
 * does; I/O errors are reported the same way ("PATH: cannot open: No such file or directory").
 * One heap buffer for the read, freed before returning.
 */
bool vehicle_file_load(const char *path, vehicle_file_t *out, char *err, size_t err_len);

#endif /* VEHICLE_FILE_LOAD_H */
