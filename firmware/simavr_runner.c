/*
 * simavr_runner.c - runs build/firmware.elf on a simulated ATmega328P at
 * 16 MHz (libsimavr) and replays a trace file (stdin) through its UART, one
 * frame of protocol.h at a time. Writes "action v0 .. v7" per D record to
 * stdout, like the host harness.
 *
 *   simavr_runner [-m measurements.txt] build/firmware.elf < trace.txt
 *
 * With -m, one line per timed call and a final report:
 *   D <learning> <block_mask> <timer_cycles> <marker_cycles>
 *   L <timer_cycles> <marker_cycles>
 *   S <stack_peak> <sp_main> <timer_overhead> <ram_free>
 * timer_cycles: the firmware's Timer1 count (clk/1, overflows counted, its
 * own overhead subtracted); marker_cycles: the simulator's cycle counter
 * between the firmware's PORTB0 edges around the same call (a cross-check).
 */
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <avr_ioport.h>
#include <avr_uart.h>
#include <sim_avr.h>
#include <sim_elf.h>

#include "protocol.h"
#include "trace.h"

#define REPLY_MAX 32
#define CYCLE_LIMIT 800000000ULL /* 50 s of simulated time per frame: a hang */

typedef struct {
    uint8_t reply[REPLY_MAX];
    unsigned got;
    uint64_t marker_rise;
    uint64_t marker_cycles;
    avr_t *avr;
} runner_state;

static void on_uart_out(struct avr_irq_t *irq, uint32_t value, void *param)
{
    runner_state *st = param;
    (void)irq;
    if (st->got < REPLY_MAX) {
        st->reply[st->got] = (uint8_t)value;
    }
    st->got++;
}

static void on_marker(struct avr_irq_t *irq, uint32_t value, void *param)
{
    runner_state *st = param;
    (void)irq;
    if (value) {
        st->marker_rise = st->avr->cycle;
    } else {
        st->marker_cycles = st->avr->cycle - st->marker_rise;
    }
}

/* Runs the simulator until `want` reply bytes have arrived. */
static int run_until(runner_state *st, unsigned want)
{
    uint64_t start = st->avr->cycle;
    while (st->got < want) {
        int state = avr_run(st->avr);
        if (state == cpu_Done || state == cpu_Crashed) {
            fprintf(stderr, "simavr_runner: the firmware stopped (state %d)\n", state);
            return -1;
        }
        if (st->avr->cycle - start > CYCLE_LIMIT) {
            fprintf(stderr, "simavr_runner: no reply after %llu cycles\n",
                    (unsigned long long)CYCLE_LIMIT);
            return -1;
        }
    }
    return 0;
}

static unsigned put_u32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
    p[2] = (uint8_t)(v >> 16);
    p[3] = (uint8_t)(v >> 24);
    return 4;
}

static uint32_t get_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) |
           ((uint32_t)p[3] << 24);
}

/* Sends one frame and waits for its reply (first byte `reply_cmd`). */
static int exchange(runner_state *st, avr_irq_t *in, const uint8_t *frame, unsigned len,
                    uint8_t reply_cmd, unsigned reply_len)
{
    unsigned i;
    st->got = 0;
    for (i = 0; i < len; i++) {
        avr_raise_irq(in, frame[i]);
    }
    if (run_until(st, 1 + reply_len) != 0) {
        return -1;
    }
    if (st->reply[0] != reply_cmd || st->got != 1 + reply_len) {
        fprintf(stderr, "simavr_runner: unexpected reply '%c' (%u bytes) to '%c'\n",
                st->reply[0], st->got, frame[0]);
        return -1;
    }
    return 0;
}

static int frame_of(const tr_record *rec, uint8_t *f, unsigned *len, uint8_t *reply,
                    unsigned *reply_len)
{
    unsigned n = 1;
    int i;
    switch (rec->kind) {
    case TR_CONFIG:
        f[0] = SLP_CONFIG;
        n += put_u32(f + n, (uint32_t)rec->config.rate_q);
        n += put_u32(f + n, (uint32_t)rec->config.exploration_q);
        n += put_u32(f + n, (uint32_t)rec->config.alpha_q);
        n += put_u32(f + n, (uint32_t)rec->config.beta_q);
        f[n++] = rec->config.reward;
        f[n++] = rec->config.bonus_scale;
        f[n++] = rec->config.credit;
        f[n++] = rec->config.clear_vote;
        for (i = 0; i < SL_KERNEL; i++) {
            n += put_u32(f + n, rec->config.kernel[i]);
        }
        *reply = SLP_ACK;
        *reply_len = SLP_ACK_REPLY_LEN;
        break;
    case TR_ROBOT:
        f[0] = SLP_ROBOT;
        n += put_u32(f + n, (uint32_t)rec->initstate);
        n += put_u32(f + n, (uint32_t)(rec->initstate >> 32));
        n += put_u32(f + n, (uint32_t)rec->initseq);
        n += put_u32(f + n, (uint32_t)(rec->initseq >> 32));
        *reply = SLP_ACK;
        *reply_len = SLP_ACK_REPLY_LEN;
        break;
    case TR_DECIDE:
        f[0] = SLP_DECIDE;
        f[n++] = rec->learning;
        for (i = 0; i < SL_LEARNERS; i++) {
            f[n++] = rec->s[i];
        }
        f[n++] = rec->block_mask;
        *reply = 'd';
        *reply_len = SLP_DECIDE_REPLY_LEN;
        break;
    case TR_LEARN:
        f[0] = SLP_LEARN;
        n += put_u32(f + n, rec->c_ms);
        n += put_u32(f + n, rec->p_ms);
        f[n++] = (uint8_t)rec->n;
        f[n++] = (uint8_t)(rec->n >> 8);
        *reply = 'l';
        *reply_len = SLP_LEARN_REPLY_LEN;
        break;
    default:
        return -1;
    }
    *len = n;
    return 0;
}

