/* vehicle_file.c — strict parser of the vehicle file (grammar and keys in vehicle_file.h). */
#include "vehicle_file.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_CHOICES 3u
#define MAX_VALUES (LAT_TABLE_MAX_WEIGHTS * LAT_N_STATES)
/* Longest number token accepted; strtod needs a terminated copy of it. */
#define MAX_NUMBER_CHARS 40u

typedef enum {
    KEY_A, KEY_B, KEY_CF, KEY_CR, KEY_M, KEY_IZ, KEY_WEIGHT_SPEEDS, KEY_Q, KEY_R, KEY_METHOD,
    KEY_TS, KEY_ACTUATOR_DELAY, KEY_ACTUATOR_LAG, KEY_V_MIN, KEY_V_MAX, KEY_GRID, KEY_GRID_STEP,
    KEY_MAX_STEER, KEY_MAX_STEER_RATE, KEY_PREVIEW_TIME, KEY_THETA_REF, KEY_ENGAGE_SPEED,
    KEY_MAX_FEEDBACK_LAT_ERROR, KEY_MIN_DELAY_MARGIN, KEY_MIN_STIFFNESS_FACTOR_RANGE,
    KEY_ENGAGE_BLEND_TIME, KEY_ENGAGE_MAX_LAT_ERROR, KEY_ENGAGE_MAX_HEADING_ERROR,
    KEY_DRIVER_TORQUE_THRESHOLD, KEY_DRIVER_OVERRIDE_TIME, KEY_DRIVER_RELEASE_TIME,
    KEY_ACTUATOR_MISMATCH_TOLERANCE, KEY_ACTUATOR_MISMATCH_TIME, KEY_MAX_LAT_ACCEL,
    KEY_MAX_LAT_JERK, KEY_COUNT
} key_id_t;

typedef enum {
    KIND_NUMBER,      /* n */
    KIND_LIST,        /* [n, …] with min_len … max_len numbers */
    KIND_NUMBER_LIST, /* n, or [n, …] with 1 … max_len numbers */
    KIND_ROWS,        /* [n × row_len], or [[n × row_len], …] with 1 … max_len rows */
    KIND_CHOICE,
} key_kind_t;

/* A numeric range; an open end excludes its bound. Unbounded ends use ±FLT_MAX (closed), which
 * also keeps every value representable as a finite float32. */
typedef struct {
    double lo, hi;
    bool lo_open, hi_open;
} range_t;

typedef struct {
    const char *name;
    key_kind_t kind;
    range_t range;                     /* every number of the key */
    const char *choices[MAX_CHOICES];  /* KIND_CHOICE: index = the enum value; NULL ends */
    unsigned min_len, max_len;         /* KIND_LIST (numbers), KIND_NUMBER_LIST, KIND_ROWS (rows) */
    bool optional;                     /* then `dflt` holds its value(s) */
    float dflt[2];
} key_spec_t;

#define UNBOUNDED ((double)FLT_MAX)
/* The named ranges are the four values of a range_t: lo, hi, lo_open, hi_open. */
#define POSITIVE 0.0, UNBOUNDED, true, false
#define NEGATIVE -UNBOUNDED, 0.0, false, true
#define NON_NEGATIVE 0.0, UNBOUNDED, false, false
#define SECONDS_10 0.0, 10.0, false, false
/* A key's range is four macro arguments (a named range or four values), so that each one can be
 * parenthesised; the outer variadic macro expands a named range into them before the inner one
 * places them. */
#define NUMBER(...) NUMBER_KEY(__VA_ARGS__)
#define NUMBER_KEY(nm, lo, hi, lo_open, hi_open) \
    {(nm), KIND_NUMBER, {(lo), (hi), (lo_open), (hi_open)}, {0}, 0, 0, false, {0}}
#define OPTIONAL(...) OPTIONAL_KEY(__VA_ARGS__)
#define OPTIONAL_KEY(nm, lo, hi, lo_open, hi_open, d) \
    {(nm), KIND_NUMBER, {(lo), (hi), (lo_open), (hi_open)}, {0}, 0, 0, true, {(d), 0.0f}}
