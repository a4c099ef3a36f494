/* lat_finite.c — all-finite check of a float array (see lat_finite.h). */
#include "lat_finite.h"

#include <math.h>

bool lat_all_finite(const float *v, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(v[i])) {
            return false;
        }
    }
    return true;
}
