/* SPDX-License-Identifier: MIT */
/* ussr-fil: firmware in the loop. Runs a controller's AVR build (an ELF) on a simulated
 * ATmega128 (libsimavr) and, towards the simulator, is an ordinary controller process: it
 * connects with USSR_SOCKET/USSR_MODULE (the host socket transport) and relays protocol v1
 * between the socket and the MCU's link UART.
 *
 * Time: the MCU's clock is the simulated clock, c(T) = c0 + T * hz, with c0 the cycle of the
 * first TICK (booting and HELLO/WELCOME take no simulated time). A turn that starts at T may use
 * the MCU until the next physics step, T + step; what it sends in that slice is applied at T,
 * as a host controller's commands are. A turn that needs longer overruns: the bridge ends the
 * simulator's turn with SLEEP(now) and lets the MCU go on in the next step's slice, so each
 * command takes effect at the step in which the firmware sent it. Packets that arrive while the
 * MCU is busy wait for its next TICK. An idle MCU (asleep, waiting for the next TICK) skips
 * straight to the next TICK's time.
 *
 * Exit status: the firmware's own (board_halt), 2 for setup errors, 4 for firmware faults
 * (crash, stack overflow, a stalled turn). USSR_FIL_STATS=DIR writes DIR/module-<index>.json at
 * exit (as --stats does), USSR_FIL_TRACE=1 turns on --trace. */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "mcu.h"
#include "protocol.h"
#include "transport.h"

#define EXIT_FAULT 4
#define BOOT_SECONDS 2 /* MCU time allowed from reset to HELLO, and to stop after BYE/REFUSE */
#define STUCK_MS 1000  /* a turn busy this long gets a note */
#define PACKETS_MAX (255u * (USSR_MAX_FRAME + 2u)) /* the PACKET frames of one TICK, at most [bytes] */

typedef struct {
  const char* elf;
  const char* mmcu;
  uint32_t hz;
  uint64_t step_us;     /* the simulator's physics step [us] */
  const char* stats;    /* JSON statistics file, or NULL */
  const char* profile;  /* instruction counts per address, or NULL */
  int trace;            /* one line per turn on stderr */
  double standalone_ms; /* > 0: no simulator; run a local-transport build this long [MCU ms] */
} Options;

/* ---- state --------------------------------------------------------------------------------- */

static Options opt = {NULL, "atmega128", 16000000u, 5000u, NULL, NULL, 0, 0.0};
static Mcu mcu;
static uint16_t module = USSR_ANY_MODULE;

/* the frame the firmware is sending, and what the turn loop must know about it */
static uint8_t frame[USSR_MAX_FRAME + 2];
static uint16_t frame_len;
static int booting = 1; /* before HELLO: HELLO gets the module id and stops the run */
static int sleep_seen, bye_seen;
static uint8_t sleep_frame[8]; /* the firmware's SLEEP, held until the turn ends */

/* the turn */
static int started = 0, busy = 0;
static uint64_t c0, turn_start, turn_steps, turn_in, turn_out;
static uint32_t busy_since_ms;
static int stuck_noted = 0;
/* packets that arrived while the MCU was busy: whole PACKET frames, for its next TICK */
static uint8_t stash[PACKETS_MAX];
static size_t stash_len;
static unsigned stash_count;

/* what the run cost, for --stats */
static struct {
  uint64_t turns, busy_cycles, max_turn_cycles, overruns, max_turn_steps, dropped;
  uint32_t sim_ms;
  int exit_code;
} stats;

/* ---- exits --------------------------------------------------------------------------------- */

static void write_stats(void) {
  FILE* f;
  if (!opt.stats || !mcu.avr) return;
  f = fopen(opt.stats, "w");
  if (!f) {
    fprintf(stderr, "ussr-fil: cannot write the statistics to %s: %s\n", opt.stats, strerror(errno));
    return;
  }
  fprintf(f,
          "{\"module\": %u, \"mcu\": \"%s\", \"hz\": %u, \"step_us\": %llu, \"turns\": %llu, "
          "\"busy_cycles\": %llu, \"max_turn_cycles\": %llu, \"overruns\": %llu, \"max_turn_steps\": %llu, "
          "\"dropped_packets\": %llu, \"sim_ms\": %u, \"ram_static\": %u, \"stack_peak\": %u, "
          "\"ram_free_min\": %d, \"exit\": %d}\n",
          module, opt.mmcu, opt.hz, (unsigned long long)opt.step_us, (unsigned long long)stats.turns,
          (unsigned long long)stats.busy_cycles, (unsigned long long)stats.max_turn_cycles,
          (unsigned long long)stats.overruns, (unsigned long long)stats.max_turn_steps,
          (unsigned long long)stats.dropped, stats.sim_ms, (unsigned)(mcu.data_end - mcu.ram_start),
          (unsigned)(mcu.ramend - mcu.sp_min), (int)mcu.sp_min - (int)mcu.data_end, stats.exit_code);
  fclose(f);
}

