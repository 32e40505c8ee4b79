// ODE's process-wide and per-thread set-up, and a per-simulation random generator for
// QuickStep.
//
// ODE 0.16's QuickStep reorders its constraints with dRandInt(), which reads and writes one
// process-wide seed: two worlds stepped in two threads would race on it, and even in one
// thread the stream a world sees depends on what else stepped before. Adam defines
// dRandInt itself (ode_runtime.cpp). libode calls dRandInt through its PLT, so the dynamic
// linker binds that call to the executable's (or an earlier library's) definition, the same
// interposition that replaces malloc. Our dRandInt draws from the generator of the
// Simulation that is stepping on the calling thread (a thread_local pointer set by
// RngScope), with ODE's own linear congruential formula. A world therefore sees the same
// stream whatever runs beside it, without a lock.
//
// Whether the interposition is live is not assumed: rng_is_per_thread() checks it once by
// stepping a tiny world and counting calls. If it is not live (a libode linked with
// -Bsymbolic, a dlopen'ed plug-in), quick_step() falls back to ODE's global seed, restored
// before and saved after each step under a process-wide mutex: still bit-identical, but
// stepping is serialised across threads.
#pragma once

#include <stdexcept>
#include <string>

#include <ode/ode.h>

#include <cstdint>

namespace adam::detail {

/// An internal assertion of ODE, thrown by the debug handler ensure_ode_thread() installs.
struct OdeInternalError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// dInitODE2 once per process, dAllocateODEDataForThread once per calling thread, and Adam's
/// silent ODE message handler (counts messages per thread). Call before any ODE use.
void ensure_ode_thread();

/// ODE messages (warnings such as LCP trouble) raised on this thread since it started.
std::int64_t ode_messages_on_thread();

/// Calls of dRandInt served on this thread (test of the interposition).
std::int64_t rng_calls_on_thread();

/// True when libode's calls of dRandInt reach Adam's per-thread generator (checked once).
bool rng_is_per_thread();

/// One QuickStep of `world` drawing its reordering from `*rng_state` (updated). False when ODE
/// could not allocate its step memory.
bool quick_step(dWorldID world, double dt_s, std::uint32_t* rng_state);

}  // namespace adam::detail