/* simavr's messages go to stderr (stdout carries the decisions), errors only. */
static void quiet_logger(avr_t *avr, const int level, const char *format, va_list ap)
{
    (void)avr;
    if (level <= LOG_ERROR) {
        vfprintf(stderr, format, ap);
    }
}

static avr_t *load(const char *elf_path, runner_state *st)
{
    static elf_firmware_t fw;
    uint32_t flags = 0;
    avr_t *avr;
    avr_global_logger_set(quiet_logger);
    if (elf_read_firmware(elf_path, &fw) != 0) {
        fprintf(stderr, "simavr_runner: cannot read %s\n", elf_path);
        return NULL;
    }
    strcpy(fw.mmcu, "atmega328p");
    fw.frequency = 16000000;
    avr = avr_make_mcu_by_name(fw.mmcu);
    if (avr == NULL || avr_init(avr) != 0) {
        fprintf(stderr, "simavr_runner: no atmega328p in libsimavr\n");
        return NULL;
    }
    avr_load_firmware(avr, &fw);
    avr->log = 0;
    /* no console echo, no real-time sleep while the firmware polls the UART */
    avr_ioctl(avr, AVR_IOCTL_UART_GET_FLAGS('0'), &flags);
    flags &= ~(uint32_t)(AVR_UART_FLAG_STDIO | AVR_UART_FLAG_POLL_SLEEP);
    avr_ioctl(avr, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
    st->avr = avr;
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT),
                            on_uart_out, st);
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ('B'), SLP_MARKER_PIN),
                            on_marker, st);
    return avr;
}

int main(int argc, char **argv)
{
    static runner_state st;
    FILE *measure = NULL;
    tr_record rec = {0};
    avr_irq_t *in;
    int opt;
    int have_robot = 0;
    uint8_t frame[64];

    while ((opt = getopt(argc, argv, "m:")) != -1) {
        if (opt == 'm' && (measure = fopen(optarg, "w")) != NULL) {
            continue;
        }
        fprintf(stderr, "usage: simavr_runner [-m measurements.txt] firmware.elf < trace\n");
        return 2;
    }
    if (optind != argc - 1 || load(argv[optind], &st) == NULL) {
        return 2;
    }
    in = avr_io_getirq(st.avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);
    if (run_until(&st, 1) != 0 || st.reply[0] != SLP_READY) {
        fprintf(stderr, "simavr_runner: the firmware did not start\n");
        return 1;
    }
    for (;;) {
        unsigned len = 0;
        unsigned reply_len = 0;
        uint8_t reply = 0;
        tr_kind kind = tr_read(stdin, &rec);
        if (kind == TR_END) {
            break;
        }
        if (kind == TR_ERROR) {
            return 1;
        }
        if ((kind == TR_DECIDE || kind == TR_LEARN) && !have_robot) {
            fprintf(stderr, "trace line %ld: D or L before R\n", rec.line);
            return 1;
        }
        have_robot |= kind == TR_ROBOT;
        frame_of(&rec, frame, &len, &reply, &reply_len);
        if (exchange(&st, in, frame, len, reply, reply_len) != 0) {
            return 1;
        }
        if (kind == TR_DECIDE) {
            const uint8_t *r = st.reply;
            printf("%u %u %u %u %u %u %u %u %u\n", r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8],
                   r[9]);
            if (measure) {
                fprintf(measure, "D %u %u %lu %llu\n", rec.learning, rec.block_mask,
                        (unsigned long)get_u32(r + 10), (unsigned long long)st.marker_cycles);
            }
        } else if (kind == TR_LEARN) {
            if (st.reply[1] != 0) {
                fprintf(stderr, "trace line %ld: sl_learn refused the update\n", rec.line);
                return 1;
            }
            if (measure) {
                fprintf(measure, "L %lu %llu\n", (unsigned long)get_u32(st.reply + 2),
                        (unsigned long long)st.marker_cycles);
            }
        }
    }
    frame[0] = SLP_REPORT;
    if (exchange(&st, in, frame, 1, 's', SLP_REPORT_REPLY_LEN) != 0) {
        return 1;
    }
    if (measure) {
        const uint8_t *r = st.reply;
        fprintf(measure, "S %u %u %u %u\n", r[1] | (r[2] << 8), r[3] | (r[4] << 8),
                r[5] | (r[6] << 8), r[7] | (r[8] << 8));
        fclose(measure);
    }
    return 0;
}