static void write_profile(void) {
  FILE* f;
  uint32_t w;
  if (!opt.profile || !mcu.profile || !(f = fopen(opt.profile, "w"))) return;
  for (w = 0; w < 0x10000u; ++w)
    if (mcu.profile[w]) fprintf(f, "0x%05x %u\n", (unsigned)(w << 1), (unsigned)mcu.profile[w]);
  fclose(f);
}

/* at any exit, also when the simulator closes the socket */
static void write_reports(void) {
  write_stats();
  write_profile();
}

USSR_NORETURN static void leave(uint8_t code) {
  stats.exit_code = code;
  ussr_transport_exit(code, NULL);
}

USSR_NORETURN static void fault(const char* what) {
  fprintf(stderr, "ussr-fil: module %u: firmware %s: %s (pc 0x%05x, t = %u ms)\n", module, opt.elf, what,
          (unsigned)mcu_pc(&mcu), (unsigned)stats.sim_ms);
  leave(EXIT_FAULT);
}

/* a run ended by the firmware itself: halted (its exit code) or broken */
USSR_NORETURN static void ended(McuStatus s) {
  if (s == MCU_HALTED) leave(mcu_exit_code(&mcu));
  if (s == MCU_CRASHED) fault("crashed (invalid instruction or jump)");
  if (s == MCU_STACK) fault("overflowed its stack into .data/.bss");
  if (s == MCU_IDLE) fault("waits for input without having ended its turn with SLEEP");
  if (s == MCU_STOPPED) fault("ended a turn it had not been given");
  fault("was still busy after 2 s of MCU time");
}

/* after BYE or REFUSE: let the firmware finish (it should halt) */
USSR_NORETURN static void finish(void) {
  McuStatus s = mcu_run(&mcu, mcu_cycle(&mcu) + (uint64_t)BOOT_SECONDS * opt.hz);
  ussr_transport_flush();
  if (s == MCU_HALTED || s == MCU_CRASHED || s == MCU_STACK) ended(s);
  leave(USSR_EXIT_OK);
}

/* ---- the firmware's frames ----------------------------------------------------------------- */

static void on_console(void* ctx, const char* line) {
  (void)ctx;
  fprintf(stderr, "ussr: %s\n", line);
}

static void on_byte(void* ctx, uint8_t b) {
  uint16_t length = 0;
  (void)ctx;
  ++turn_out;
  frame[frame_len++] = b;
  if (frame_len < 2) return;
  if (ussr_frame_peek(frame, frame_len, &length) == USSR_E_FRAME) {
    /* pass it on: the simulator reports the bad frame and cuts the module off */
    ussr_transport_write(frame, frame_len);
    ussr_transport_flush();
    fault("sent a frame with a length outside 1..192");
  }
  if (frame_len < length + 2u) return;
  frame_len = 0;
  switch (frame[2]) {
    case USSR_OP_HELLO:
      mcu.stop = booting;
      if (booting && length == 6 && frame[7] == 0) {
        /* the firmware's HELLO gets our module id and the token the simulator gave us */
        uint8_t hello[8 + USSR_MAX_TOKEN];
        uint8_t n = ussr_transport_token(hello + 8, USSR_MAX_TOKEN);
        memcpy(hello, frame, 5);
        hello[0] = (uint8_t)(6 + n), hello[5] = (uint8_t)module, hello[6] = (uint8_t)(module >> 8), hello[7] = n;
        ussr_transport_write(hello, (uint16_t)(8 + n));
        return;
      }
      break;
    case USSR_OP_SLEEP:
      if (length == 6) {
        memcpy(sleep_frame, frame, sizeof sleep_frame);
        sleep_seen = 1, mcu.stop = 1;
        return;
      }
      break;
    case USSR_OP_BYE:
      bye_seen = 1, mcu.stop = 1;
      break;
    default:
      break;
  }
  ussr_transport_write(frame, (uint16_t)(length + 2u));
}

