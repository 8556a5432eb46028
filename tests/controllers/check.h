/* SPDX-License-Identifier: MIT */
/* The one check macro of the C tests: a failed condition is printed with its file and line and
 * counted, and the test goes on (each test's main returns the count). */
#ifndef USSR_TEST_CHECK_H
#define USSR_TEST_CHECK_H

#include <stdio.h>

#define CHECK_INTO(counter, what, cond)                                           \
  do {                                                                            \
    if (!(cond)) {                                                                \
      fprintf(stderr, "%s:%d: %s failed: %s\n", __FILE__, __LINE__, what, #cond); \
      ++(counter);                                                                \
    }                                                                             \
  } while (0)

#endif
