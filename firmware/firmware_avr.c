/*
 * firmware_avr.c - the learner on an ATmega328P at 16 MHz, driven through
 * USART0 by the framing of protocol.h (the simavr runner, or a real board's
 * serial port). It times each sl_decide and sl_learn call with Timer1 and
 * measures its stack by painting free RAM at start-up.
 */
#include <avr/interrupt.h>
#include <avr/io.h>
#include <stdint.h>

#include "protocol.h"
#include "swarm_learner.h"

extern uint8_t _end;    /* end of .bss: the first byte free RAM */
extern uint8_t __stack; /* RAMEND, where the stack starts */

static sl_learner learner;
static sl_config config;
static uint8_t frame[SLP_CONFIG_LEN];
static volatile uint16_t timer_overflows;
static uint16_t timer_overhead;
static uint16_t sp_main;

/* Paint free RAM before main (.init3: SP and r1 are set, .data/.bss not yet;
 * naked, so it has no frame and touches no stack). */
void paint_stack(void) __attribute__((naked, used, section(".init3")));
void paint_stack(void)
{
    uint8_t *p = &_end;
    while (p <= &__stack) {
        *p++ = SLP_PAINT;
    }
}

static uint16_t stack_peak(void)
{
    const uint8_t *p = &_end;
    while (p <= &__stack && *p == SLP_PAINT) {
        p++;
    }
    return (uint16_t)(&__stack - p + 1);
}

ISR(TIMER1_OVF_vect)
{
    timer_overflows++;
}

static void timer_start(void)
{
    cli();
    timer_overflows = 0;
    TCNT1 = 0;
    TIFR1 = _BV(TOV1);
    sei();
}

static uint32_t timer_stop(void)
{
    uint16_t t;
    uint32_t o;
    cli();
    t = TCNT1;
    o = timer_overflows;
    if ((TIFR1 & _BV(TOV1)) && t < 0x8000u) {
        o++; /* an overflow the ISR has not counted yet */
    }
    sei();
    return (o << 16) + t;
}

static void uart_init(void)
{
    UBRR0 = 0; /* 2 Mbaud with U2X0 at 16 MHz */
    UCSR0A = _BV(U2X0);
    UCSR0C = _BV(UCSZ01) | _BV(UCSZ00);
    UCSR0B = _BV(RXEN0) | _BV(TXEN0);
}

static uint8_t uart_get(void)
{
    while (!(UCSR0A & _BV(RXC0))) {
    }
    return UDR0;
}

static void uart_put(uint8_t c)
{
    while (!(UCSR0A & _BV(UDRE0))) {
    }
    UDR0 = c;
}

static void put_u16(uint16_t v)
{
    uart_put((uint8_t)v);
    uart_put((uint8_t)(v >> 8));
}

static void put_u32(uint32_t v)
{
    put_u16((uint16_t)v);
    put_u16((uint16_t)(v >> 16));
}

static uint32_t get_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) |
           ((uint32_t)p[3] << 24);
}

static uint64_t get_u64(const uint8_t *p)
{
    return (uint64_t)get_u32(p) | ((uint64_t)get_u32(p + 4) << 32);
}

static void read_frame(uint8_t len)
{
    uint8_t i;
    for (i = 0; i < len; i++) {
        frame[i] = uart_get();
    }
}

static void on_config(void)
{
    uint8_t i;
    read_frame(SLP_CONFIG_LEN);
    config.rate_q = (int32_t)get_u32(frame);
    config.exploration_q = (int32_t)get_u32(frame + 4);
    config.alpha_q = (int32_t)get_u32(frame + 8);
    config.beta_q = (int32_t)get_u32(frame + 12);
    config.reward = frame[16];
    config.bonus_scale = frame[17];
    config.credit = frame[18];
    config.clear_vote = frame[19];
    for (i = 0; i < SL_KERNEL; i++) {
        config.kernel[i] = get_u32(frame + 20 + 4 * i);
    }
    uart_put(SLP_ACK);
}

static void on_decide(void)
{
    uint8_t votes[SL_LEARNERS];
    uint8_t action;
    uint8_t i;
    uint32_t cycles;
    read_frame(SLP_DECIDE_LEN);
    PORTB |= _BV(SLP_MARKER_PIN);
    timer_start();
    action = sl_decide(&learner, frame + 1, frame[9], frame[0], votes);
    cycles = timer_stop() - timer_overhead;
    PORTB &= (uint8_t)~_BV(SLP_MARKER_PIN);
    uart_put('d');
    uart_put(action);
    for (i = 0; i < SL_LEARNERS; i++) {
        uart_put(votes[i]);
    }
    put_u32(cycles);
}

static void on_learn(void)
{
    int status;
    uint32_t cycles;
    read_frame(SLP_LEARN_LEN);
    PORTB |= _BV(SLP_MARKER_PIN);
    timer_start();
    status = sl_learn(&learner, get_u32(frame), get_u32(frame + 4),
                      (uint16_t)(frame[8] | (frame[9] << 8)));
    cycles = timer_stop() - timer_overhead;
    PORTB &= (uint8_t)~_BV(SLP_MARKER_PIN);
    uart_put('l');
    uart_put((uint8_t)status);
    put_u32(cycles);
}

int main(void)
{
    DDRB = _BV(SLP_MARKER_PIN);
    TCCR1A = 0;
    TCCR1B = _BV(CS10); /* clk/1, normal mode */
    TIMSK1 = _BV(TOIE1);
    uart_init();
    sei();
    timer_start();
    timer_overhead = (uint16_t)timer_stop();
    sp_main = (uint16_t)(&__stack - (uint8_t *)SP);
    uart_put(SLP_READY);
    for (;;) {
        uint8_t command = uart_get();
        switch (command) {
        case SLP_CONFIG:
            on_config();
            break;
        case SLP_ROBOT:
            read_frame(SLP_ROBOT_LEN);
            sl_init(&learner, &config, get_u64(frame), get_u64(frame + 8));
            uart_put(SLP_ACK);
            break;
        case SLP_DECIDE:
            on_decide();
            break;
        case SLP_LEARN:
            on_learn();
            break;
        case SLP_REPORT:
            uart_put('s');
            put_u16(stack_peak());
            put_u16(sp_main);
            put_u16(timer_overhead);
            put_u16((uint16_t)(&__stack - &_end + 1));
            break;
        default:
            uart_put('?');
            break;
        }
    }
}