/* ---- the simulator's frames ---------------------------------------------------------------- */

static uint16_t read_frame(uint8_t* buf) {
  uint16_t length = 0;
  ussr_transport_read(buf, 2);
  if (ussr_frame_peek(buf, 2, &length) == USSR_E_FRAME) {
    fprintf(stderr, "ussr-fil: the simulator sent a frame of bad length\n");
    leave(USSR_EXIT_PROTOCOL);
  }
  ussr_transport_read(buf + 2, length);
  return (uint16_t)(length + 2u);
}

static uint32_t get_u32(const uint8_t* p) {
  return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static void put_u32(uint8_t* p, uint32_t v) {
  p[0] = (uint8_t)v, p[1] = (uint8_t)(v >> 8), p[2] = (uint8_t)(v >> 16), p[3] = (uint8_t)(v >> 24);
}

/* the bytes of the first count frames in data */
static size_t frames_len(const uint8_t* data, unsigned count) {
  size_t n = 0;
  while (count--) n += 2u + (size_t)(data[n] | data[n + 1] << 8);
  return n;
}

static void feed(const uint8_t* data, size_t n) {
  turn_in += n;
  if (mcu_feed(&mcu, data, n) != 0) fault("fell too far behind reading its link (input queue full)");
}

/* ---- turns --------------------------------------------------------------------------------- */

static uint64_t cycle_at(uint32_t ms) { return c0 + (uint64_t)ms * opt.hz / 1000u; }

/* one TICK (frame, then its packets) at time t */
static void turn(uint8_t* tick, uint16_t tick_len, const uint8_t* packets, size_t packets_len) {
  uint32_t t = get_u32(tick + 3);
  unsigned count = tick[7];
  McuStatus s;
  stats.sim_ms = t;
  if (!started) started = 1, c0 = mcu_cycle(&mcu) - (uint64_t)t * opt.hz / 1000u;
  if (!busy) {
    /* a new turn: the MCU idled until now, then reads this TICK and what waited for it */
    s = mcu_advance(&mcu, cycle_at(t));
    if (s != MCU_LIMIT) ended(s);
    if (stash_count + count > 255) stats.dropped += stash_count + count - 255, count = 255 - stash_count;
    tick[7] = (uint8_t)(stash_count + count);
    turn_in = turn_out = 0;
    feed(tick, tick_len);
    feed(stash, stash_len);
    feed(packets, frames_len(packets, count));
    stash_len = stash_count = 0;
    busy = 1, turn_start = mcu_cycle(&mcu), turn_steps = 0, busy_since_ms = t, stuck_noted = 0;
  } else {
    /* still busy with an earlier turn: this TICK was the bridge's; keep its packets */
    if (stash_count + count > 255) fault("left more than 255 packets unread");
    memcpy(stash + stash_len, packets, packets_len);
    stash_len += packets_len, stash_count += count;
    if (!stuck_noted && t - busy_since_ms >= STUCK_MS) {
      fprintf(stderr, "ussr-fil: module %u: firmware has not ended its turn of t = %u ms for %u ms\n", module,
              (unsigned)busy_since_ms, (unsigned)(t - busy_since_ms));
      stuck_noted = 1;
    }
  }
  /* the slice of MCU time up to the next physics step */
  sleep_seen = 0;
  s = mcu_run(&mcu, cycle_at(t) + opt.step_us * opt.hz / 1000000u);
  ++turn_steps;
  if (s == MCU_STOPPED && bye_seen) finish();
  if (s == MCU_STOPPED && sleep_seen) {
    uint64_t cycles = mcu_cycle(&mcu) - turn_start;
    busy = 0, ++stats.turns, stats.busy_cycles += cycles;
    if (cycles > stats.max_turn_cycles) stats.max_turn_cycles = cycles;
    if (turn_steps > stats.max_turn_steps) stats.max_turn_steps = turn_steps;
    if (turn_steps > 1) ++stats.overruns;
    if (opt.trace)
      fprintf(stderr,
              "ussr-fil: module %u: turn of t = %u ms: %llu cycles (%.3f ms, %llu step%s), "
              "link %llu bytes in, %llu out\n",
              module, (unsigned)busy_since_ms, (unsigned long long)cycles, (double)cycles * 1000.0 / opt.hz,
              (unsigned long long)turn_steps, turn_steps > 1 ? "s" : "", (unsigned long long)turn_in,
              (unsigned long long)turn_out);
    /* packets came while it was busy and it wants to be woken by packets: wake at the next step */
    if (stash_count && (sleep_frame[7] & USSR_SLEEP_WAKE_ON_PACKET)) put_u32(sleep_frame + 3, t);
    ussr_transport_write(sleep_frame, sizeof sleep_frame);
  } else if (s == MCU_LIMIT) {
    /* overrun: end the simulator's turn, the MCU goes on in the next step */
    uint8_t sleep[8] = {6, 0, USSR_OP_SLEEP, 0, 0, 0, 0, 0};
    put_u32(sleep + 3, t);
    ussr_transport_write(sleep, sizeof sleep);
  } else {
    ussr_transport_flush();
    ended(s);
  }
  ussr_transport_flush();
}

/* ---- standalone ---------------------------------------------------------------------------- */

/* a firmware built with the local transport runs on its own: just its console, for a while */
static void ignore_byte(void* ctx, uint8_t b) { (void)ctx, (void)b; }

USSR_NORETURN static void standalone(void) {
  char err[256];
  McuStatus s;
  if (mcu_open(&mcu, opt.elf, opt.mmcu, opt.hz, ignore_byte, on_console, NULL, err, sizeof err) != 0)
    fprintf(stderr, "ussr-fil: %s\n", err), exit(USSR_EXIT_SETUP);
  s = mcu_run(&mcu, (uint64_t)(opt.standalone_ms * (double)opt.hz / 1000.0));
  stats.sim_ms = (uint32_t)(mcu_cycle(&mcu) * 1000u / opt.hz);
  fprintf(stderr, "ussr-fil: standalone: %u ms of MCU time, awake %.2f%% of it\n", (unsigned)stats.sim_ms,
          100.0 - 100.0 * (double)mcu.asleep / (double)(mcu_cycle(&mcu) ? mcu_cycle(&mcu) : 1));
  if (s == MCU_LIMIT || s == MCU_IDLE) exit(0);
  if (s == MCU_HALTED) exit(mcu_exit_code(&mcu));
  ended(s);
}

/* ---- main ---------------------------------------------------------------------------------- */

static void usage(FILE* out) {
  fputs(
      "usage: ussr-fil [--mcu NAME] [--clock HZ] [--step-ms MS] [--stats FILE] [--profile FILE] [--trace]\n"
      "                FIRMWARE.elf\n"
      "       ussr-fil [--mcu NAME] [--clock HZ] --standalone MS FIRMWARE.elf\n"
      "Run a controller's AVR firmware on a simulated MCU (simavr) as the controller of module\n"
      "USSR_MODULE of the simulator at USSR_SOCKET, in lockstep with the simulated time.\n"
      "  --mcu NAME        simavr core (default atmega128)\n"
      "  --clock HZ        MCU clock (default 16000000)\n"
      "  --step-ms MS      the simulator's physics step: a turn's MCU time budget (default 5)\n"
      "  --stats FILE      write the run's MCU statistics there as JSON at exit\n"
      "  --profile FILE    write instructions executed per flash address there at exit\n"
      "  --trace           one line per turn on stderr: MCU cycles, steps, link bytes\n"
      "  --standalone MS   no simulator: run a local-transport build for MS of MCU time,\n"
      "                    its console on stderr\n",
      out);
}

USSR_NORETURN static void bad_option(const char* option, const char* value) {
  fprintf(stderr, "ussr-fil: bad %s '%s'\n", option, value);
  exit(USSR_EXIT_SETUP);
}

/* a number option's value: all of it a number within [lo, hi] */
static double number(const char* option, const char* value, double lo, double hi) {
  char* end = NULL;
  double v = strtod(value, &end);
  if (end == value || *end || !(v >= lo && v <= hi)) bad_option(option, value);
  return v;
}

static void parse(int argc, char** argv) {
  int i;
  for (i = 1; i < argc; ++i) {
    const char* a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : NULL;
    if (!strcmp(a, "-h") || !strcmp(a, "--help")) usage(stdout), exit(0);
    if (!strcmp(a, "--trace")) {
      opt.trace = 1;
      continue;
    }
    if (a[0] != '-') {
      if (opt.elf) fprintf(stderr, "ussr-fil: one firmware file only\n"), exit(USSR_EXIT_SETUP);
      opt.elf = a;
      continue;
    }
    if (!v) fprintf(stderr, "ussr-fil: %s needs a value\n", a), exit(USSR_EXIT_SETUP);
    if (!strcmp(a, "--mcu"))
      opt.mmcu = v;
    else if (!strcmp(a, "--clock"))
      opt.hz = (uint32_t)number(a, v, 1e3, 1e8);
    else if (!strcmp(a, "--step-ms"))
      opt.step_us = (uint64_t)(number(a, v, 0.001, 1e4) * 1000.0 + 0.5);
    else if (!strcmp(a, "--standalone"))
      opt.standalone_ms = number(a, v, 0.001, 1e9);
    else if (!strcmp(a, "--stats"))
      opt.stats = v;
    else if (!strcmp(a, "--profile"))
      opt.profile = v;
    else
      fprintf(stderr, "ussr-fil: unknown option %s\n", a), usage(stderr), exit(USSR_EXIT_SETUP);
    ++i;
  }
  if (!opt.elf) usage(stderr), exit(USSR_EXIT_SETUP);
}

int main(int argc, char** argv) {
  static uint8_t buf[USSR_MAX_FRAME + 2], packets[PACKETS_MAX];
  char err[256];
  uint16_t n;
  McuStatus s;
  parse(argc, argv);
  if (opt.standalone_ms > 0.0) standalone();
  if (mcu_open(&mcu, opt.elf, opt.mmcu, opt.hz, on_byte, on_console, NULL, err, sizeof err) != 0)
    fprintf(stderr, "ussr-fil: %s\n", err), exit(USSR_EXIT_SETUP);
  atexit(write_reports);
  if (opt.profile && !(mcu.profile = calloc(0x10000u, sizeof *mcu.profile)))
    fprintf(stderr, "ussr-fil: out of memory\n"), exit(USSR_EXIT_SETUP);
  module = ussr_transport_open();
  /* the environment's defaults, for bridges the simulator starts */
  if (!opt.stats && getenv("USSR_FIL_STATS") && *getenv("USSR_FIL_STATS")) {
    static char path[4096];
    snprintf(path, sizeof path, "%s/module-%u.json", getenv("USSR_FIL_STATS"), (unsigned)module);
    opt.stats = path;
    mkdir(getenv("USSR_FIL_STATS"), 0777); /* the directory may not exist yet; a failure shows at the write */
  }
  if (getenv("USSR_FIL_TRACE") && *getenv("USSR_FIL_TRACE")) opt.trace = 1;
  /* boot until HELLO, which gets our module id; then WELCOME (or REFUSE) */
  s = mcu_run(&mcu, (uint64_t)BOOT_SECONDS * opt.hz);
  if (s != MCU_STOPPED) {
    if (s == MCU_LIMIT) fault("sent no HELLO within 2 s of booting");
    ended(s);
  }
  booting = 0;
  ussr_transport_flush();
  n = read_frame(buf);
  feed(buf, n);
  if (buf[2] != USSR_OP_WELCOME) finish();
  /* the firmware takes in WELCOME, then waits for the first TICK */
  s = mcu_run(&mcu, mcu_cycle(&mcu) + (uint64_t)BOOT_SECONDS * opt.hz);
  ussr_transport_flush();
  if (s == MCU_STOPPED && bye_seen) finish();
  if (s != MCU_IDLE) ended(s);
  /* then turns until BYE */
  for (;;) {
    size_t len = 0;
    unsigned k;
    n = read_frame(buf);
    if (buf[2] == USSR_OP_BYE) {
      feed(buf, n);
      finish();
    }
    if (buf[2] != USSR_OP_TICK || n < 9) {
      fprintf(stderr, "ussr-fil: unexpected opcode 0x%02x from the simulator\n", buf[2]);
      leave(USSR_EXIT_PROTOCOL);
    }
    for (k = 0; k < buf[7]; ++k) len += read_frame(packets + len);
    turn(buf, n, packets, len);
  }
}
