/* SPDX-License-Identifier: MIT */
/* One simulated AVR (libsimavr) as the FIL bridge sees it: firmware loaded from an ELF, the
 * link UART as a byte queue each way (flow-controlled by simavr's XON/XOFF), the console UART
 * as text lines, and runs bounded by a cycle count. */
#ifndef USSR_FIL_MCU_H
#define USSR_FIL_MCU_H

#include <stddef.h>
#include <stdint.h>

struct avr_t;
struct avr_irq_t;

#define MCU_IN_MAX 65536 /* link bytes waiting to enter the UART [bytes] */
#define MCU_LINE_MAX 256 /* longest console line kept [bytes] */

/** Why mcu_run returned. */
typedef enum {
  MCU_STOPPED, /* the output callback asked to stop (a frame of interest is complete) */
  MCU_LIMIT,   /* the cycle limit was reached */
  MCU_IDLE,    /* asleep, with every input byte consumed: waiting for more */
  MCU_HALTED,  /* the firmware stopped (board_halt: interrupts off, SLEEP); code in r24 */
  MCU_CRASHED, /* simavr found an invalid instruction or jump */
  MCU_STACK    /* the stack pointer went below the end of .data + .bss */
} McuStatus;

/** Receives every byte the firmware sends on the link UART. */
typedef void (*McuOutput)(void* ctx, uint8_t byte);
/** Receives every complete line the firmware writes on the console UART (no newline). */
typedef void (*McuConsole)(void* ctx, const char* line);

/** One simulated MCU with its UART plumbing (all state of the bridge's MCU side). */
typedef struct {
  struct avr_t* avr;
  uint32_t hz;               /* clock [Hz] */
  uint16_t ram_start;        /* first SRAM address */
  uint16_t data_end;         /* first SRAM address above .data + .bss */
  uint16_t ramend;           /* last SRAM address */
  uint16_t sp_min;           /* lowest stack pointer seen */
  struct avr_irq_t* link_in; /* simavr's input IRQ of the link UART */
  uint8_t in[MCU_IN_MAX];    /* link bytes not yet in the UART */
  size_t in_head, in_len;
  int xoff;       /* the UART's receive FIFO is full */
  int fifo_empty; /* the UART's receive FIFO is empty */
  int stop;       /* set by the output callback to end mcu_run */
  McuOutput output;
  McuConsole console;
  void* ctx;
  char line[MCU_LINE_MAX + 1]; /* console line being collected */
  size_t line_len;
  uint64_t asleep;   /* cycles spent asleep */
  uint32_t* profile; /* instructions executed per flash word while running, or NULL */
} Mcu;

/// Load firmware (an ELF) into a new simulated part mmcu at hz; returns 0, or -1 with err set.
int mcu_open(Mcu* m, const char* elf, const char* mmcu, uint32_t hz, McuOutput output, McuConsole console, void* ctx,
             char* err, size_t errlen);
/// Queue n bytes for the firmware's link UART; returns -1 if the queue would overflow.
int mcu_feed(Mcu* m, const uint8_t* data, size_t n);
/// Run until stopped, idle (waiting for input), halted, crashed or the cycle count reaches limit.
McuStatus mcu_run(Mcu* m, uint64_t limit);
/// Let simulated time pass up to cycle target (MCU_LIMIT then): an idle MCU skips there, a busy
/// one runs.
McuStatus mcu_advance(Mcu* m, uint64_t target);
/// The current cycle count.
uint64_t mcu_cycle(const Mcu* m);
/// The program counter [byte address].
uint32_t mcu_pc(const Mcu* m);
/// The exit code a halted firmware left in r24.
uint8_t mcu_exit_code(const Mcu* m);

#endif /* USSR_FIL_MCU_H */
