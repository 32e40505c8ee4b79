#include "detail/ode_runtime.hpp"

#include <cstdarg>
#include <cstdio>
#include <string>
#include <mutex>

namespace adam::detail {
namespace {

thread_local std::uint32_t* t_rng_state = nullptr;  // generator of the stepping Simulation
thread_local std::uint32_t t_default_state = 0;     // used outside a Simulation's step
thread_local std::int64_t t_rng_calls = 0;
thread_local std::int64_t t_ode_messages = 0;

std::mutex g_global_seed_mutex;  // only for the fallback when interposition is not live

void count_message(int, const char*, va_list) { ++t_ode_messages; }

// ODE aborts the process after an internal assertion ("ODE INTERNAL ERROR 1: assertion
// \"*iret != i0\" failed in cullPoints()", seen once in a 100-generation evolution) unless
// its debug handler does not return. Throwing turns it into an invalid run of that one robot
// (Simulation::step catches it); libode is C++ and unwinds.
[[noreturn]] void throw_internal_error(int num, const char* msg, va_list ap) {
  char text[512];
  std::vsnprintf(text, sizeof text, msg, ap);
  throw OdeInternalError("ODE internal error " + std::to_string(num) + ": " + text);
}

struct ThreadData {
  ThreadData() { dAllocateODEDataForThread(dAllocateMaskAll); }
};

/// Installs a generator for the duration of one step on this thread.
class RngScope {
 public:
  explicit RngScope(std::uint32_t* state) : m_previous(t_rng_state) { t_rng_state = state; }
  ~RngScope() { t_rng_state = m_previous; }
  RngScope(const RngScope&) = delete;
  RngScope& operator=(const RngScope&) = delete;

 private:
  std::uint32_t* m_previous;
};

bool probe_interposition() {
  // Two boxes on a hinge: QuickStep draws from dRandInt at every 8th SOR iteration.
  dWorldID w = dWorldCreate();
  dThreadingImplementationID threading = dThreadingAllocateSelfThreadedImplementation();
  dWorldSetStepThreadingImplementation(w, dThreadingImplementationGetFunctions(threading), threading);
  dBodyID a = dBodyCreate(w), b = dBodyCreate(w);
  dBodySetPosition(b, 1, 0, 0);
  dJointID j = dJointCreateHinge(w, nullptr);
  dJointAttach(j, a, b);
  dJointSetHingeAnchor(j, 0.5, 0, 0);
  dJointSetHingeAxis(j, 0, 1, 0);
  dJointID k = dJointCreateHinge(w, nullptr);
  dJointAttach(k, a, nullptr);
  dJointSetHingeAnchor(k, 0, 0, 0);
  dJointSetHingeAxis(k, 0, 1, 0);
  const std::int64_t before = t_rng_calls;
  std::uint32_t state = 0;
  {
    RngScope scope(&state);
    dWorldQuickStep(w, 0.01);
  }
  dWorldDestroy(w);
  dThreadingFreeImplementation(threading);
  return t_rng_calls > before;
}

}  // namespace

void ensure_ode_thread() {
  static std::once_flag once;
  std::call_once(once, [] {
    dInitODE2(0);
    dSetMessageHandler(&count_message);
    dSetDebugHandler(&throw_internal_error);
  });
  thread_local ThreadData data;
  (void)data;
}

std::int64_t ode_messages_on_thread() { return t_ode_messages; }
std::int64_t rng_calls_on_thread() { return t_rng_calls; }

bool rng_is_per_thread() {
  ensure_ode_thread();
  static const bool live = probe_interposition();
  return live;
}

bool quick_step(dWorldID world, double dt_s, std::uint32_t* rng_state) {
  if (rng_is_per_thread()) {
    RngScope scope(rng_state);
    return dWorldQuickStep(world, dt_s) != 0;
  }
  std::lock_guard<std::mutex> lock(g_global_seed_mutex);
  dRandSetSeed(*rng_state);
  const bool ok = dWorldQuickStep(world, dt_s) != 0;
  *rng_state = static_cast<std::uint32_t>(dRandGetSeed());
  return ok;
}

}  // namespace adam::detail

/// Replaces libode's dRandInt (see detail/ode_runtime.hpp): ODE's formula, per-thread state.
extern "C" int dRandInt(int n) {
  using namespace adam::detail;
  std::uint32_t& seed = t_rng_state ? *t_rng_state : t_default_state;
  seed = 1664525u * seed + 1013904223u;
  ++t_rng_calls;
  return static_cast<int>((static_cast<std::uint64_t>(seed) * static_cast<std::uint32_t>(n)) >> 32);
}
