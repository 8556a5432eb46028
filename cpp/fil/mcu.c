/* SPDX-License-Identifier: MIT */
/* The simulated AVR of the FIL bridge, on libsimavr. The link is UART 0 and the console UART 1
 * (backends/atmega128/hal.c); simavr's own UART printing and its wall-clock pacing are off, so
 * simulated MCU time runs as fast as the host can execute it. */
#include "mcu.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include <avr_uart.h>
#include <sim_avr.h>
#include <sim_elf.h>

/* ---- simavr plumbing ----------------------------------------------------------------------- */

/* simavr messages: errors and warnings on stderr, the rest dropped */
static void logger(avr_t* avr, const int level, const char* format, va_list ap) {
  (void)avr;
  if (level > LOG_WARNING) return;
  fputs("ussr-fil: simavr: ", stderr);
  vfprintf(stderr, format, ap);
}

/* raw mode would pace sleeps to the wall clock: never wait, just count them (simavr adds
 * how_long + 1 cycles after this call) */
static void no_sleep(avr_t* avr, avr_cycle_count_t how_long) { ((Mcu*)avr->custom.data)->asleep += how_long + 1; }

/* push queued link bytes while the UART's FIFO has room */
static void feed_pending(Mcu* m) {
  while (!m->xoff && m->in_head < m->in_len) {
    m->fifo_empty = 0;
    avr_raise_irq(m->link_in, m->in[m->in_head++]);
  }
  if (m->in_head == m->in_len) m->in_head = m->in_len = 0;
}

static void on_xon(struct avr_irq_t* irq, uint32_t value, void* param) {
  Mcu* m = (Mcu*)param;
  (void)irq, (void)value;
  m->xoff = 0, m->fifo_empty = 1;
  feed_pending(m);
}

static void on_xoff(struct avr_irq_t* irq, uint32_t value, void* param) {
  (void)irq;
  ((Mcu*)param)->xoff = value != 0;
}

static void on_link_out(struct avr_irq_t* irq, uint32_t value, void* param) {
  Mcu* m = (Mcu*)param;
  (void)irq;
  m->output(m->ctx, (uint8_t)value);
}

static void on_console_out(struct avr_irq_t* irq, uint32_t value, void* param) {
  Mcu* m = (Mcu*)param;
  (void)irq;
  if (value == '\n' || m->line_len == MCU_LINE_MAX) {
    m->line[m->line_len] = 0;
    m->console(m->ctx, m->line);
    m->line_len = 0;
  }
  if (value != '\n' && value != '\r') m->line[m->line_len++] = (char)value;
}

static void uart_quiet(avr_t* avr, char name) {
  uint32_t flags = 0; /* no polling usleep, no stdio echo */
  avr_ioctl(avr, AVR_IOCTL_UART_SET_FLAGS(name), &flags);
}

/* the end of static data: __bss_end from the ELF's symbols, else from the section sizes */
static uint16_t data_end(const elf_firmware_t* f, uint16_t ram_start) {
#if ELF_SYMBOLS
  uint32_t i;
  for (i = 0; i < f->symbolcount; ++i)
    if (!strcmp(f->symbol[i]->symbol, "__bss_end")) return (uint16_t)(f->symbol[i]->addr & 0xFFFF);
#endif
  return (uint16_t)(ram_start + f->datasize + f->bsssize);
}

/* 0 if path is an AVR ELF file, else -1 with err saying what it is not */
static int check_elf(const char* path, char* err, size_t errlen) {
  unsigned char h[20];
  FILE* f = fopen(path, "rb");
  size_t n = f ? fread(h, 1, sizeof h, f) : 0;
  int machine = n == sizeof h ? h[18] | h[19] << 8 : -1;
  if (f) fclose(f);
  if (!f)
    snprintf(err, errlen, "cannot open firmware %s", path);
  else if (machine < 0 || memcmp(h, "\177ELF", 4))
    snprintf(err, errlen, "firmware %s is not an ELF file", path);
  else if (machine != 83) /* EM_AVR */
    snprintf(err, errlen, "firmware %s is not built for an AVR (ELF machine %d)", path, machine);
  else
    return 0;
  return -1;
}

