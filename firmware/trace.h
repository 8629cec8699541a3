/*
 * trace.h - a reader of the trace files of docs/model.md ("Trace files"):
 * one record per line (C, R, D, L; '#' lines and blank lines skipped).
 * Shared by the host harness and the simavr runner. D and L records apply
 * to the robot of the most recent R record (/work/spec/CHANGES.md).
 */
#ifndef SWARM_TRACE_H
#define SWARM_TRACE_H

#include <stdint.h>
#include <stdio.h>

#include "swarm_learner.h"

typedef enum { TR_END = 0, TR_CONFIG, TR_ROBOT, TR_DECIDE, TR_LEARN, TR_ERROR } tr_kind;

typedef struct {
    tr_kind kind;
    long line;
    /* C */
    unsigned states;
    sl_config config;
    /* R */
    unsigned long robot;
    uint64_t initstate, initseq;
    /* D (inputs, then the expected result in the trace) */
    uint8_t learning, block_mask;
    uint8_t s[SL_LEARNERS];
    uint8_t expected_action;
    uint8_t expected_votes[SL_LEARNERS];
    /* L */
    uint32_t c_ms, p_ms;
    uint16_t n;
} tr_record;

/* Reads the next record from f into rec; returns rec->kind (TR_ERROR with a
 * message on stderr for a malformed line). */
tr_kind tr_read(FILE *f, tr_record *rec);

#endif
