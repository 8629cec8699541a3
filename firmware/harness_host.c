/*
 * harness_host.c - replays a trace file (stdin) through the C learner on
 * the host; writes "action v0 .. v7" per D record to stdout.
 *
 *   build/harness_host < trace.txt > decisions.txt
 *
 * Exit status 0, or 1 for a malformed trace or a D/L record before C and R.
 */
#include <stdio.h>

#include "swarm_learner.h"
#include "trace.h"

int main(void)
{
    static sl_learner learner;
    tr_record rec = {0};
    int have_config = 0;
    int have_robot = 0;
    sl_config config = {0};

    for (;;) {
        tr_kind kind = tr_read(stdin, &rec);
        if (kind == TR_END) {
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
        } else if (sl_learn(&learner, rec.c_ms, rec.p_ms, rec.n) != 0) {
            fprintf(stderr, "trace line %ld: L without a remembered stage or tau = 0\n",
                    rec.line);
            return 1;
        }
    }
}
