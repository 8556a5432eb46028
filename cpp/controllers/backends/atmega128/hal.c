/* SPDX-License-Identifier: MIT */
/* The board HAL of the ATRON's MCU, an ATmega128 (avr-libc):
 *   USART0  the link (to the simulator or the FIL bridge), 8N1 at USSR_BOARD_BAUD, double speed;
 *           received bytes go through a 64-byte ring filled by the RX interrupt
 *   USART1  the console (diagnostics, LOG lines of the local transport), transmit only
 *   Timer1  CTC at 1 kHz for board_millis (started only by the local transport)
 *   sleep   idle mode while waiting for a byte or a tick
 * A real ATRON wires USART0 to whatever tethers it (or leaves it unused with the local
 * transport); at 1 Mbaud the 64-byte ring needs RTS/CTS on a real link (see docs/firmware.md). */
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>
#include <stdlib.h>

#include "board.h"

#ifndef F_CPU
#error "F_CPU (the clock frequency [Hz]) must be defined"
#endif
#ifndef USSR_BOARD_BAUD
#define USSR_BOARD_BAUD 1000000UL /* exact at 16 MHz with U2X: UBRR = 1 */
#endif
#define UBRR_VALUE ((F_CPU + 4UL * USSR_BOARD_BAUD) / (8UL * USSR_BOARD_BAUD) - 1UL)
#define RX_SIZE 64u /* a power of two */

static volatile uint8_t rx_buf[RX_SIZE];
static volatile uint8_t rx_head, rx_tail;
static uint8_t tx_pending;      /* a link byte went out since the last drain */
static uint8_t console_pending; /* a console byte went out */
static volatile uint32_t millis;

/* a byte arrived: into the ring, or (ring full) left in the UART until there is room */
ISR(USART0_RX_vect) {
  uint8_t next = (uint8_t)((rx_head + 1u) & (RX_SIZE - 1u));
  if (next == rx_tail) {
    UCSR0B &= (uint8_t)~_BV(RXCIE0);
    return;
  }
  rx_buf[rx_head] = UDR0;
  rx_head = next;
}

ISR(TIMER1_COMPA_vect) { ++millis; }

void board_init(void) {
  cli();
  rx_head = rx_tail = 0, tx_pending = console_pending = 0;
  /* frame format and double speed before the baud rate: simavr derives its byte time from all
   * three when UBRRnL is written (the hardware does not care about the order) */
  UCSR0A = _BV(U2X0), UCSR1A = _BV(U2X1);
  UCSR0C = _BV(UCSZ01) | _BV(UCSZ00), UCSR1C = _BV(UCSZ11) | _BV(UCSZ10);
  UBRR0H = (uint8_t)(UBRR_VALUE >> 8), UBRR0L = (uint8_t)UBRR_VALUE;
  UBRR1H = (uint8_t)(UBRR_VALUE >> 8), UBRR1L = (uint8_t)UBRR_VALUE;
  UCSR0B = _BV(RXEN0) | _BV(TXEN0) | _BV(RXCIE0);
  UCSR1B = _BV(TXEN1);
  set_sleep_mode(SLEEP_MODE_IDLE);
  sei();
}

/* ---- link ---------------------------------------------------------------------------------- */

void board_link_put(uint8_t b) {
  loop_until_bit_is_set(UCSR0A, UDRE0);
  UCSR0A |= _BV(TXC0); /* writing 1 clears it: drain waits for this byte */
  UDR0 = b;
  tx_pending = 1;
}

void board_link_drain(void) {
  if (tx_pending) loop_until_bit_is_set(UCSR0A, TXC0);
  tx_pending = 0;
}

uint8_t board_link_get(void) {
  uint8_t b;
  cli();
  while (rx_head == rx_tail) {
    /* sei then sleep: the wake-up interrupt cannot slip in between */
    sleep_enable();
    sei();
    sleep_cpu();
    sleep_disable();
    cli();
  }
  b = rx_buf[rx_tail];
  rx_tail = (uint8_t)((rx_tail + 1u) & (RX_SIZE - 1u));
  UCSR0B |= _BV(RXCIE0); /* there is room again */
  sei();
  return b;
}

/* ---- console ------------------------------------------------------------------------------- */

void board_console_write(const char* text) {
  while (*text) {
    loop_until_bit_is_set(UCSR1A, UDRE1);
    UCSR1A |= _BV(TXC1);
    UDR1 = (uint8_t)*text++;
    console_pending = 1;
  }
}

/* ---- time and power ------------------------------------------------------------------------ */

void board_clock_start(void) {
  TCCR1A = 0;
  TCCR1B = _BV(WGM12) | _BV(CS11) | _BV(CS10); /* CTC, clock / 64 */
  OCR1A = (uint16_t)(F_CPU / 64UL / 1000UL - 1UL);
  TIMSK |= _BV(OCIE1A);
}

uint32_t board_millis(void) {
  uint32_t t;
  uint8_t sreg = SREG;
  cli();
  t = millis;
  SREG = sreg;
  return t;
}

void board_idle(void) {
  sleep_enable();
  sleep_cpu();
  sleep_disable();
}

void board_halt(uint8_t code) {
  board_link_drain();
  if (console_pending) loop_until_bit_is_set(UCSR1A, TXC1);
  sleep_enable();
  /* the exit code in r24, interrupts off, then SLEEP: simavr stops there (cpu_Done) and the FIL
   * bridge reads r24; a real module sleeps until reset */
  __asm__ __volatile__("mov r24, %0\n\tcli\n1:\tsleep\n\trjmp 1b" ::"r"(code) : "r24");
  for (;;) {}
}

/* main returned (or the controller called exit): halt with its status, as a host process ends */
void exit(int status) { board_halt((uint8_t)status); }
