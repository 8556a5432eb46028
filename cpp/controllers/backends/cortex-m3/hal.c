/* SPDX-License-Identifier: MIT */
/* The board HAL of a generic Cortex-M3, written for the STM32F103 register map (the most common
 * M3; another part changes the addresses below):
 *   USART1 (PA9/PA10)  the link, 8N1 at USSR_BOARD_BAUD, RX through a 64-byte ring (interrupt)
 *   USART2 (PA2)       the console, transmit only
 *   SysTick            1 kHz for board_millis
 *   WFI                idle until the next interrupt
 * SKELETON: the clock tree stays at the reset default (8 MHz internal RC); a real board sets up
 * its PLL here and changes F_CPU. */
#include "board.h"

#ifndef F_CPU
#error "F_CPU (the core clock [Hz]) must be defined"
#endif
#ifndef USSR_BOARD_BAUD
#define USSR_BOARD_BAUD 115200UL
#endif
#define RX_SIZE 64u /* a power of two */

#define REG(addr) (*(volatile uint32_t*)(addr))
/* reset and clock control, GPIO port A */
#define RCC_APB2ENR REG(0x40021018u)
#define RCC_APB1ENR REG(0x4002101Cu)
#define GPIOA_CRL REG(0x40010800u)
#define GPIOA_CRH REG(0x40010804u)
/* the two USARTs: status, data, baud rate, control 1 */
#define USART1_BASE 0x40013800u
#define USART2_BASE 0x40004400u
#define USART_SR(b) REG((b) + 0x00u)
#define USART_DR(b) REG((b) + 0x04u)
#define USART_BRR(b) REG((b) + 0x08u)
#define USART_CR1(b) REG((b) + 0x0Cu)
#define SR_RXNE (1u << 5)
#define SR_TC (1u << 6)
#define SR_TXE (1u << 7)
#define CR1_RE (1u << 2)
#define CR1_TE (1u << 3)
#define CR1_RXNEIE (1u << 5)
#define CR1_UE (1u << 13)
/* core: SysTick and the NVIC's set-enable register for IRQs 32..63 */
#define SYST_CSR REG(0xE000E010u)
#define SYST_RVR REG(0xE000E014u)
#define SYST_CVR REG(0xE000E018u)
#define NVIC_ISER1 REG(0xE000E104u)
#define IRQ_USART1 37u

static volatile uint8_t rx_buf[RX_SIZE];
static volatile uint8_t rx_head, rx_tail;
static uint8_t tx_pending, console_pending;
static volatile uint32_t millis;
extern volatile uint8_t board_exit_code;

void USART1_IRQHandler(void);
void SysTick_Handler(void);

/* a byte arrived: into the ring, or (ring full) left in the USART until there is room */
void USART1_IRQHandler(void) {
  uint8_t next = (uint8_t)((rx_head + 1u) & (RX_SIZE - 1u));
  if (next == rx_tail) {
    USART_CR1(USART1_BASE) &= ~CR1_RXNEIE;
    return;
  }
  rx_buf[rx_head] = (uint8_t)USART_DR(USART1_BASE);
  rx_head = next;
}

void SysTick_Handler(void) { ++millis; }

static void irq_off(void) { __asm__ __volatile__("cpsid i" ::: "memory"); }
static void irq_on(void) { __asm__ __volatile__("cpsie i" ::: "memory"); }

void board_init(void) {
  irq_off();
  rx_head = rx_tail = 0, tx_pending = console_pending = 0;
  RCC_APB2ENR |= (1u << 2) | (1u << 14);      /* GPIOA, USART1 */
  RCC_APB1ENR |= (1u << 17);                  /* USART2 */
  GPIOA_CRH = (GPIOA_CRH & ~0xF0u) | 0xB0u;   /* PA9: alternate push-pull output */
  GPIOA_CRL = (GPIOA_CRL & ~0xF00u) | 0xB00u; /* PA2: alternate push-pull output */
  USART_BRR(USART1_BASE) = (uint32_t)((F_CPU + USSR_BOARD_BAUD / 2u) / USSR_BOARD_BAUD);
  USART_BRR(USART2_BASE) = (uint32_t)((F_CPU + USSR_BOARD_BAUD / 2u) / USSR_BOARD_BAUD);
  USART_CR1(USART1_BASE) = CR1_UE | CR1_TE | CR1_RE | CR1_RXNEIE;
  USART_CR1(USART2_BASE) = CR1_UE | CR1_TE;
  NVIC_ISER1 = 1u << (IRQ_USART1 - 32u);
  irq_on();
}

/* ---- link ---------------------------------------------------------------------------------- */

void board_link_put(uint8_t b) {
  while (!(USART_SR(USART1_BASE) & SR_TXE)) {}
  USART_DR(USART1_BASE) = b;
  tx_pending = 1;
}

void board_link_drain(void) {
  if (tx_pending)
    while (!(USART_SR(USART1_BASE) & SR_TC)) {}
  tx_pending = 0;
}

uint8_t board_link_get(void) {
  uint8_t b;
  irq_off();
  while (rx_head == rx_tail) {
    /* WFI wakes on a pending interrupt even while they are masked: no lost wake-up */
    __asm__ __volatile__("wfi");
    irq_on();
    irq_off();
  }
  b = rx_buf[rx_tail];
  rx_tail = (uint8_t)((rx_tail + 1u) & (RX_SIZE - 1u));
  USART_CR1(USART1_BASE) |= CR1_RXNEIE; /* there is room again */
  irq_on();
  return b;
}

/* ---- console ------------------------------------------------------------------------------- */

void board_console_write(const char* text) {
  while (*text) {
    while (!(USART_SR(USART2_BASE) & SR_TXE)) {}
    USART_DR(USART2_BASE) = (uint8_t)*text++;
    console_pending = 1;
  }
}

/* ---- time and power ------------------------------------------------------------------------ */

void board_clock_start(void) {
  SYST_RVR = F_CPU / 1000u - 1u;
  SYST_CVR = 0;
  SYST_CSR = 7u; /* processor clock, interrupt, on */
}

uint32_t board_millis(void) { return millis; /* one aligned 32-bit load: atomic on an M3 */ }

void board_idle(void) { __asm__ __volatile__("wfi"); }

volatile uint8_t board_exit_code; /* for a debugger: why the board halted */

void board_halt(uint8_t code) {
  board_exit_code = code;
  board_link_drain();
  if (console_pending)
    while (!(USART_SR(USART2_BASE) & SR_TC)) {}
  irq_off();
  for (;;) __asm__ __volatile__("wfi");
}

/* the controller called exit (newlib ends there): halt with its status */
void _exit(int status);
void _exit(int status) { board_halt((uint8_t)status); }