/* every one of the MAX_CHOICES names given: NULL after the last */
#define CHOICE(nm, c0, c1, c2) {(nm), KIND_CHOICE, {0}, {(c0), (c1), (c2)}, 0, 0, false, {0}}

static const key_spec_t KEYS[KEY_COUNT] = {
    [KEY_A] = NUMBER("a", POSITIVE),
    [KEY_B] = NUMBER("b", POSITIVE),
    [KEY_CF] = NUMBER("cf", NEGATIVE),
    [KEY_CR] = NUMBER("cr", NEGATIVE),
    [KEY_M] = NUMBER("m", POSITIVE),
    [KEY_IZ] = NUMBER("iz", POSITIVE),
    [KEY_WEIGHT_SPEEDS] = {"weight_speeds", KIND_LIST, {0.0, 100.0, false, false}, {0}, 1,
                           LAT_TABLE_MAX_WEIGHTS, true, {0}},
    [KEY_Q] = {"q", KIND_ROWS, {NON_NEGATIVE}, {0}, 1, LAT_TABLE_MAX_WEIGHTS, false, {0}},
    [KEY_R] = {"r", KIND_NUMBER_LIST, {POSITIVE}, {0}, 1, LAT_TABLE_MAX_WEIGHTS, false, {0}},
    [KEY_METHOD] = CHOICE("method", "care", "dare", "dare-actuator"),
    [KEY_TS] = NUMBER("ts", 0.0, 1.0, true, false),
    [KEY_ACTUATOR_DELAY] = NUMBER("actuator_delay", 0.0, 0.16, false, false),
    [KEY_ACTUATOR_LAG] = NUMBER("actuator_lag", (double)0.005f, 2.0, false, false),
    [KEY_V_MIN] = NUMBER("v_min", 0.0, 100.0, true, true),
    [KEY_V_MAX] = NUMBER("v_max", 0.0, 100.0, true, false),
    [KEY_GRID] = CHOICE("grid", "auto", "uniform", NULL),
    [KEY_GRID_STEP] = NUMBER("grid_step", POSITIVE),
    [KEY_MAX_STEER] = NUMBER("max_steer", 0.0, 1.5707963267948966, true, true),
    [KEY_MAX_STEER_RATE] = NUMBER("max_steer_rate", POSITIVE),
    [KEY_PREVIEW_TIME] = NUMBER("preview_time", 0.0, 5.0, false, false),
    [KEY_THETA_REF] = CHOICE("theta_ref", "seed", "apollo", NULL),
    [KEY_ENGAGE_SPEED] = NUMBER("engage_speed", POSITIVE),
    [KEY_MAX_FEEDBACK_LAT_ERROR] = OPTIONAL("max_feedback_lat_error", POSITIVE, 0.3f),
    [KEY_MIN_DELAY_MARGIN] = OPTIONAL("min_delay_margin", 0.0, 1.0, false, false, 0.05f),
    [KEY_MIN_STIFFNESS_FACTOR_RANGE] = {"min_stiffness_factor_range", KIND_LIST,
                                        {0.0, 10.0, true, false}, {0}, 2, 2, true,
                                        {0.7f, 1.4f}},
    [KEY_ENGAGE_BLEND_TIME] = OPTIONAL("engage_blend_time", SECONDS_10, 1.0f),
    [KEY_ENGAGE_MAX_LAT_ERROR] = OPTIONAL("engage_max_lat_error", POSITIVE, 1.0f),
    [KEY_ENGAGE_MAX_HEADING_ERROR] = OPTIONAL("engage_max_heading_error", 0.0,
                                              3.14159265358979, true, false, 0.2f),
    [KEY_DRIVER_TORQUE_THRESHOLD] = OPTIONAL("driver_torque_threshold", POSITIVE, 1.5f),
    [KEY_DRIVER_OVERRIDE_TIME] = OPTIONAL("driver_override_time", SECONDS_10, 0.1f),
    [KEY_DRIVER_RELEASE_TIME] = OPTIONAL("driver_release_time", SECONDS_10, 1.0f),
    [KEY_ACTUATOR_MISMATCH_TOLERANCE] = OPTIONAL("actuator_mismatch_tolerance", POSITIVE, 0.05f),
    [KEY_ACTUATOR_MISMATCH_TIME] = OPTIONAL("actuator_mismatch_time", 0.0, 10.0, true, false,
                                            0.3f),
    [KEY_MAX_LAT_ACCEL] = OPTIONAL("max_lat_accel", POSITIVE, 3.5886f),
    [KEY_MAX_LAT_JERK] = OPTIONAL("max_lat_jerk", POSITIVE, 5.0f),
};

