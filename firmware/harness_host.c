/*
 * harness_host.c - replays a trace file (stdin) through the C learner on
 * the host; writes "action v0 .. v7" per D record to stdout.
 *
 *   build/harness_host [-c] < trace.txt > decisions.txt
 *
 * -c: also compare each decision with the trace's (the Python mode's) and
 * stop at the first difference. Exit status 0, or 1 for a malformed trace,
 * a D/L record before C and R, or (-c) a difference.
 */
#include <stdio.h>
#include <string.h>

#include "swarm_learner.h"
#include "trace.h"

static int same(const tr_record *rec, uint8_t action, const uint8_t votes[SL_LEARNERS])
{
    return action == rec->expected_action &&
           memcmp(votes, rec->expected_votes, SL_LEARNERS) == 0;
}

int main(int argc, char **argv)
{
    static sl_learner learner;
    int check = argc > 1 && strcmp(argv[1], "-c") == 0;
    long decisions = 0;
    tr_record rec = {0};
    int have_config = 0;
    int have_robot = 0;
    sl_config config = {0};

    for (;;) {
        tr_kind kind = tr_read(stdin, &rec);
        if (kind == TR_END) {
            if (check) {
                fprintf(stderr, "%ld decisions, all as in the trace\n", decisions);
            }
            return 0;
        }
        if (kind == TR_ERROR) {
            return 1;
        }
        if (kind == TR_CONFIG) {
            config = rec.config;
            have_config = 1;
        } else if (kind == TR_ROBOT) {
            if (!have_config) {
                fprintf(stderr, "trace line %ld: R before C\n", rec.line);
                return 1;
            }
            sl_init(&learner, &config, rec.initstate, rec.initseq);
            have_robot = 1;
        } else if (!have_robot) {
            fprintf(stderr, "trace line %ld: D or L before R\n", rec.line);
            return 1;
        } else if (kind == TR_DECIDE) {
            uint8_t votes[SL_LEARNERS];
            uint8_t action = sl_decide(&learner, rec.s, rec.block_mask, rec.learning, votes);
            printf("%u %u %u %u %u %u %u %u %u\n", action, votes[0], votes[1], votes[2],
                   votes[3], votes[4], votes[5], votes[6], votes[7]);
            if (check && !same(&rec, action, votes)) {
                fprintf(stderr, "trace line %ld: decision %ld differs from the trace's\n",
                        rec.line, decisions);
                return 1;
            }
            decisions++;
        } else if (sl_learn(&learner, rec.c_ms, rec.p_ms, rec.n) != 0) {
            fprintf(stderr, "trace line %ld: L without a remembered stage or tau = 0\n",
                    rec.line);
            return 1;
        }
    }
}
