/*
 * swarm_learner.c - the fixed-point modular learner; the rules, step by step,
 * are docs/model.md "The fixed-point modular learner" (numbers in comments
 * refer to its Decision and Update lists).
 *
 * Shifts: every reduction of a product is an arithmetic right shift of a
 * signed 64-bit value (gcc and avr-gcc shift signed types arithmetically, as
 * the spec requires). Left shifts of possibly negative values are written
 * as multiplications (a left shift of a negative value is undefined in C).
 */
#include "swarm_learner.h"

#include <string.h>

#if defined(__AVR__)
#include <avr/pgmspace.h>
#define SL_TABLE_ATTR PROGMEM
#define SL_READ_U16(p) pgm_read_word(p)
#define SL_READ_U32(p) pgm_read_dword(p)
#else
#define SL_TABLE_ATTR
#define SL_READ_U16(p) (*(p))
#define SL_READ_U32(p) (*(p))
#endif
#include "swarm_tables.h"

#define SL_ONE 65536L

/* ---- the generator: O'Neill's pcg32_random_r (XSH-RR 64/32) ---- */
/* The full 64-bit product a b as 32-bit words, from four 16 x 16-bit
 * products (the AVR's MUL is 8 x 8; avr-gcc's 64-bit multiply and shifts go
 * through slow library calls). */
static void mul_32x32(uint32_t a, uint32_t b, uint32_t *lo, uint32_t *hi)
{
    uint16_t a0 = (uint16_t)a;
    uint16_t a1 = (uint16_t)(a >> 16);
    uint16_t b0 = (uint16_t)b;
    uint16_t b1 = (uint16_t)(b >> 16);
    uint32_t p00 = (uint32_t)a0 * b0;
    uint32_t p01 = (uint32_t)a0 * b1;
    uint32_t p10 = (uint32_t)a1 * b0;
    uint32_t p11 = (uint32_t)a1 * b1;
    uint32_t mid = (p00 >> 16) + (uint16_t)p01 + (uint16_t)p10; /* < 3 2^16 */
    *lo = (uint16_t)p00 | (mid << 16);
    *hi = p11 + (p01 >> 16) + (p10 >> 16) + (mid >> 16);
}

/* rotr32 by bytes and bits (variable shifts are loops on the AVR). */
static uint32_t rotr32(uint32_t x, uint8_t rot)
{
    uint8_t i;
    if (rot & 16u) {
        x = (x >> 16) | (x << 16);
    }
    if (rot & 8u) {
        x = (x >> 8) | (x << 24);
    }
    for (i = rot & 7u; i > 0; i--) {
        x = (x >> 1) | ((x & 1u) ? 0x80000000UL : 0u);
    }
    return x;
}

/* The generator: O'Neill's pcg32_random_r (XSH-RR 64/32) on 32-bit words:
 *   old M mod 2^64 = lo Ml + ((hi Ml + lo Mh) mod 2^32) 2^32 (M = Mh 2^32 + Ml),
 *   (uint32)(((old >> 18) ^ old) >> 27) = (hi >> 13) ^ ((hi << 5) | (lo >> 27)),
 *   rot = old >> 59 = hi >> 27. */
uint32_t sl_pcg32_next(sl_pcg32 *rng)
{
    const uint32_t m_lo = 0x4C957F2DUL; /* 6364136223846793005 */
    const uint32_t m_hi = 0x5851F42DUL;
    uint32_t lo = rng->state_lo;
    uint32_t hi = rng->state_hi;
    uint32_t xorshifted = (((hi >> 16) << 3) | ((uint8_t)(hi >> 8) >> 5)) ^
                          ((hi << 5) | ((uint8_t)(lo >> 24) >> 3));
    uint8_t rot = (uint8_t)((uint8_t)(hi >> 24) >> 3);
    uint32_t p_lo;
    uint32_t p_hi;
    mul_32x32(lo, m_lo, &p_lo, &p_hi);
    p_hi += hi * m_lo + lo * m_hi;
    rng->state_lo = p_lo + rng->inc_lo;
    rng->state_hi = p_hi + rng->inc_hi + (rng->state_lo < p_lo); /* the carry */
    return rotr32(xorshifted, rot);
}

