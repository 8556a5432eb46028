/* SPDX-License-Identifier: MIT */
/* compiles ussr/ussr.h alone as strict C99: no C++-isms, no hidden includes */
#include "ussr/ussr.h"
int ussr_header_ussr_ok(void) { return USSR_E_ARG + (int)sizeof(UssrText); }
