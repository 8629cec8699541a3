/*
 * protocol.h - the UART framing between the simavr runner (host) and the
 * firmware (ATmega328P). Lock-step: the host sends one frame, the firmware
 * answers with exactly one frame before the next is sent. Every frame is a
 * command byte and a fixed-length payload; integers are little-endian.
 *
 *   firmware, once ready:  '!'
 *   host -> firmware                        firmware -> host
 *   'C' config   40 B                       'k'
 *       rate_q, exploration_q, alpha_q, beta_q (int32), reward, bonus_scale,
 *       credit, clear_vote (uint8), W0..W4 (uint32)
 *   'R' robot    16 B                       'k'
 *       initstate, initseq (uint64): sl_init, a fresh learner
 *   'D' decide   10 B                       'd' action votes[8] cycles(u32)  13 B
 *       learning (uint8), states[8] (uint8), block_mask (uint8)
 *   'L' learn    10 B                       'l' status(u8) cycles(u32)        5 B
 *       c_ms, p_ms (uint32), n (uint16)
 *   'S' report    0 B                       's' stack_peak(u16) sp_main(u16)
 *                                               timer_overhead(u16) ram_free(u16) 8 B
 *
 * cycles: CPU cycles of the sl_decide / sl_learn call, from Timer1 at clk/1
 * with overflow counting, the measurement's own overhead subtracted.
 * stack_peak: bytes of stack ever used since reset (stack painting);
 * sp_main: bytes of stack in use at the call site in main's loop;
 * ram_free: bytes between the end of .bss and RAMEND painted at start-up.
 */
#ifndef SWARM_PROTOCOL_H
#define SWARM_PROTOCOL_H

#define SLP_READY '!'
#define SLP_CONFIG 'C'
#define SLP_ROBOT 'R'
#define SLP_DECIDE 'D'
#define SLP_LEARN 'L'
#define SLP_REPORT 'S'
#define SLP_ACK 'k'

#define SLP_CONFIG_LEN 40
#define SLP_ROBOT_LEN 16
#define SLP_DECIDE_LEN 10
#define SLP_LEARN_LEN 10
#define SLP_REPORT_LEN 0

#define SLP_ACK_REPLY_LEN 0    /* after the reply's command byte */
#define SLP_DECIDE_REPLY_LEN 13
#define SLP_LEARN_REPLY_LEN 5
#define SLP_REPORT_REPLY_LEN 8

#define SLP_MARKER_PIN 0 /* PORTB bit set high around each timed call */
#define SLP_PAINT 0xC5   /* the stack-painting pattern */

#endif
