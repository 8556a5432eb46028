/* SPDX-License-Identifier: MIT */
/* crash (a fault-handling test, built for the tests only): after after_ms [ms] (default 0), dies
 * of SIGSEGV. */
#include <signal.h>
#include <stdlib.h>

#include "ussr/ussr.h"

int main(void) {
  if (ussr_init() != USSR_OK) return 2;
  ussr_delay((uint32_t)ussr_arg_int("after_ms", 0));
  signal(SIGSEGV, SIG_DFL); /* die of it even where a runtime catches it (AddressSanitizer does) */
  raise(SIGSEGV);
  abort(); /* not reached unless SIGSEGV is ignored */
}
