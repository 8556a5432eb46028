/* SPDX-License-Identifier: MIT */
/* compiles ussr/learning.h alone as strict C99 */
#include "ussr/learning.h"
int ussr_header_learning_ok(void) { return USSR_LEARN_MAX_ACTIONS; }
