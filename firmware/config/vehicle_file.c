/* vehicle_file.c — strict parser of the vehicle file (grammar and keys in vehicle_file.h). */
#include "vehicle_file.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_FILE_BYTES (64u * 1024u)
#define MAX_CHOICES 2
#define ARRAY_LEN LAT_N_STATES
/* Longest number token accepted; strtod needs a terminated copy of it. */
#define MAX_NUMBER_CHARS 40u

typedef enum {
    KEY_A, KEY_B, KEY_CF, KEY_CR, KEY_M, KEY_IZ, KEY_Q, KEY_R, KEY_METHOD, KEY_TS,
    KEY_V_MIN, KEY_V_MAX, KEY_GRID, KEY_GRID_STEP, KEY_MAX_STEER, KEY_MAX_STEER_RATE,
    KEY_PREVIEW_TIME, KEY_THETA_REF, KEY_ENGAGE_SPEED, KEY_COUNT
} key_id_t;

typedef enum { KIND_NUMBER, KIND_ARRAY, KIND_CHOICE } key_kind_t;

/* A numeric range; an open end excludes its bound. Unbounded ends use ±FLT_MAX (closed), which
 * also keeps every value representable as a finite float32. */
typedef struct {
    double lo, hi;
    bool lo_open, hi_open;
} range_t;

typedef struct {
    const char *name;
    key_kind_t kind;
    range_t range;                     /* KIND_NUMBER, KIND_ARRAY (each element) */
    const char *choices[MAX_CHOICES];  /* KIND_CHOICE: index = the enum value */
} key_spec_t;

#define UNBOUNDED ((double)FLT_MAX)
#define POSITIVE {0.0, UNBOUNDED, true, false}
#define NEGATIVE {-UNBOUNDED, 0.0, false, true}
#define NON_NEGATIVE {0.0, UNBOUNDED, false, false}

static const key_spec_t KEYS[KEY_COUNT] = {
    [KEY_A] = {"a", KIND_NUMBER, POSITIVE, {0}},
    [KEY_B] = {"b", KIND_NUMBER, POSITIVE, {0}},
    [KEY_CF] = {"cf", KIND_NUMBER, NEGATIVE, {0}},
    [KEY_CR] = {"cr", KIND_NUMBER, NEGATIVE, {0}},
    [KEY_M] = {"m", KIND_NUMBER, POSITIVE, {0}},
    [KEY_IZ] = {"iz", KIND_NUMBER, POSITIVE, {0}},
    [KEY_Q] = {"q", KIND_ARRAY, NON_NEGATIVE, {0}},
    [KEY_R] = {"r", KIND_NUMBER, POSITIVE, {0}},
    [KEY_METHOD] = {"method", KIND_CHOICE, {0}, {"care", "dare"}},
    [KEY_TS] = {"ts", KIND_NUMBER, {0.0, 1.0, true, false}, {0}},
    [KEY_V_MIN] = {"v_min", KIND_NUMBER, {0.0, 100.0, true, true}, {0}},
    [KEY_V_MAX] = {"v_max", KIND_NUMBER, {0.0, 100.0, true, false}, {0}},
    [KEY_GRID] = {"grid", KIND_CHOICE, {0}, {"auto", "uniform"}},
    [KEY_GRID_STEP] = {"grid_step", KIND_NUMBER, POSITIVE, {0}},
    [KEY_MAX_STEER] = {"max_steer", KIND_NUMBER, {0.0, 1.5707963267948966, true, true}, {0}},
    [KEY_MAX_STEER_RATE] = {"max_steer_rate", KIND_NUMBER, POSITIVE, {0}},
    [KEY_PREVIEW_TIME] = {"preview_time", KIND_NUMBER, {0.0, 5.0, false, false}, {0}},
    [KEY_THETA_REF] = {"theta_ref", KIND_CHOICE, {0}, {"seed", "apollo"}},
    [KEY_ENGAGE_SPEED] = {"engage_speed", KIND_NUMBER, POSITIVE, {0}},
};

/* What the lines said, before the cross-key checks. */
typedef struct {
    unsigned line[KEY_COUNT]; /* 1-based line of the key, 0 = absent */
    float value[KEY_COUNT][ARRAY_LEN];
    unsigned choice[KEY_COUNT];
} parsed_t;

