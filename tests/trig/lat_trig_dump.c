/*
 * lat_trig_dump — lat_sincos over a file of float32 arguments, for tests/python/test_lat_trig.py.
 *   lat-trig-dump IN OUT   IN: n little-endian float32 arguments; OUT: n (sin, cos) float32 pairs
 * Exit status 0, or 1 with a message on an I/O error.
 */
#include <stdio.h>

#include "lat_trig.h"

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: lat-trig-dump IN.f32 OUT.f32\n");
        return 1;
    }
    FILE *in = fopen(argv[1], "rb");
    FILE *out = fopen(argv[2], "wb");
    if (in == NULL || out == NULL) {
        perror(in == NULL ? argv[1] : argv[2]);
        return 1;
    }
    float x;
    int rc = 0;
    while (fread(&x, sizeof x, 1, in) == 1) {
        const lat_sincos_t r = lat_sincos(x);
        const float pair[2] = {r.sin, r.cos};
        if (fwrite(pair, sizeof pair, 1, out) != 1) {
            rc = 1;
            break;
        }
    }
    if (ferror(in) || fclose(out) != 0) {
        rc = 1;
    }
    fclose(in);
    if (rc != 0) {
        fprintf(stderr, "lat-trig-dump: I/O error\n");
    }
    return rc;
}
