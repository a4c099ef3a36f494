/* candump_log.c — see candump_log.h. */
#include "candump_log.h"

#include <ctype.h>
#include <stdlib.h>
#include <string.h>

static int hex_value(char c)
{
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    c = (char)tolower((unsigned char)c);
    return (c >= 'a' && c <= 'f') ? c - 'a' + 10 : -1;
}

candump_status_t candump_parse_line(const char *line, candump_frame_t *out)
{
    while (*line == ' ' || *line == '\t') {
        line++;
    }
    if (*line == '\0' || *line == '\n' || *line == '#') {
        return CANDUMP_BLANK;
    }
    if (*line != '(') {
        return CANDUMP_MALFORMED;
    }
    char *end;
    out->time_s = strtod(line + 1, &end);
    if (end == line + 1 || *end != ')') {
        return CANDUMP_MALFORMED;
    }
    const char *p = end + 1;
    while (*p == ' ') {
        p++;
    }
    const char *iface_end = strchr(p, ' ');
    if (iface_end == NULL || iface_end == p) {
        return CANDUMP_MALFORMED;
    }
    p = iface_end + 1;
    const unsigned long id = strtoul(p, &end, 16);
    const size_t id_digits = (size_t)(end - p);
    if ((id_digits != 3u && id_digits != 8u) || *end != '#' || id > 0x1FFFFFFFul) {
        return CANDUMP_MALFORMED;
    }
    p = end + 1;
    if (*p == '#' || *p == 'R' || *p == 'r') {
        return CANDUMP_UNSUPPORTED;
    }
    uint8_t len = 0;
    for (;;) {
        const int hi = hex_value(p[0]);
        if (hi < 0) {
            break;
        }
        const int lo = hex_value(p[1]);
        if (lo < 0 || len == 8u) {
            return CANDUMP_MALFORMED;
        }
        out->data[len++] = (uint8_t)(hi * 16 + lo);
        p += 2;
    }
    while (*p == ' ' || *p == '\r' || *p == '\n') {
        p++;
    }
    /* python-can's writer appends the direction, T (sent by the logger's host) or R. */
    if ((*p == 'T' || *p == 'R') && (p[1] == '\0' || p[1] == '\r' || p[1] == '\n')) {
        p++;
        while (*p == '\r' || *p == '\n') {
            p++;
        }
    }
    if (*p != '\0') {
        return CANDUMP_MALFORMED;
    }
    out->id = (uint32_t)id;
    out->len = len;
    return CANDUMP_OK;
}
