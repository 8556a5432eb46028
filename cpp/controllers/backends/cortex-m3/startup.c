/* SPDX-License-Identifier: MIT */
/* Reset and the vector table of a Cortex-M3 (STM32F103 layout: 16 core vectors, 43 IRQs): copy
 * .data from flash, zero .bss, run main and halt with its status. An unexpected fault or
 * interrupt halts the board with exit code 4. The symbols come from cortex-m3.ld. */
#include <stdint.h>

#include "board.h"

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
extern int main(void);
void Reset_Handler(void);
void Default_Handler(void);
void USART1_IRQHandler(void);
void SysTick_Handler(void);

#define IRQ_USART1 37 /* STM32F103: USART1 global interrupt */

void Reset_Handler(void) {
  uint32_t *src = &_sidata, *dst;
  for (dst = &_sdata; dst < &_edata;) *dst++ = *src++;
  for (dst = &_sbss; dst < &_ebss;) *dst++ = 0;
  board_halt((uint8_t)main());
}

void Default_Handler(void) { board_halt(4); }

typedef void (*Vector)(void);

/* the table: initial stack pointer, then handlers (0: reserved, or an IRQ the HAL never enables) */
__attribute__((section(".isr_vector"), used)) static const Vector vectors[16 + 43] = {
    (Vector)(uintptr_t)&_estack,
    Reset_Handler,
    Default_Handler,
    Default_Handler, /* NMI, HardFault */
    Default_Handler,
    Default_Handler,
    Default_Handler,
    0,
    0,
    0,
    0, /* MemManage .. */
    Default_Handler,
    Default_Handler,
    0,
    Default_Handler,
    SysTick_Handler, /* SVC .. SysTick */
    [16 + IRQ_USART1] = USART1_IRQHandler,
};