/* ---- arithmetic helpers ---- */

/* floor(sqrt(x)) for any uint64_t x (the bit-by-bit method). */
static uint32_t isqrt_wide(uint64_t x)
{
    uint64_t res = 0;
    uint64_t bit = 1ULL << 62;
    while (bit > x) {
        bit >>= 2;
    }
    while (bit != 0) {
        if (x >= res + bit) {
            x -= res + bit;
            res = (res >> 1) + bit;
        } else {
            res >>= 1;
        }
        bit >>= 2;
    }
    return (uint32_t)res;
}

/* (b * inv) >> 16 for 0 <= b < 2^31, 0 <= inv <= 65536, in 16 x 16-bit
 * products: b = bh 2^16 + bl gives bh inv + ((bl inv) >> 16) exactly; inv =
 * 65536 (a count of 1) is b itself. */
static uint32_t mul_shr16(uint32_t b, uint32_t inv)
{
    uint16_t bh = (uint16_t)(b >> 16);
    uint16_t bl = (uint16_t)b;
    uint16_t w;
    if (inv >= 65536u) {
        return b;
    }
    w = (uint16_t)inv;
    return (uint32_t)bh * w + (((uint32_t)bl * w) >> 16);
}
int32_t sl_ln_q(uint32_t n)
{
    uint32_t m = n;
    uint8_t k = 0;
    uint32_t i;
    while (m > 1u) { /* k = floor(log2 n), one shift per step (AVR shifts bit by bit) */
        m >>= 1;
        k++;
    }
    i = (k <= 8) ? ((n << (8 - k)) - 256u) : ((n >> (k - 8)) - 256u);
    return (int32_t)k * (int32_t)SL_LN2_Q + (int32_t)SL_READ_U16(&SL_LN[i]);
}

uint32_t sl_inv_sqrt_q(uint16_t n)
{
    uint16_t m = n;
    uint8_t j = 0;
    while (m >= 256u) {
        m >>= 2;
        j++;
    }
    return SL_READ_U32(&SL_INV_SQRT[m]) >> j;
}

uint32_t sl_isqrt(uint64_t x)
{
    return isqrt_wide(x);
}

/* floor(sqrt(y 2^16)) for y < 2^24 (every sqrt the bonus takes: 2 ln_q(n) <
 * 2^22, and the std bonus's variances), digit by digit, two bits of y 2^16
 * per step. The root is < 2^20 and the remainder < 2^21, so 32-bit words
 * suffice, and y 2^16 is taken a byte at a time: on the AVR, where avr-gcc
 * shifts multi-byte words bit by bit, several times faster than the
 * uint64_t steps of isqrt_wide. The result is the same. */
static uint32_t sqrt_q_small(uint32_t y)
{
    uint8_t bytes[5];
    uint32_t root = 0;
    uint32_t rem = 0;
    uint8_t b;
    bytes[0] = (uint8_t)(y >> 16); /* the 40-bit y 2^16, most significant byte first */
    bytes[1] = (uint8_t)(y >> 8);
    bytes[2] = (uint8_t)y;
    bytes[3] = 0;
    bytes[4] = 0;
    for (b = 0; b < 5; b++) {
        uint8_t byte = bytes[b];
        uint8_t step;
        if (root == 0 && byte == 0) {
            continue; /* leading zeros (rem is 0 while root is) */
        }
        for (step = 0; step < 4; step++) {
            uint32_t trial;
            rem = (rem << 2) | (uint8_t)(byte >> 6);
            byte = (uint8_t)(byte << 2);
            trial = (root << 2) | 1u;
            root <<= 1;
            if (rem >= trial) {
                rem -= trial;
                root |= 1u;
            }
        }
    }
    return root;
}

