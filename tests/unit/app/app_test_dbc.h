/*
 * app_test_dbc.h — the VAL_ tables of dbc/latctl.dbc, read from the file itself: what each value
 * of a signal is called in the CAN contract, the oracle for the firmware's name functions.
 * Header-only; the tests run from the repository root.
 */
#ifndef APP_TEST_DBC_H
#define APP_TEST_DBC_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define TEST_DBC_PATH "dbc/latctl.dbc"
#define TEST_DBC_MAX_VALUES 32
#define TEST_DBC_NAME_LEN 40

typedef struct {
    size_t n;
    unsigned long value[TEST_DBC_MAX_VALUES];
    char name[TEST_DBC_MAX_VALUES][TEST_DBC_NAME_LEN];
} test_dbc_table_t;

/**
 * The VAL_ table of `signal` in message `msg_id` (decimal, as the DBC writes it). Returns false
 * when the file cannot be read, has no such table or a table this parser cannot read.
 */
static inline bool test_dbc_table(unsigned msg_id, const char *signal, test_dbc_table_t *t)
{
    memset(t, 0, sizeof *t);
    FILE *f = fopen(TEST_DBC_PATH, "r");
    if (f == NULL) {
        return false;
    }
    char head[96];
    (void)snprintf(head, sizeof head, "VAL_ %u %s ", msg_id, signal);
    char line[2048];
    bool found = false;
    while (!found && fgets(line, sizeof line, f) != NULL) {
        found = strncmp(line, head, strlen(head)) == 0;
    }
    (void)fclose(f);
    if (!found) {
        return false;
    }
    const char *p = line + strlen(head);
    for (;;) {
        while (*p == ' ') {
            p++;
        }
        if (*p == ';') {
            return t->n > 0;
        }
        char *end = NULL;
        const unsigned long v = strtoul(p, &end, 10);
        if (end == p || end[0] != ' ' || end[1] != '"' || t->n == TEST_DBC_MAX_VALUES) {
            return false;
        }
        const char *name = end + 2, *close = strchr(name, '"');
        if (close == NULL || (size_t)(close - name) >= TEST_DBC_NAME_LEN) {
            return false;
        }
        t->value[t->n] = v;
        memcpy(t->name[t->n], name, (size_t)(close - name));
        t->n++;
        p = close + 1;
    }
}

#endif /* APP_TEST_DBC_H */
