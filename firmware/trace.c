/* trace.c - the trace-file reader (see trace.h). Host only. */
#include "trace.h"

#include <errno.h>
#include <inttypes.h>
#include <stdlib.h>
#include <string.h>

#define TR_MAX_FIELDS 24

static int parse_fields(char *line, unsigned long long *out, int max)
{
    int n = 0;
    char *tok = strtok(line, " \t\r\n");
    while (tok != NULL) {
        char *end;
        if (n == max) {
            return -1;
        }
        errno = 0;
        if (tok[0] == '-') {
            long long v = strtoll(tok, &end, 10);
            out[n] = (unsigned long long)v;
        } else {
            out[n] = strtoull(tok, &end, 10);
        }
        if (errno != 0 || *end != '\0') {
            return -1;
        }
        n++;
        tok = strtok(NULL, " \t\r\n");
    }
    return n;
}

static tr_kind fail(tr_record *rec, const char *what)
{
    fprintf(stderr, "trace line %ld: %s\n", rec->line, what);
    rec->kind = TR_ERROR;
    return TR_ERROR;
}

tr_kind tr_read(FILE *f, tr_record *rec)
{
    char buf[512];
    unsigned long long v[TR_MAX_FIELDS];
    while (fgets(buf, sizeof buf, f) != NULL) {
        char kind;
        char *p = buf;
        int n;
        int i;
        rec->line++;
        while (*p == ' ' || *p == '\t') {
            p++;
        }
        if (*p == '#' || *p == '\n' || *p == '\r' || *p == '\0') {
            continue;
        }
        kind = *p++;
        if (*p != ' ') {
            return fail(rec, "unknown record");
        }
        n = parse_fields(p, v, TR_MAX_FIELDS);
        switch (kind) {
        case 'C':
            if (n != 9 + SL_KERNEL) {
                return fail(rec, "C needs 14 fields");
            }
            rec->states = (unsigned)v[0];
            rec->config.rate_q = (int32_t)v[1];
            rec->config.exploration_q = (int32_t)v[2];
            rec->config.alpha_q = (int32_t)v[3];
            rec->config.beta_q = (int32_t)v[4];
            rec->config.reward = (uint8_t)v[5];
            rec->config.bonus_scale = (uint8_t)v[6];
            rec->config.credit = (uint8_t)v[7];
            rec->config.clear_vote = (uint8_t)v[8];
            for (i = 0; i < SL_KERNEL; i++) {
                rec->config.kernel[i] = (uint32_t)v[9 + i];
            }
            if (rec->states != SL_STATES) {
                return fail(rec, "S differs from SL_STATES (rebuild with -DSL_STATES=S)");
            }
            return rec->kind = TR_CONFIG;
        case 'R':
            if (n != 3) {
                return fail(rec, "R needs 3 fields");
            }
            rec->robot = (unsigned long)v[0];
            rec->initstate = (uint64_t)v[1];
            rec->initseq = (uint64_t)v[2];
            return rec->kind = TR_ROBOT;
        case 'D':
            if (n != 2 + SL_LEARNERS + 1 + SL_LEARNERS) {
                return fail(rec, "D needs 19 fields");
            }
            rec->learning = (uint8_t)(v[0] != 0);
            for (i = 0; i < SL_LEARNERS; i++) {
                if (v[1 + i] >= SL_STATES) {
                    return fail(rec, "state out of range");
                }
                rec->s[i] = (uint8_t)v[1 + i];
                rec->expected_votes[i] = (uint8_t)v[11 + i];
            }
            rec->block_mask = (uint8_t)v[9];
            rec->expected_action = (uint8_t)v[10];
            return rec->kind = TR_DECIDE;
        case 'L':
            if (n != 3) {
                return fail(rec, "L needs 3 fields");
            }
            rec->c_ms = (uint32_t)v[0];
            rec->p_ms = (uint32_t)v[1];
            rec->n = (uint16_t)v[2];
            return rec->kind = TR_LEARN;
        default:
            return fail(rec, "unknown record");
        }
    }
    return rec->kind = TR_END;
}