/* A cursor over one line. */
typedef struct {
    const char *p, *end;
} cursor_t;

static void report(char *err, size_t err_len, const char *fmt, ...)
{
    if (err == NULL || err_len == 0u) {
        return;
    }
    va_list ap;
    va_start(ap, fmt);
    (void)vsnprintf(err, err_len, fmt, ap);
    va_end(ap);
}

static void skip_blanks(cursor_t *c)
{
    while (c->p < c->end && (*c->p == ' ' || *c->p == '\t')) {
        c->p++;
    }
}

static bool at_line_end(cursor_t *c)
{
    skip_blanks(c);
    return c->p == c->end || *c->p == '#';
}

static bool is_digit(char ch) { return ch >= '0' && ch <= '9'; }

static bool is_key_char(char ch)
{
    return is_digit(ch) || (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || ch == '_' ||
           ch == '-';
}

static size_t skip_digits(const char *s, const char *end)
{
    size_t n = 0;
    while (s + n < end && is_digit(s[n])) {
        n++;
    }
    return n;
}

/* [+-]? digits ('.' digits)? ([eE] [+-]? digits)? — no inf, nan, hex or bare '.5'. */
static bool scan_number(cursor_t *c, double *out)
{
    const char *s = c->p;
    const char *q = s;
    if (q < c->end && (*q == '+' || *q == '-')) {
        q++;
    }
    size_t n = skip_digits(q, c->end);
    if (n == 0u) {
        return false;
    }
    q += n;
    if (q < c->end && *q == '.') {
        n = skip_digits(q + 1, c->end);
        if (n == 0u) {
            return false;
        }
        q += 1u + n;
    }
    if (q < c->end && (*q == 'e' || *q == 'E')) {
        q++;
        if (q < c->end && (*q == '+' || *q == '-')) {
            q++;
        }
        n = skip_digits(q, c->end);
        if (n == 0u) {
            return false;
        }
        q += n;
    }
    const size_t len = (size_t)(q - s);
    if (len >= MAX_NUMBER_CHARS) {
        return false;
    }
    char buf[MAX_NUMBER_CHARS];
    memcpy(buf, s, len);
    buf[len] = '\0';
    errno = 0;
    const double v = strtod(buf, NULL);
    /* ERANGE on underflow still gives a usable (tiny) value; the range check then decides */
    if (!isfinite(v)) {
        return false;
    }
    *out = v;
    c->p = q;
    return true;
}

static bool in_range(const range_t *r, double v)
{
    const bool lo_ok = r->lo_open ? v > r->lo : v >= r->lo;
    const bool hi_ok = r->hi_open ? v < r->hi : v <= r->hi;
    return lo_ok && hi_ok;
}

static void describe_range(const range_t *r, char *buf, size_t len)
{
    const bool lo_bounded = r->lo > -UNBOUNDED;
    const bool hi_bounded = r->hi < UNBOUNDED;
    if (lo_bounded && hi_bounded) {
        (void)snprintf(buf, len, "in %c%.9g, %.9g%c", r->lo_open ? '(' : '[', r->lo, r->hi,
                       r->hi_open ? ')' : ']');
    } else if (lo_bounded) {
        (void)snprintf(buf, len, "%s %.9g", r->lo_open ? ">" : ">=", r->lo);
    } else {
        (void)snprintf(buf, len, "%s %.9g", r->hi_open ? "<" : "<=", r->hi);
    }
}

/* Convert to float32 and range-check that value. */
static bool store_number(const key_spec_t *k, double v, float *dst, const char *where, char *err,
                         size_t err_len)
{
    char text[64];
    describe_range(&k->range, text, sizeof text);
    const float f = (fabs(v) <= (double)FLT_MAX) ? (float)v : (v > 0.0 ? INFINITY : -INFINITY);
    if (!isfinite(f) || !in_range(&k->range, (double)f)) {
        report(err, err_len, "%s key '%s': must be %s (got %.9g)", where, k->name, text, v);
        return false;
    }
    *dst = f;
    return true;
}

static bool parse_array(cursor_t *c, const key_spec_t *k, float dst[ARRAY_LEN],
                        const char *where, char *err, size_t err_len)
{
    if (c->p == c->end || *c->p != '[') {
        report(err, err_len, "%s key '%s': expected [n, n, n, n]", where, k->name);
        return false;
    }
    c->p++;
    for (unsigned i = 0; i < ARRAY_LEN; i++) {
        skip_blanks(c);
        double v;
        if (!scan_number(c, &v)) {
            report(err, err_len, "%s key '%s': element %u: expected a number", where, k->name,
                   i + 1u);
            return false;
        }
        if (!store_number(k, v, &dst[i], where, err, err_len)) {
            return false;
        }
        skip_blanks(c);
        const char want = i + 1u < ARRAY_LEN ? ',' : ']';
        if (c->p == c->end || *c->p != want) {
            report(err, err_len, "%s key '%s': expected exactly %u numbers in [ ]", where,
                   k->name, (unsigned)ARRAY_LEN);
            return false;
        }
        c->p++;
    }
    return true;
}

static bool parse_choice(cursor_t *c, const key_spec_t *k, unsigned *dst, const char *where,
                         char *err, size_t err_len)
{
    const bool opened = c->p < c->end && *c->p == '"';
    const char *s = opened ? c->p + 1 : c->p;
    const char *q = s;
    while (opened && q < c->end && *q != '"' && *q != '\\' && (unsigned char)*q >= 0x20u) {
        q++;
    }
    if (!opened || q == c->end || *q != '"') {
        report(err, err_len, "%s key '%s': expected \"%s\" or \"%s\"", where, k->name,
               k->choices[0], k->choices[1]);
        return false;
    }
    const size_t len = (size_t)(q - s);
    c->p = q + 1;
    for (unsigned i = 0; i < MAX_CHOICES; i++) {
        if (strlen(k->choices[i]) == len && memcmp(k->choices[i], s, len) == 0) {
            *dst = i;
            return true;
        }
    }
    report(err, err_len, "%s key '%s': expected \"%s\" or \"%s\" (got \"%.*s\")", where, k->name,
           k->choices[0], k->choices[1], (int)(len > 32u ? 32u : len), s);
    return false;
}

static bool find_key(const char *s, size_t len, key_id_t *id)
{
    for (unsigned i = 0; i < KEY_COUNT; i++) {
        if (strlen(KEYS[i].name) == len && memcmp(KEYS[i].name, s, len) == 0) {
            *id = (key_id_t)i;
            return true;
        }
    }
    return false;
}

static bool parse_line(cursor_t c, unsigned line_no, const char *name, parsed_t *ps, char *err,
                       size_t err_len)
{
    char where[160];
    (void)snprintf(where, sizeof where, "%s:%u:", name, line_no);
    if (at_line_end(&c)) {
        return true;
    }
    const char *key = c.p;
    while (c.p < c.end && is_key_char(*c.p)) {
        c.p++;
    }
    const size_t key_len = (size_t)(c.p - key);
    const int shown = (int)(key_len > 32u ? 32u : key_len);
    if (key_len == 0u) {
        report(err, err_len, "%s expected 'key = value' (sections and other TOML are not "
               "supported)", where);
        return false;
    }
    key_id_t id;
    if (!find_key(key, key_len, &id)) {
        report(err, err_len, "%s unknown key '%.*s' (keys are lower case, see "
               "tables/README.md)", where, shown, key);
        return false;
    }
    const key_spec_t *k = &KEYS[id];
    if (ps->line[id] != 0u) {
        report(err, err_len, "%s key '%s': duplicate (first set on line %u)", where, k->name,
               ps->line[id]);
        return false;
    }
    skip_blanks(&c);
    if (c.p == c.end || *c.p != '=') {
        report(err, err_len, "%s key '%s': expected '=' after the key", where, k->name);
        return false;
    }
    c.p++;
    skip_blanks(&c);
    bool ok = false;
    switch (k->kind) {
    case KIND_NUMBER: {
        double v;
        if (!scan_number(&c, &v)) {
            report(err, err_len, "%s key '%s': expected a number", where, k->name);
        } else {
            ok = store_number(k, v, &ps->value[id][0], where, err, err_len);
        }
        break;
    }
    case KIND_ARRAY:
        ok = parse_array(&c, k, ps->value[id], where, err, err_len);
        break;
    case KIND_CHOICE:
        ok = parse_choice(&c, k, &ps->choice[id], where, err, err_len);
        break;
    }
    if (!ok) {
        return false;
    }
    if (!at_line_end(&c)) {
        report(err, err_len, "%s key '%s': unexpected text after the value", where, k->name);
        return false;
    }
    ps->line[id] = line_no;
    return true;
}

/* Checks that involve two keys, and the presence rules. */
static bool check_keys(const parsed_t *ps, const char *name, char *err, size_t err_len)
{
    const bool uniform = ps->line[KEY_GRID] != 0u && ps->choice[KEY_GRID] == VEHICLE_GRID_UNIFORM;
    for (unsigned i = 0; i < KEY_COUNT; i++) {
        if (i == KEY_GRID_STEP && !uniform) {
            continue;
        }
        if (ps->line[i] == 0u) {
            report(err, err_len, "%s: missing key '%s'%s", name, KEYS[i].name,
                   i == KEY_GRID_STEP ? " (required with grid = \"uniform\")" : "");
            return false;
        }
    }
    if (!uniform && ps->line[KEY_GRID_STEP] != 0u) {
        report(err, err_len, "%s:%u: key 'grid_step': only allowed with grid = \"uniform\"", name,
               ps->line[KEY_GRID_STEP]);
        return false;
    }
    const float v_min = ps->value[KEY_V_MIN][0];
    const float v_max = ps->value[KEY_V_MAX][0];
    if (!(v_max > v_min)) {
        report(err, err_len, "%s:%u: key 'v_max': must be > v_min = %.9g (got %.9g)", name,
               ps->line[KEY_V_MAX], (double)v_min, (double)v_max);
        return false;
    }
    const float engage = ps->value[KEY_ENGAGE_SPEED][0];
    if (engage < v_min || engage > v_max) {
        report(err, err_len, "%s:%u: key 'engage_speed': must be in [v_min, v_max] = "
               "[%.9g, %.9g] (got %.9g)", name, ps->line[KEY_ENGAGE_SPEED], (double)v_min,
               (double)v_max, (double)engage);
        return false;
    }
    if (uniform) {
        /* the grid must land on v_max: (v_max − v_min)/grid_step an integer, to 1e-6 */
        const double steps = ((double)v_max - (double)v_min) / (double)ps->value[KEY_GRID_STEP][0];
        if (steps < 1.0 - 1e-6 || fabs(steps - round(steps)) > 1e-6 * fmax(1.0, steps)) {
            report(err, err_len, "%s:%u: key 'grid_step': must divide v_max - v_min = %.9g "
                   "into a whole number of steps (got %.9g steps)", name,
                   ps->line[KEY_GRID_STEP], (double)v_max - (double)v_min, steps);
            return false;
        }
    }
    return true;
}

static void fill(const parsed_t *ps, vehicle_file_t *out)
{
    out->vehicle = (lat_vehicle_t){
        .a_m = ps->value[KEY_A][0],
        .b_m = ps->value[KEY_B][0],
        .cf_n_rad = ps->value[KEY_CF][0],
        .cr_n_rad = ps->value[KEY_CR][0],
        .m_kg = ps->value[KEY_M][0],
        .iz_kg_m2 = ps->value[KEY_IZ][0],
        .max_steer_rad = ps->value[KEY_MAX_STEER][0],
        .max_steer_rate_rad_s = ps->value[KEY_MAX_STEER_RATE][0],
        .preview_time_s = ps->value[KEY_PREVIEW_TIME][0],
        .engage_speed_m_s = ps->value[KEY_ENGAGE_SPEED][0],
        .theta_ref = ps->choice[KEY_THETA_REF] == 0u ? LAT_THETA_REF_SEED : LAT_THETA_REF_APOLLO,
    };
    memcpy(out->q, ps->value[KEY_Q], sizeof out->q);
    out->r = ps->value[KEY_R][0];
    out->method = ps->choice[KEY_METHOD] == 0u ? LAT_METHOD_CARE : LAT_METHOD_DARE;
    out->ts_s = ps->value[KEY_TS][0];
    out->v_min_m_s = ps->value[KEY_V_MIN][0];
    out->v_max_m_s = ps->value[KEY_V_MAX][0];
    out->grid = ps->choice[KEY_GRID] == 0u ? VEHICLE_GRID_AUTO : VEHICLE_GRID_UNIFORM;
    out->grid_step_m_s = out->grid == VEHICLE_GRID_UNIFORM ? ps->value[KEY_GRID_STEP][0] : 0.0f;
}

bool vehicle_file_parse(const char *text, size_t len, const char *name, vehicle_file_t *out,
                        char *err, size_t err_len)
{
    memset(out, 0, sizeof *out);
    report(err, err_len, "%s", "");
    parsed_t ps;
    memset(&ps, 0, sizeof ps);
    const char *end = text + len;
    unsigned line_no = 0;
    for (const char *line = text; line < end;) {
        line_no++;
        const char *eol = memchr(line, '\n', (size_t)(end - line));
        size_t line_len = eol == NULL ? (size_t)(end - line) : (size_t)(eol - line);
        const char *next = line + line_len + (eol == NULL ? 0u : 1u);
        if (line_len > 0u && line[line_len - 1u] == '\r') {
            line_len--;
        }
        if (memchr(line, '\0', line_len) != NULL) {
            report(err, err_len, "%s:%u: NUL byte in the text", name, line_no);
            return false;
        }
        if (!parse_line((cursor_t){line, line + line_len}, line_no, name, &ps, err, err_len)) {
            return false;
        }
        line = next;
    }
    if (!check_keys(&ps, name, err, err_len)) {
        return false;
    }
    fill(&ps, out);
    return true;
}

bool vehicle_file_load(const char *path, vehicle_file_t *out, char *err, size_t err_len)
{
    memset(out, 0, sizeof *out);
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        report(err, err_len, "%s: cannot open: %s", path, strerror(errno));
        return false;
    }
    /* one byte more than allowed, so an oversized file is told apart from a full one */
    char *buf = malloc(MAX_FILE_BYTES + 1u);
    if (buf == NULL) {
        (void)fclose(f);
        report(err, err_len, "%s: out of memory", path);
        return false;
    }
    const size_t n = fread(buf, 1, MAX_FILE_BYTES + 1u, f);
    const bool read_error = ferror(f) != 0;
    const int saved_errno = errno;
    (void)fclose(f);
    bool ok = false;
    if (read_error) {
        report(err, err_len, "%s: cannot read: %s", path, strerror(saved_errno));
    } else if (n > MAX_FILE_BYTES) {
        report(err, err_len, "%s: larger than %u bytes", path, MAX_FILE_BYTES);
    } else {
        ok = vehicle_file_parse(buf, n, path, out, err, err_len);
    }
    free(buf);
    return ok;
}