/* What the lines said, before the cross-key checks. */
typedef struct {
    unsigned line[KEY_COUNT]; /* 1-based line of the key, 0 = absent */
    float value[KEY_COUNT][MAX_VALUES];
    unsigned count[KEY_COUNT];  /* numbers given */
    unsigned rows[KEY_COUNT];   /* KIND_ROWS: rows given; KIND_NUMBER_LIST: 0 for a bare number */
    bool nested[KEY_COUNT];     /* KIND_ROWS written as [[…], …]; KIND_NUMBER_LIST as [ … ] */
    unsigned choice[KEY_COUNT];
} parsed_t;

/* A cursor over one line of the file, text[pos .. end). Indices, not pointers, so that a
 * token's length is a difference of two indices. */
typedef struct {
    const char *text;
    size_t pos, end;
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

/* True when character i of the text is ch (false past the line's end). */
static bool char_at(const cursor_t *c, size_t i, char ch)
{
    const char *const text = c->text; /* cppcheck 2.10 misreads c->text[i] as not a char (10.4) */
    return i < c->end && text[i] == ch;
}

/* True when the cursor is on ch. */
static bool at(const cursor_t *c, char ch) { return char_at(c, c->pos, ch); }

static void skip_blanks(cursor_t *c)
{
    while (at(c, ' ') || at(c, '\t')) {
        c->pos++;
    }
}

static bool at_line_end(cursor_t *c)
{
    skip_blanks(c);
    return c->pos == c->end || at(c, '#');
}

static bool is_digit(char ch) { return ch >= '0' && ch <= '9'; }

static bool is_key_char(char ch)
{
    return is_digit(ch) || (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || ch == '_' ||
           ch == '-';
}

static bool sign_at(const cursor_t *c, size_t i)
{
    return char_at(c, i, '+') || char_at(c, i, '-');
}

/* How many digits the line has from index i of the text on. */
static size_t count_digits(const cursor_t *c, size_t i)
{
    size_t n = 0;
    while (i + n < c->end && is_digit(c->text[i + n])) {
        n++;
    }
    return n;
}

/* [+-]? digits ('.' digits)? ([eE] [+-]? digits)? — no inf, nan, hex or bare '.5'. */
static bool scan_number(cursor_t *c, double *out)
{
    size_t q = c->pos; /* one past the token so far */
    if (sign_at(c, q)) {
        q++;
    }
    size_t n = count_digits(c, q);
    if (n == 0u) {
        return false;
    }
    q += n;
    if (char_at(c, q, '.')) {
        n = count_digits(c, q + 1u);
        if (n == 0u) {
            return false;
        }
        q += 1u + n;
    }
    if (char_at(c, q, 'e') || char_at(c, q, 'E')) {
        q++;
        if (sign_at(c, q)) {
            q++;
        }
        n = count_digits(c, q);
        if (n == 0u) {
            return false;
        }
        q += n;
    }
    const size_t len = q - c->pos;
    if (len >= MAX_NUMBER_CHARS) {
        return false;
    }
    char buf[MAX_NUMBER_CHARS];
    (void)memcpy(buf, &c->text[c->pos], len);
    buf[len] = '\0';
    errno = 0;
    const double v = strtod(buf, NULL);
    /* The token is a decimal number, so the one error strtod can report is ERANGE: an overflow,
     * ±HUGE_VAL, is refused; an underflow still gives a usable (tiny) value, and the range check
     * then decides. (A non-finite value reaching store_number is refused there too.) */
    if (errno == ERANGE && !isfinite(v)) {
        return false;
    }
    *out = v;
    c->pos = q;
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

/* '[' n (',' n)* ']' with at most `max` numbers into dst; *n = how many. */
static bool parse_list(cursor_t *c, const key_spec_t *k, float *dst, unsigned max, unsigned *n,
                       const char *where, char *err, size_t err_len)
{
    if (!at(c, '[')) {
        report(err, err_len, "%s key '%s': expected [n, ...]", where, k->name);
        return false;
    }
    c->pos++;
    unsigned i = 0; /* numbers stored */
    bool closed = false;
    while (!closed) {
        skip_blanks(c);
        double v;
        if (!scan_number(c, &v)) {
            report(err, err_len, "%s key '%s': element %u: expected a number", where, k->name,
                   i + 1u);
            return false;
        }
        if (i >= max) {
            report(err, err_len, "%s key '%s': more than %u numbers in [ ]", where, k->name, max);
            return false;
        }
        if (!store_number(k, v, &dst[i], where, err, err_len)) {
            return false;
        }
        i++;
        skip_blanks(c);
        closed = at(c, ']');
        if (!closed && !at(c, ',')) {
            report(err, err_len, "%s key '%s': expected ',' or ']' after element %u", where,
                   k->name, i);
            return false;
        }
        c->pos++;
    }
    *n = i;
    return true;
}

static bool parse_exact_list(cursor_t *c, const key_spec_t *k, float *dst, unsigned len,
                             const char *where, char *err, size_t err_len)
{
    unsigned n = 0;
    if (!parse_list(c, k, dst, len, &n, where, err, err_len)) {
        return false;
    }
    if (n != len) {
        report(err, err_len, "%s key '%s': expected exactly %u numbers in [ ] (got %u)", where,
               k->name, len, n);
        return false;
    }
    return true;
}

/* [n × 4] (one row) or [[n × 4], …] (1 … max_len rows). */
static bool parse_rows(cursor_t *c, const key_spec_t *k, parsed_t *ps, key_id_t id,
                       const char *where, char *err, size_t err_len)
{
    cursor_t peek = *c;
    if (at(&peek, '[')) {
        peek.pos++;
        skip_blanks(&peek);
    }
    if (!at(&peek, '[')) {
        ps->rows[id] = 1;
        ps->count[id] = LAT_N_STATES;
        return parse_exact_list(c, k, ps->value[id], LAT_N_STATES, where, err, err_len);
    }
    ps->nested[id] = true;
    *c = peek;
    unsigned rows = 0; /* rows stored */
    bool closed = false;
    while (!closed) {
        if (rows >= k->max_len) {
            report(err, err_len, "%s key '%s': more than %u rows", where, k->name, k->max_len);
            return false;
        }
        float *const dst = &ps->value[id][(size_t)LAT_N_STATES * rows];
        if (!parse_exact_list(c, k, dst, LAT_N_STATES, where, err, err_len)) {
            return false;
        }
        rows++;
        skip_blanks(c);
        closed = at(c, ']');
        if (!closed && !at(c, ',')) {
            report(err, err_len, "%s key '%s': expected ',' or ']' after row %u", where, k->name,
                   rows);
            return false;
        }
        c->pos++;
        skip_blanks(c);
    }
    ps->rows[id] = rows;
    ps->count[id] = LAT_N_STATES * rows;
    return true;
}

static void describe_choices(const key_spec_t *k, char *buf, size_t len)
{
    size_t used = 0;
    buf[0] = '\0';
    for (unsigned i = 0; i < MAX_CHOICES && k->choices[i] != NULL && used < len; i++) {
        const bool last = i + 1u == MAX_CHOICES || k->choices[i + 1u] == NULL;
        const int w = snprintf(&buf[used], len - used, "%s\"%s\"",
                               i == 0u ? "" : (last ? " or " : ", "), k->choices[i]);
        used += w > 0 ? (size_t)w : 0u;
    }
}

/* Printable, and neither the closing quote nor an escape (which the grammar does not have). */
static bool is_choice_char(char ch)
{
    return ch != '"' && ch != '\\' && (unsigned char)ch >= 0x20u;
}

static bool parse_choice(cursor_t *c, const key_spec_t *k, unsigned *dst, const char *where,
                         char *err, size_t err_len)
{
    char allowed[80];
    describe_choices(k, allowed, sizeof allowed);
    const bool opened = at(c, '"');
    const size_t start = c->pos + 1u; /* of the text between the quotes */
    size_t len = 0;
    while (opened && start + len < c->end && is_choice_char(c->text[start + len])) {
        len++;
    }
    if (!opened || !char_at(c, start + len, '"')) {
        report(err, err_len, "%s key '%s': expected %s", where, k->name, allowed);
        return false;
    }
    const char *const s = &c->text[start];
    c->pos = start + len + 1u;
    for (unsigned i = 0; i < MAX_CHOICES && k->choices[i] != NULL; i++) {
        if (strlen(k->choices[i]) == len && memcmp(k->choices[i], s, len) == 0) {
            *dst = i;
            return true;
        }
    }
    report(err, err_len, "%s key '%s': expected %s (got \"%.*s\")", where, k->name, allowed,
           (int)(len > 32u ? 32u : len), s);
    return false;
}

static bool find_key(const char *s, size_t len, key_id_t *id)
{
    for (unsigned i = 0; i < (unsigned)KEY_COUNT; i++) {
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
    const size_t key_start = c.pos;
    while (c.pos < c.end && is_key_char(c.text[c.pos])) {
        c.pos++;
    }
    const char *const key = &c.text[key_start];
    const size_t key_len = c.pos - key_start;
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
    if (!at(&c, '=')) {
        report(err, err_len, "%s key '%s': expected '=' after the key", where, k->name);
        return false;
    }
    c.pos++;
    skip_blanks(&c);
    bool ok = false;
    switch (k->kind) {
    case KIND_NUMBER: {
        double v;
        if (!scan_number(&c, &v)) {
            report(err, err_len, "%s key '%s': expected a number", where, k->name);
        } else {
            ok = store_number(k, v, &ps->value[id][0], where, err, err_len);
            ps->count[id] = 1;
        }
        break;
    }
    case KIND_NUMBER_LIST:
        if (at(&c, '[')) {
            ps->nested[id] = true;
            ok = parse_list(&c, k, ps->value[id], k->max_len, &ps->count[id], where, err,
                            err_len);
        } else {
            double v;
            if (!scan_number(&c, &v)) {
                report(err, err_len, "%s key '%s': expected a number or [n, ...]", where,
                       k->name);
            } else {
                ok = store_number(k, v, &ps->value[id][0], where, err, err_len);
                ps->count[id] = 1;
            }
        }
        break;
    case KIND_LIST:
        ok = parse_list(&c, k, ps->value[id], k->max_len, &ps->count[id], where, err, err_len);
        if (ok && ps->count[id] < k->min_len) {
            report(err, err_len, "%s key '%s': expected %s%u numbers in [ ] (got %u)", where,
                   k->name, k->min_len == k->max_len ? "exactly " : "at least ", k->min_len,
                   ps->count[id]);
            ok = false;
        }
        break;
    case KIND_ROWS:
        ok = parse_rows(&c, k, ps, id, where, err, err_len);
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

/* With n weight speeds, q has 1 or n rows and r 1 or n numbers; without, one flat row and a
 * bare number. */
static bool check_weights(const parsed_t *ps, const char *name, char *err, size_t err_len)
{
    const unsigned n = ps->count[KEY_WEIGHT_SPEEDS];
    const unsigned ws_line = ps->line[KEY_WEIGHT_SPEEDS];
    for (unsigned i = 1; i < n; i++) {
        if (!(ps->value[KEY_WEIGHT_SPEEDS][i] > ps->value[KEY_WEIGHT_SPEEDS][i - 1u])) {
            report(err, err_len, "%s:%u: key 'weight_speeds': must be strictly increasing "
                   "(element %u is %.9g after %.9g)", name, ws_line, i + 1u,
                   (double)ps->value[KEY_WEIGHT_SPEEDS][i],
                   (double)ps->value[KEY_WEIGHT_SPEEDS][i - 1u]);
            return false;
        }
    }
    if (ws_line == 0u) {
        if (ps->nested[KEY_Q] || ps->nested[KEY_R]) {
            const key_id_t id = ps->nested[KEY_Q] ? KEY_Q : KEY_R;
            report(err, err_len, "%s:%u: key '%s': one value per speed needs weight_speeds",
                   name, ps->line[id], KEYS[id].name);
            return false;
        }
        return true;
    }
    if (ps->rows[KEY_Q] != 1u && ps->rows[KEY_Q] != n) {
        report(err, err_len, "%s:%u: key 'q': expected 1 or %u rows, one per weight speed "
               "(got %u)", name, ps->line[KEY_Q], n, ps->rows[KEY_Q]);
        return false;
    }
    if (ps->count[KEY_R] != 1u && ps->count[KEY_R] != n) {
        report(err, err_len, "%s:%u: key 'r': expected 1 or %u numbers, one per weight speed "
               "(got %u)", name, ps->line[KEY_R], n, ps->count[KEY_R]);
        return false;
    }
    return true;
}

/* ⌈D/ts⌉ history states (a D within 1e-6 periods of a whole number counts as that number). */
static double delay_periods(const parsed_t *ps)
{
    const double periods = (double)ps->value[KEY_ACTUATOR_DELAY][0] / (double)ps->value[KEY_TS][0];
    const double whole = round(periods);
    return fabs(periods - whole) <= 1e-6 ? whole : ceil(periods);
}

/* Checks that involve two keys, and the presence rules. */
static bool check_keys(const parsed_t *ps, const char *name, char *err, size_t err_len)
{
    const bool uniform =
        ps->line[KEY_GRID] != 0u && ps->choice[KEY_GRID] == (unsigned)VEHICLE_GRID_UNIFORM;
    for (unsigned i = 0; i < (unsigned)KEY_COUNT; i++) {
        if ((i == (unsigned)KEY_GRID_STEP && !uniform) || KEYS[i].optional) {
            continue;
        }
        if (ps->line[i] == 0u) {
            report(err, err_len, "%s: missing key '%s'%s", name, KEYS[i].name,
                   i == (unsigned)KEY_GRID_STEP ? " (required with grid = \"uniform\")" : "");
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
    if (delay_periods(ps) > (double)LAT_MAX_DELAY_STATES) {
        report(err, err_len, "%s:%u: key 'actuator_delay': %.9g s is %.0f periods of ts = %.9g s, "
               "more than the %d the controller keeps", name, ps->line[KEY_ACTUATOR_DELAY],
               (double)ps->value[KEY_ACTUATOR_DELAY][0], delay_periods(ps),
               (double)ps->value[KEY_TS][0], LAT_MAX_DELAY_STATES);
        return false;
    }
    if (ps->line[KEY_MIN_STIFFNESS_FACTOR_RANGE] != 0u &&
        !(ps->value[KEY_MIN_STIFFNESS_FACTOR_RANGE][0] <= 1.0f &&
          ps->value[KEY_MIN_STIFFNESS_FACTOR_RANGE][1] >= 1.0f)) {
        report(err, err_len, "%s:%u: key 'min_stiffness_factor_range': must be [lo, hi] with "
               "lo <= 1 <= hi (got [%.9g, %.9g])", name,
               ps->line[KEY_MIN_STIFFNESS_FACTOR_RANGE],
               (double)ps->value[KEY_MIN_STIFFNESS_FACTOR_RANGE][0],
               (double)ps->value[KEY_MIN_STIFFNESS_FACTOR_RANGE][1]);
        return false;
    }
    return check_weights(ps, name, err, err_len);
}

/* The value of a key, or its default when absent (element i). */
static float value_or_default(const parsed_t *ps, key_id_t id, unsigned i)
{
    return ps->line[id] != 0u ? ps->value[id][i] : KEYS[id].dflt[i];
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
        .max_feedback_lat_error_m = value_or_default(ps, KEY_MAX_FEEDBACK_LAT_ERROR, 0),
        .theta_ref = ps->choice[KEY_THETA_REF] == 0u ? LAT_THETA_REF_SEED : LAT_THETA_REF_APOLLO,
    };
    const lat_method_t methods[] = { LAT_METHOD_CARE, LAT_METHOD_DARE, LAT_METHOD_DARE_ACTUATOR };
    out->method = methods[ps->choice[KEY_METHOD]];
    out->ts_s = ps->value[KEY_TS][0];
    out->actuator_delay_s = ps->value[KEY_ACTUATOR_DELAY][0];
    out->actuator_lag_s = ps->value[KEY_ACTUATOR_LAG][0];
    const bool scheduled = ps->line[KEY_WEIGHT_SPEEDS] != 0u;
    out->n_weights = scheduled ? ps->count[KEY_WEIGHT_SPEEDS] : 1u;
    for (unsigned w = 0; w < out->n_weights; w++) {
        out->weight_speeds_m_s[w] = scheduled ? ps->value[KEY_WEIGHT_SPEEDS][w] : 0.0f;
        const unsigned qrow = ps->rows[KEY_Q] == 1u ? 0u : w;
        (void)memcpy(out->q[w], &ps->value[KEY_Q][(size_t)LAT_N_STATES * qrow], sizeof out->q[w]);
        out->r[w] = ps->value[KEY_R][ps->count[KEY_R] == 1u ? 0u : w];
    }
    out->v_min_m_s = ps->value[KEY_V_MIN][0];
    out->v_max_m_s = ps->value[KEY_V_MAX][0];
    out->grid = ps->choice[KEY_GRID] == 0u ? VEHICLE_GRID_AUTO : VEHICLE_GRID_UNIFORM;
    out->grid_step_m_s = out->grid == VEHICLE_GRID_UNIFORM ? ps->value[KEY_GRID_STEP][0] : 0.0f;
    out->min_delay_margin_s = value_or_default(ps, KEY_MIN_DELAY_MARGIN, 0);
    out->min_stiffness_factor_low = value_or_default(ps, KEY_MIN_STIFFNESS_FACTOR_RANGE, 0);
    out->min_stiffness_factor_high = value_or_default(ps, KEY_MIN_STIFFNESS_FACTOR_RANGE, 1);
    out->integration = (vehicle_integration_t){
        .engage_blend_time_s = value_or_default(ps, KEY_ENGAGE_BLEND_TIME, 0),
        .engage_max_lat_error_m = value_or_default(ps, KEY_ENGAGE_MAX_LAT_ERROR, 0),
        .engage_max_heading_error_rad = value_or_default(ps, KEY_ENGAGE_MAX_HEADING_ERROR, 0),
        .driver_torque_threshold_nm = value_or_default(ps, KEY_DRIVER_TORQUE_THRESHOLD, 0),
        .driver_override_time_s = value_or_default(ps, KEY_DRIVER_OVERRIDE_TIME, 0),
        .driver_release_time_s = value_or_default(ps, KEY_DRIVER_RELEASE_TIME, 0),
        .actuator_mismatch_tolerance_rad =
            value_or_default(ps, KEY_ACTUATOR_MISMATCH_TOLERANCE, 0),
        .actuator_mismatch_time_s = value_or_default(ps, KEY_ACTUATOR_MISMATCH_TIME, 0),
        .max_lat_accel_m_s2 = value_or_default(ps, KEY_MAX_LAT_ACCEL, 0),
        .max_lat_jerk_m_s3 = value_or_default(ps, KEY_MAX_LAT_JERK, 0),
    };
}

bool vehicle_file_parse(const char *text, size_t len, const char *name, vehicle_file_t *out,
                        char *err, size_t err_len)
{
    (void)memset(out, 0, sizeof *out);
    report(err, err_len, "%s", "");
    parsed_t ps;
    (void)memset(&ps, 0, sizeof ps);
    unsigned line_no = 0;
    size_t pos = 0; /* start of the current line in text */
    while (pos < len) {
        line_no++;
        size_t eol = pos;
        while (eol < len && text[eol] != '\n') {
            eol++;
        }
        const size_t next = eol < len ? eol + 1u : len;
        size_t line_len = eol - pos;
        if (line_len > 0u && text[eol - 1u] == '\r') {
            line_len--;
        }
        if (memchr(&text[pos], '\0', line_len) != NULL) {
            report(err, err_len, "%s:%u: NUL byte in the text", name, line_no);
            return false;
        }
        const cursor_t line = {text, pos, pos + line_len};
        if (!parse_line(line, line_no, name, &ps, err, err_len)) {
            return false;
        }
        pos = next;
    }
    if (!check_keys(&ps, name, err, err_len)) {
        return false;
    }
    fill(&ps, out);
    return true;
}

static bool same_float(float x, float y) { return memcmp(&x, &y, sizeof x) == 0; }

/* True when the table's and the file's value are bit-identical; else names the field in why. */
static bool same_field(const char *name, float table, float file, char *why, size_t why_len)
{
    if (same_float(table, file)) {
        return true;
    }
    report(why, why_len, "%s: table %.9g, vehicle file %.9g", name, (double)table, (double)file);
    return false;
}

bool vehicle_file_matches_table(const vehicle_file_t *vf, const lat_table_t *t, char *why,
                                size_t why_len)
{
    const lat_table_params_t *p = &t->params;
    if (p->method != vf->method) {
        report(why, why_len, "method: table %s, vehicle file %s", lat_table_method_name(p->method),
               lat_table_method_name(vf->method));
        return false;
    }
    if (p->n_weights != vf->n_weights) {
        report(why, why_len, "weight rows: table %u, vehicle file %u", (unsigned)p->n_weights,
               (unsigned)vf->n_weights);
        return false;
    }
    const struct {
        const char *name;
        float table, file;
    } fixed[] = {
        {"a", p->a_m, vf->vehicle.a_m},          {"b", p->b_m, vf->vehicle.b_m},
        {"cf", p->cf_n_rad, vf->vehicle.cf_n_rad}, {"cr", p->cr_n_rad, vf->vehicle.cr_n_rad},
        {"m", p->m_kg, vf->vehicle.m_kg},        {"iz", p->iz_kg_m2, vf->vehicle.iz_kg_m2},
        {"ts", p->ts_s, vf->ts_s},
        {"actuator_delay", p->actuator_delay_s, vf->actuator_delay_s},
        {"actuator_lag", p->actuator_lag_s, vf->actuator_lag_s},
        {"v_min", t->v_min_m_s, vf->v_min_m_s},
    };
    for (size_t i = 0; i < sizeof fixed / sizeof fixed[0]; i++) {
        if (!same_field(fixed[i].name, fixed[i].table, fixed[i].file, why, why_len)) {
            return false;
        }
    }
    char name[48];
    for (uint32_t w = 0; w < vf->n_weights; w++) {
        const unsigned row = (unsigned)w + 1u;
        (void)snprintf(name, sizeof name, "weight_speeds[%u]", row);
        if (!same_field(name, p->weight_speeds_m_s[w], vf->weight_speeds_m_s[w], why, why_len)) {
            return false;
        }
        for (unsigned i = 0; i < LAT_N_STATES; i++) {
            (void)snprintf(name, sizeof name, "q[%u][%u]", row, i + 1u);
            if (!same_field(name, p->q[w][i], vf->q[w][i], why, why_len)) {
                return false;
            }
        }
        (void)snprintf(name, sizeof name, "r[%u]", row);
        if (!same_field(name, p->r[w], vf->r[w], why, why_len)) {
            return false;
        }
    }
    if (!same_field("v_max", t->v_max_m_s, vf->v_max_m_s, why, why_len)) {
        return false;
    }
    report(why, why_len, "%s", "");
    return true;
}
