/* SPDX-License-Identifier: MIT */
/* hang (a fault-handling test, built for the tests only): after after_ms [ms] (default 0), spins
 * forever in the middle of its turn, never sending SLEEP. */
#include "ussr/ussr.h"

int main(void) {
  volatile uint32_t spins = 0;
  if (ussr_init() != USSR_OK) return 2;
  ussr_delay((uint32_t)ussr_arg_int("after_ms", 0));
  for (;;) ++spins;
}
