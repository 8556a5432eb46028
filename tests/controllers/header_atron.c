/* SPDX-License-Identifier: MIT */
/* compiles ussr/atron.h alone as strict C99: no C++-isms, no hidden includes */
#include "ussr/atron.h"
int ussr_header_atron_ok(void) { return ATRON_CONNECTORS; }
