/*
 * lat_finite.h — are all of n floats finite (the table's rows and certificate, the cycle's
 * errors): one helper for the core's modules.
 */
#ifndef LAT_FINITE_H
#define LAT_FINITE_H

#include <stdbool.h>
#include <stddef.h>

/** true when v[0..n−1] are all finite (n = 0: true). Pure, O(n). */
bool lat_all_finite(const float *v, size_t n);

#endif /* LAT_FINITE_H */
