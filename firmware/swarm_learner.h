/*
 * swarm_learner.h - the modular learner (8 CT-UCB1 learners + the council) in
 * integer arithmetic, for robots without a floating-point unit.
 *
 * The rules are docs/model.md, "The fixed-point modular learner" (issue 16);
 * this file and the Python mode swarm_rl/fixedpoint/ give the same decisions
 * bit for bit on any CPU. Portable C99: no floats, no libm, no dynamic
 * allocation, no global state; one sl_learner per robot, owned by the caller.
 *
 * Formats
 *   Q16.16   int32_t q standing for q / 65536 (values, reward rates, the
 *            bonus scale, rate, exploration, alpha, beta).
 *   ms       durations are whole milliseconds, uint32_t.
 *   states   states[l] in 0 .. SL_STATES-1, learner l = sensor l (l = 0..7).
 *   votes    directions 0..7 (45-degree sectors; 0 = the robot's heading).
 *   block    bit l of block_mask set = sensor l is blocked (learner l asked).
 *
 * Memory (SL_STATES = 2): sizeof(sl_learner) = 870 bytes on the ATmega328P
 * (values 512 B, counts 256 B, config 40 B, bonus statistics 28 B, PCG32
 * 16 B, the remembered stage 18 B); 512 + 256 scale with SL_STATES. The
 * tables (SL_LN 512 B, SL_INV_SQRT 1 KB) are in flash (PROGMEM) on the AVR.
 * Stack: about 230 B for a call (firmware/README.md: measured under simavr).
 * Time at 16 MHz: a decision 0.8 ms typical, 3.4 ms worst (every sensor
 * blocked, bonus for 8 learners); an update 0.75 ms worst.
 *
 * Use
 *   sl_config cfg = {...};                 quantised once, on a host
 *   sl_learner L;                          static or global, 870 B
 *   sl_init(&L, &cfg, initstate, initseq);
 *   at each stage start:
 *     if (learning && stage_remembered) sl_learn(&L, c_ms, p_ms, n);
 *     action = sl_decide(&L, states, block_mask, learning, votes);
 */
#ifndef SWARM_LEARNER_H
#define SWARM_LEARNER_H

#include <stdint.h>

/* The settings' codes (SL_REWARD_*, SL_BONUS_*, SL_CREDIT_*, SL_CLEAR_*), generated
 * from swarm_rl/encodings.py. */
#include "swarm_codes.h"

#ifndef SL_STATES
#define SL_STATES 2 /* states per learner (binary: clear / puck ahead, ...) */
#endif
#define SL_LEARNERS 8 /* one learner per sensor */
#define SL_ARMS 8     /* eight directions */
#define SL_KERNEL 5   /* council kernel W[d], d = 0..4 (circular distance) */


/* The configuration: every setting quantised once, on a host, by
 * round-half-to-even of x * 65536 (the trace's C record, in this order). */
typedef struct {
    int32_t rate_q;         /* ucb.rate, Q16.16 (step size of the value update) */
    int32_t exploration_q;  /* ucb.exploration, Q16.16 */
    int32_t alpha_q;        /* reward.alpha, Q16.16 (delta reward) */
    int32_t beta_q;         /* reward.beta, Q16.16 (delta reward) */
    uint8_t reward;         /* SL_REWARD_* */
    uint8_t bonus_scale;    /* SL_BONUS_* */
    uint8_t credit;         /* SL_CREDIT_* */
    uint8_t clear_vote;     /* SL_CLEAR_* */
    uint32_t kernel[SL_KERNEL]; /* W[d], Q16.16 (swarm_tables.h has sigma = 2's) */
} sl_config;

/* PCG32 (XSH-RR 64/32) state: the 64-bit state and increment as 32-bit
 * words, state = state_hi 2^32 + state_lo (the AVR has no 64-bit shifts). */
typedef struct {
    uint32_t state_lo;
    uint32_t state_hi;
    uint32_t inc_lo;
    uint32_t inc_hi;
} sl_pcg32;

/* One robot's learner: everything a saved robot needs (plain data; copy it
 * with memcpy to save or restore). Fields are read-only for the caller. */
typedef struct {
    sl_config cfg;
    int32_t value[SL_LEARNERS][SL_STATES][SL_ARMS];  /* Q16.16 */
    uint16_t count[SL_LEARNERS][SL_STATES][SL_ARMS]; /* saturate at 65535 */
    int64_t m2;      /* std bonus: Welford sum of squares, Q16.16 */
    int32_t x_min;   /* range bonus: smallest reward rate seen, Q16.16 */
    int32_t x_max;   /* range bonus: largest reward rate seen, Q16.16 */
    uint32_t n_s;    /* std bonus: updates seen */
    int32_t mean;    /* std bonus: mean reward rate, Q16.16 */
    int32_t scale_q; /* the bonus scale, Q16.16 (65536 until known) */
    sl_pcg32 rng;
    uint8_t states[SL_LEARNERS]; /* the remembered stage ... */
    uint8_t votes[SL_LEARNERS];
    uint8_t action;
    uint8_t valid; /* 1 once a stage is remembered */
} sl_learner;

#ifdef __cplusplus
extern "C" {
#endif

/* A fresh learner: zero tables, the statistics' start values, the config
 * copied, PCG32 seeded as pcg32_srandom_r(initstate, initseq). */
void sl_init(sl_learner *learner, const sl_config *config, uint64_t initstate,
             uint64_t initseq);

/* One decision at a stage start. states[8]: each learner's state (values
 * >= SL_STATES are clamped to SL_STATES - 1); block_mask: bit l = sensor l
 * blocked; learning: 0 = greedy (no exploration), else UCB1. Writes the 8
 * votes to votes_out (may be NULL) and returns the action 0..7. Always draws
 * two PCG32 outputs. Remembers the stage for sl_learn. */
uint8_t sl_decide(sl_learner *learner, const uint8_t states[SL_LEARNERS], uint8_t block_mask,
                  uint8_t learning, uint8_t votes_out[SL_LEARNERS]);

/* The remembered stage has ended after c_ms in collision avoidance and p_ms
 * in the rest (c_ms + p_ms > 0); n = robots in the collision at the stage's
 * start (>= 1). Call only with learning on. Returns 0, or -1 (and changes
 * nothing) if no stage is remembered or c_ms + p_ms = 0. */
int sl_learn(sl_learner *learner, uint32_t c_ms, uint32_t p_ms, uint16_t n);

/* The helpers the rules are built from (exported for tests). */
int32_t sl_ln_q(uint32_t n);         /* Q16.16 ln(n), n >= 1 */
uint32_t sl_inv_sqrt_q(uint16_t n);  /* Q16.16 1/sqrt(n), n >= 1 */
uint32_t sl_isqrt(uint64_t x);       /* floor(sqrt(x)) */
uint32_t sl_sqrt_q(uint64_t x);      /* Q16.16 sqrt of a Q16.16 x: isqrt(x << 16), x < 2^48 */
uint32_t sl_pcg32_next(sl_pcg32 *rng);

#ifdef __cplusplus
}
#endif

#endif /* SWARM_LEARNER_H */