/* Q16.16 square root of a Q16.16 x >= 0: isqrt(x << 16). */
uint32_t sl_sqrt_q(uint64_t x)
{
    if (x < (1UL << 24)) {
        return sqrt_q_small((uint32_t)x);
    }
    return isqrt_wide(x << 16);
}

/* C99 '/' truncates toward zero, as tdiv requires. */
static int64_t tdiv(int64_t a, int64_t b)
{
    return a / b;
}

/* ---- initialisation ---- */
void sl_init(sl_learner *learner, const sl_config *config, uint64_t initstate, uint64_t initseq)
{
    memset(learner, 0, sizeof *learner);
    learner->cfg = *config;
    learner->x_min = INT32_MAX;
    learner->x_max = INT32_MIN;
    learner->scale_q = (int32_t)SL_ONE;
    /* pcg32_srandom_r */
    {
        uint64_t inc = (initseq << 1) | 1u;
        uint64_t state;
        learner->rng.inc_lo = (uint32_t)inc;
        learner->rng.inc_hi = (uint32_t)(inc >> 32);
        learner->rng.state_lo = 0;
        learner->rng.state_hi = 0;
        (void)sl_pcg32_next(&learner->rng);
        state = ((uint64_t)learner->rng.state_hi << 32 | learner->rng.state_lo) + initstate;
        learner->rng.state_lo = (uint32_t)state;
        learner->rng.state_hi = (uint32_t)(state >> 32);
        (void)sl_pcg32_next(&learner->rng);
    }
}

/* ---- decision ---- */

/* (a l) >> 16 for uint32 a and l when it is < 2^31, else -1 (then the caller
 * takes the 64-bit path). */
static int32_t mul_shr16_u32(uint32_t a, uint32_t l)
{
    uint32_t lo;
    uint32_t hi;
    mul_32x32(a, l, &lo, &hi);
    if (hi >= 0x8000u) {
        return -1;
    }
    return (int32_t)((hi << 16) | (lo >> 16));
}

/* Decision 2, learning off: key = the value of a tried arm, minus infinity
 * for an untried one; the first largest in the cyclic order from offset (the
 * first tried arm beats the untried ones, later arms must be larger). */
static uint8_t greedy_arm(const int32_t *value, const uint16_t *count, uint8_t offset)
{
    uint8_t best = offset;
    uint8_t tried = 0;
    int32_t best_value = 0;
    uint8_t k;
    for (k = 0; k < SL_ARMS; k++) {
        uint8_t a = (uint8_t)((offset + k) & 7u);
        if (count[a] > 0 && (!tried || value[a] > best_value)) {
            best_value = value[a];
            best = a;
            tried = 1;
        }
    }
    return best;
}

/* Decision 2, learning on, every arm tried: key_a = value_a + bonus_a with
 * bonus_a = (b inv_sqrt_q(count_a)) >> 16 and b = (A L) >> 16, L =
 * sqrt_q(2 ln_q(n)). When b < 2^30 and every value is within +-2^30, each
 * bonus is <= b and every key fits in int32 (the AVR compares 64-bit
 * numbers in library calls); otherwise the keys are int64. Same result. */
static uint8_t ucb_arm(const int32_t *value, const uint16_t *count, uint8_t offset, int64_t a_q,
                       uint32_t n)
{
    const int32_t small = 1L << 30;
    uint32_t l_q = sl_sqrt_q((uint64_t)(2 * (int64_t)sl_ln_q(n)));
    int64_t b = -1;
    uint8_t fits;
    uint8_t best = offset;
    uint8_t k;
    if (a_q >= 0 && a_q <= (int64_t)UINT32_MAX) {
        b = mul_shr16_u32((uint32_t)a_q, l_q);
    }
    if (b < 0) {
        b = (a_q * (int64_t)l_q) >> 16;
    }
    fits = b >= 0 && b < small;
    for (k = 0; k < SL_ARMS && fits; k++) {
        fits = value[k] >= -small && value[k] < small;
    }
    if (fits) {
        int32_t best_key = 0;
        for (k = 0; k < SL_ARMS; k++) {
            uint8_t a = (uint8_t)((offset + k) & 7u);
            int32_t key = value[a] + (int32_t)mul_shr16((uint32_t)b, sl_inv_sqrt_q(count[a]));
            if (k == 0 || key > best_key) {
                best_key = key;
                best = a;
            }
        }
    } else {
        int64_t best_key = 0;
        for (k = 0; k < SL_ARMS; k++) {
            uint8_t a = (uint8_t)((offset + k) & 7u);
            int64_t key = (int64_t)value[a] + ((b * (int64_t)sl_inv_sqrt_q(count[a])) >> 16);
            if (k == 0 || key > best_key) {
                best_key = key;
                best = a;
            }
        }
    }
    return best;
}