int mcu_open(Mcu* m, const char* elf, const char* mmcu, uint32_t hz, McuOutput output, McuConsole console, void* ctx,
             char* err, size_t errlen) {
  static elf_firmware_t f; /* large; one per process */
  avr_t* avr;
  memset(m, 0, sizeof *m);
  memset(&f, 0, sizeof f);
  avr_global_logger_set(logger);
  if (check_elf(elf, err, errlen) != 0) return -1;
  if (elf_read_firmware(elf, &f) != 0 || f.flashsize == 0) {
    snprintf(err, errlen, "cannot read firmware %s (not an AVR ELF file?)", elf);
    return -1;
  }
  avr = avr_make_mcu_by_name(mmcu);
  if (!avr) {
    snprintf(err, errlen, "simavr has no core for MCU '%s'", mmcu);
    return -1;
  }
  avr_init(avr);
  avr->log = LOG_WARNING;
  snprintf(f.mmcu, sizeof f.mmcu, "%s", mmcu);
  f.frequency = hz;
  avr_load_firmware(avr, &f);
  avr->frequency = hz;
  avr->sleep = no_sleep;
  avr->custom.data = m;
  m->avr = avr, m->hz = hz, m->ramend = avr->ramend;
  m->ram_start = (uint16_t)(avr->ioend + 1);
  m->data_end = data_end(&f, m->ram_start);
  m->sp_min = avr->ramend;
  m->output = output, m->console = console, m->ctx = ctx;
  m->fifo_empty = 1;
  uart_quiet(avr, '0');
  uart_quiet(avr, '1');
  m->link_in = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);
  avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT), on_link_out, m);
  avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XON), on_xon, m);
  avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XOFF), on_xoff, m);
  avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('1'), UART_IRQ_OUTPUT), on_console_out, m);
  return 0;
}

int mcu_feed(Mcu* m, const uint8_t* data, size_t n) {
  if (m->in_len + n > sizeof m->in) return -1;
  memcpy(m->in + m->in_len, data, n);
  m->in_len += n;
  feed_pending(m);
  return 0;
}

/* ---- running ------------------------------------------------------------------------------- */

#define GOING_ON (-1)

/* one instruction (or one sleep until the next timer); GOING_ON, or why the firmware stopped */
static int step(Mcu* m) {
  avr_t* avr = m->avr;
  uint16_t sp;
  if (m->profile && avr->state == cpu_Running) ++m->profile[(avr->pc >> 1) & 0xFFFF];
  avr_run(avr);
  if (avr->state == cpu_Done) return MCU_HALTED;
  if (avr->state == cpu_Crashed) return MCU_CRASHED;
  sp = (uint16_t)(avr->data[R_SPL] | avr->data[R_SPH] << 8);
  if (sp < m->sp_min) {
    m->sp_min = sp;
    if (sp < m->data_end) return MCU_STACK;
  }
  return GOING_ON;
}

/* asleep with nothing left to read, and no timer due before limit */
static int idle(const Mcu* m, uint64_t limit) {
  const avr_t* avr = m->avr;
  if (avr->state != cpu_Sleeping || m->in_len || !m->fifo_empty) return 0;
  return !avr->cycle_timers.timer || avr->cycle_timers.timer->when >= limit;
}

McuStatus mcu_run(Mcu* m, uint64_t limit) {
  m->stop = 0;
  while (m->avr->cycle < limit) {
    int s = step(m);
    if (s != GOING_ON) return (McuStatus)s;
    if (m->stop) return MCU_STOPPED;
    if (idle(m, limit)) return MCU_IDLE;
  }
  return MCU_LIMIT;
}

McuStatus mcu_advance(Mcu* m, uint64_t target) {
  while (m->avr->cycle < target) {
    int s;
    if (idle(m, target)) {
      m->asleep += target - m->avr->cycle; /* nothing can happen before target: skip the sleep */
      m->avr->cycle = target;
      break;
    }
    s = step(m);
    if (s != GOING_ON) return (McuStatus)s;
  }
  return MCU_LIMIT;
}

uint64_t mcu_cycle(const Mcu* m) { return m->avr->cycle; }
uint32_t mcu_pc(const Mcu* m) { return m->avr->pc; }
uint8_t mcu_exit_code(const Mcu* m) { return m->avr->data[24]; }
