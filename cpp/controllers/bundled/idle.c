/* SPDX-License-Identifier: MIT */
/* idle: connects, then sleeps in long delays until the run ends; the module does nothing. */
#include "ussr/ussr.h"

int main(void) {
  if (ussr_init() != USSR_OK) return 2;
  for (;;) ussr_delay(60000);
}