/* A = (scale_q exploration_q) >> 16, in 32-bit products when both are >= 0. */
static int64_t bonus_a(const sl_learner *learner)
{
    int32_t scale = learner->scale_q;
    int32_t exploration = learner->cfg.exploration_q;
    if (scale >= 0 && exploration >= 0) {
        uint32_t lo;
        uint32_t hi;
        mul_32x32((uint32_t)scale, (uint32_t)exploration, &lo, &hi);
        if (hi < 0x10000UL) {
            return (int64_t)((hi << 16) | (lo >> 16));
        }
    }
    return ((int64_t)scale * exploration) >> 16;
}

/* Decision 2: learner l's vote in state s, cyclic tie-break from offset.
 * *a_q is A, computed on first use. */
static uint8_t choose_arm(const sl_learner *learner, uint8_t l, uint8_t s, uint8_t offset,
                          uint8_t learning, int64_t *a_q, uint8_t *have_a)
{
    const int32_t *value = learner->value[l][s];
    const uint16_t *count = learner->count[l][s];
    uint32_t n = 0;
    uint8_t k;
    if (!learning) {
        return greedy_arm(value, count, offset);
    }
    for (k = 0; k < SL_ARMS; k++) {
        uint8_t a = (uint8_t)((offset + k) & 7u);
        if (count[a] == 0) {
            return a; /* the first untried arm: key +infinity */
        }
        n += count[a];
    }
    if (!*have_a) {
        *a_q = bonus_a(learner);
        *have_a = 1;
    }
    return ucb_arm(value, count, offset, *a_q, n);
}

uint8_t sl_decide(sl_learner *learner, const uint8_t states[SL_LEARNERS], uint8_t block_mask,
                  uint8_t learning, uint8_t votes_out[SL_LEARNERS])
{
    uint32_t r1 = sl_pcg32_next(&learner->rng); /* 1. */
    uint32_t r2 = sl_pcg32_next(&learner->rng);
    uint32_t f[SL_ARMS] = {0};
    uint8_t histogram[SL_ARMS] = {0};
    uint32_t total = 0;
    uint32_t cumulative = 0;
    uint32_t u;
    uint32_t u_hi;
    uint8_t l;
    uint8_t i;
    uint8_t action = SL_ARMS - 1;
    int64_t a_q = 0;
    uint8_t have_a = 0;

    for (l = 0; l < SL_LEARNERS; l++) { /* 2. */
        uint8_t s = states[l] < SL_STATES ? states[l] : (uint8_t)(SL_STATES - 1);
        uint8_t vote;
        learner->states[l] = s;
        if (!(block_mask & (1u << l))) {
            vote = learner->cfg.clear_vote == SL_CLEAR_SECTOR ? l : 0;
        } else {
            uint8_t offset = (uint8_t)(r1 & 7u); /* o_l = (r1 >> 3l) & 7 */
            vote = choose_arm(learner, l, s, offset, learning, &a_q, &have_a);
        }
        r1 >>= 3;
        learner->votes[l] = vote;
        histogram[vote]++;
        if (votes_out) {
            votes_out[l] = vote;
        }
    }
    /* 3. F_i = sum over votes v of W[dist(v, i)], grouped by direction: the
     * directions at distance d from v are v + d and v - d (mod 8), one for
     * d = 0 and d = 4 (additions only: the AVR multiplies in a library call) */
    for (l = 0; l < SL_ARMS; l++) {
        uint8_t c;
        for (c = histogram[l]; c > 0; c--) {
            uint8_t d;
            for (d = 0; d < SL_KERNEL; d++) {
                uint32_t w = learner->cfg.kernel[d];
                if (w == 0) {
                    continue; /* adds nothing (the deg kernel is 0 beyond d = 0) */
                }
                f[(l + d) & 7u] += w;
                if (d != 0 && d != 4) {
                    f[(l - d) & 7u] += w;
                }
            }
        }
    }
    for (i = 0; i < SL_ARMS; i++) {
        total += f[i];
    }
    mul_32x32(r2, total, &u, &u_hi); /* 4. u = (r2 T) >> 32 */
    u = u_hi;
    for (i = 0; i < SL_ARMS; i++) {
        cumulative += f[i];
        if (cumulative > u) {
            action = i;
            break;
        }
    }
    learner->action = action; /* 5. */
    learner->valid = 1;
    return action;
}

