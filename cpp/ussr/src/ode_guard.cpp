// SPDX-License-Identifier: MIT
#include "ode_guard.h"

#include <ode/ode.h>

#include <atomic>
#include <cstdarg>
#include <cstdio>
#include <mutex>

#include "ussr/error.h"

namespace ussr {

namespace {
std::mutex g_mutex;
int g_refs = 0;
std::atomic<bool> g_stepping{false};
thread_local std::int64_t* t_messages = nullptr;

std::string format(const char* kind, int num, const char* msg, va_list ap) {
  char buf[1024];
  std::vsnprintf(buf, sizeof buf, msg, ap);
  return cat("ODE ", kind, " ", num, ": ", buf);
}

// ODE calls these instead of exit()/abort(); throwing unwinds through ODE's C++ code
[[noreturn]] void on_error(int num, const char* msg, va_list ap) { throw PhysicsError(format("error", num, msg, ap)); }
[[noreturn]] void on_debug(int num, const char* msg, va_list ap) {
  throw PhysicsError(format("internal check failed", num, msg, ap));
}
void on_message(int, const char*, va_list) {
  if (t_messages) ++*t_messages;
}
}  // namespace

OdeLibrary::OdeLibrary() {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (g_refs++ == 0) {
    dInitODE2(0);
    dSetErrorHandler(on_error);
    dSetDebugHandler(on_debug);
    dSetMessageHandler(on_message);
  }
  dAllocateODEDataForThread(dAllocateMaskAll);
}

OdeLibrary::~OdeLibrary() {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (--g_refs == 0) dCloseODE();
}

SteppingScope::SteppingScope(std::int64_t* messages) {
  bool expected = false;
  if (!g_stepping.compare_exchange_strong(expected, true))
    throw PhysicsError("another World is stepping in this process; ODE's global state allows one at a time");
  dAllocateODEDataForThread(dAllocateMaskAll);
  t_messages = messages;
}

SteppingScope::~SteppingScope() {
  t_messages = nullptr;
  g_stepping.store(false);
}

}  // namespace ussr

#include "ussr/diagnostics.h"

namespace ussr {

void ode_error_self_test() {
  OdeLibrary ode;
  dBodySetMass(nullptr, nullptr);  // ODE raises "Bad argument(s)"; our handler throws
}

}  // namespace ussr
