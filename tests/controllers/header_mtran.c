/* SPDX-License-Identifier: MIT */
/* compiles ussr/mtran.h alone as strict C99: no C++-isms, no hidden includes */
#include "ussr/mtran.h"
int ussr_header_mtran_ok(void) { return MTRAN_CONNECTORS + MTRAN_JOINTS; }
