/*
 * lat_angle.h — angle constants and wrapping to the project's range (−π, π].
 */
#ifndef LAT_ANGLE_H
#define LAT_ANGLE_H

/** π rounded to float32 (3.14159274…, 8.7e-8 above π): the bounds of the wrapped range. */
#define LAT_PI_F 3.14159265358979f
#define LAT_TWO_PI_F 6.28318530717959f

/**
 * `angle_rad` wrapped to (−LAT_PI_F, LAT_PI_F]: a value already inside is returned unchanged
 * (bit-exact); otherwise the nearest multiple of the exact 2π is removed (three-part constant),
 * so the result is within ~2 ulps of the exact reduction for |angle| < 25 000 rad. (So −LAT_PI_F,
 * which is just below −π, maps to −LAT_PI_F + 2π = 3.1415925, not to +LAT_PI_F.) NaN and ±inf
 * give NaN. Pure; cost: one division, a roundf and a few multiplies.
 */
float lat_angle_wrap(float angle_rad);

#endif /* LAT_ANGLE_H */