/* ---- update ---- */

/* Update 2: the reward rate x, Q16.16. */
static int32_t reward_rate(const sl_config *cfg, uint32_t c, uint32_t p, uint16_t n)
{
    int64_t tau = (int64_t)c + p;
    int64_t u;
    if (cfg->reward == SL_REWARD_DELTA) {
        u = ((int64_t)cfg->beta_q * p - (int64_t)cfg->alpha_q * c -
             ((int64_t)n - 1) * ((int64_t)cfg->alpha_q + cfg->beta_q) * c) >>
            16;
        return (int32_t)tdiv(u * SL_ONE, tau);
    }
    if (cfg->reward == SL_REWARD_OMEGA) {
        u = (int64_t)p - c;
        return (int32_t)tdiv(u * SL_ONE, tau);
    }
    return (int32_t)(-(((int64_t)c * SL_ONE) / tau)); /* ei */
}

static void update_scale(sl_learner *learner, int32_t x)
{
    if (learner->cfg.bonus_scale == SL_BONUS_RANGE) {
        int64_t spread;
        if (x < learner->x_min) {
            learner->x_min = x;
        }
        if (x > learner->x_max) {
            learner->x_max = x;
        }
        spread = (int64_t)learner->x_max - learner->x_min;
        learner->scale_q = spread > 0 ? (int32_t)spread : (int32_t)SL_ONE;
    } else {
        int64_t d;
        uint32_t sd;
        learner->n_s += 1;
        d = (int64_t)x - learner->mean;
        learner->mean = (int32_t)(learner->mean + tdiv(d, learner->n_s));
        learner->m2 += (d * ((int64_t)x - learner->mean)) >> 16;
        sd = sl_sqrt_q((uint64_t)(learner->m2 / (int64_t)learner->n_s));
        learner->scale_q = sd > 0 ? (int32_t)(2 * (int64_t)sd) : (int32_t)SL_ONE;
    }
}

int sl_learn(sl_learner *learner, uint32_t c_ms, uint32_t p_ms, uint16_t n)
{
    int32_t x;
    uint8_t l;
    if (!learner->valid || (uint64_t)c_ms + p_ms == 0) {
        return -1;
    }
    x = reward_rate(&learner->cfg, c_ms, p_ms, n); /* 1., 2. */
    for (l = 0; l < SL_LEARNERS; l++) {           /* 3. */
        uint8_t a = learner->cfg.credit == SL_CREDIT_VOTE ? learner->votes[l] : learner->action;
        int32_t *value = &learner->value[l][learner->states[l]][a];
        uint16_t *count = &learner->count[l][learner->states[l]][a];
        if (*count == 0) {
            *value = x;
        } else {
            *value = (int32_t)(*value +
                               (((int64_t)learner->cfg.rate_q * ((int64_t)x - *value)) >> 16));
        }
        if (*count < UINT16_MAX) {
            *count += 1;
        }
    }
    update_scale(learner, x); /* 4. */
    return 0;
}
