/* SPDX-License-Identifier: MIT */
/* Test controller that does not compile. */
int main(void) { return undeclared_symbol; }
