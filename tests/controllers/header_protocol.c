/* SPDX-License-Identifier: MIT */
/* compiles protocol.h alone as strict C99: no C++-isms, no hidden includes */
#include "protocol.h"
int ussr_header_protocol_ok(void) { return USSR_PROTOCOL_VERSION; }