static bool same_float(float x, float y) { return memcmp(&x, &y, sizeof x) == 0; }

bool vehicle_file_matches_table(const vehicle_file_t *vf, const lat_table_t *t, char *why,
                                size_t why_len)
{
    const lat_table_params_t *p = &t->params;
    const struct {
        const char *name;
        float table, file;
    } fields[] = {
        {"a", p->a_m, vf->vehicle.a_m},          {"b", p->b_m, vf->vehicle.b_m},
        {"cf", p->cf_n_rad, vf->vehicle.cf_n_rad}, {"cr", p->cr_n_rad, vf->vehicle.cr_n_rad},
        {"m", p->m_kg, vf->vehicle.m_kg},        {"iz", p->iz_kg_m2, vf->vehicle.iz_kg_m2},
        {"q[1]", p->q[0], vf->q[0]},             {"q[2]", p->q[1], vf->q[1]},
        {"q[3]", p->q[2], vf->q[2]},             {"q[4]", p->q[3], vf->q[3]},
        {"r", p->r, vf->r},                      {"ts", p->ts_s, vf->ts_s},
        {"v_min", t->v_min_m_s, vf->v_min_m_s},  {"v_max", t->v_max_m_s, vf->v_max_m_s},
    };
    if (p->method != vf->method) {
        report(why, why_len, "method: table %s, vehicle file %s",
               p->method == LAT_METHOD_CARE ? "care" : "dare",
               vf->method == LAT_METHOD_CARE ? "care" : "dare");
        return false;
    }
    for (size_t i = 0; i < sizeof fields / sizeof fields[0]; i++) {
        if (!same_float(fields[i].table, fields[i].file)) {
            report(why, why_len, "%s: table %.9g, vehicle file %.9g", fields[i].name,
                   (double)fields[i].table, (double)fields[i].file);
            return false;
        }
    }
    report(why, why_len, "%s", "");
    return true;
}
