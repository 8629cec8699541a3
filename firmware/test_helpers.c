/*
 * test_helpers.c - host checks of the arithmetic helpers against their
 * definitions (docs/model.md, Functions): sl_isqrt is floor(sqrt(x)) for
 * any x, sl_sqrt_q is isqrt(x << 16) on both of its paths, ln_q and inv_sqrt_q follow the
 * table rules; sl_learn's refusals and the state clamp. Exit status 0 when
 * all hold.  make unit
 */
#include <stdio.h>

#include "swarm_learner.h"

static uint64_t rng = 88172645463325252ULL;

static uint64_t next(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return rng;
}

static int sqrt_q_ok(uint64_t x)
{
    unsigned __int128 big = (unsigned __int128)x << 16;
    unsigned __int128 r = sl_sqrt_q(x);
    return r * r <= big && (r + 1) * (r + 1) > big;
}

static int isqrt_ok(uint64_t x)
{
    unsigned __int128 r = sl_isqrt(x);
    return r * r <= x && (r + 1) * (r + 1) > x;
}

int main(void)
{
    long failures = 0;
    long i;
    uint32_t n;
    for (i = 0; i < 2000000; i++) {
        uint64_t x = next() >> (next() & 63);
        failures += !isqrt_ok(x);
        failures += !isqrt_ok(x & 0xFFFFFFFFFFULL);
        failures += !sqrt_q_ok(x & 0xFFFFFFULL) + !sqrt_q_ok(x >> 16); /* < 2^24: 32-bit path */
    }
    for (n = 0; n < (1u << 24); n += 1 + (n >> 12)) {
        failures += !sqrt_q_ok(n) + !sqrt_q_ok(n ? n - 1 : 0);
    }
    for (n = 0; n < (1u << 20); n++) {
        uint64_t sq = (uint64_t)n * n;
        failures += !isqrt_ok(sq) + !isqrt_ok(sq + 2 * (uint64_t)n) + !isqrt_ok(sq ? sq - 1 : 0);
    }
    failures += !isqrt_ok(UINT64_MAX) + !isqrt_ok((1ULL << 40) - 1) + !isqrt_ok(1ULL << 40);
    /* ln_q: exact at powers of two and monotone; inv_sqrt_q: monotone, 1 -> 65536 */
    for (n = 1; n < 70000; n++) {
        failures += sl_ln_q(n + 1) < sl_ln_q(n);
        if (n < 65535) {
            failures += sl_inv_sqrt_q((uint16_t)(n + 1)) > sl_inv_sqrt_q((uint16_t)n);
        }
    }
    for (n = 0; n < 32; n++) {
        failures += sl_ln_q(1ul << n) != (int32_t)(n * 45426ul);
    }
    failures += sl_inv_sqrt_q(1) != 65536u || sl_inv_sqrt_q(256) != 4096u;
    { /* sl_learn refuses without a stage or with tau = 0; states >= S are clamped */
        static sl_learner learner;
        static const sl_config config = {6554, 65536, 65536, 65536, 0, 1, 0, 0,
                                         {65536, 0, 0, 0, 0}};
        uint8_t states[SL_LEARNERS] = {0, 0, 0, 0, 0, 0, 0, 200};
        sl_init(&learner, &config, 1, 2);
        failures += sl_learn(&learner, 100, 900, 1) != -1 || learner.n_s != 0;
        (void)sl_decide(&learner, states, 0xFF, 1, NULL);
        failures += learner.states[7] != SL_STATES - 1;
        failures += sl_learn(&learner, 0, 0, 1) != -1 || learner.n_s != 0;
        failures += sl_learn(&learner, 100, 900, 1) != 0 || learner.n_s != 1;
    }
    printf("%s: %ld failures\n", failures ? "FAIL" : "ok", failures);
    return failures != 0;
}
