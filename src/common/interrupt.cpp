#include "common/interrupt.h"

#include <atomic>
#include <cassert>
#include <csignal>
#include <ctime>
#include <utility>

namespace burrow {
namespace {

// the signal that arrived (0: none); a lock-free atomic is safe to write from a handler and to
// read from any thread (the sweep polls it from its OpenMP workers)
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);
std::atomic<bool> g_active{false};
// when the first signal arrived (steady clock, ns)
std::atomic<long long> g_first_ns{0};
static_assert(std::atomic<long long>::is_always_lock_free);

// A repeat within this time is the same request: `timeout -s INT` and `kill -- -PGID` send the
// signal both to the process and to its process group, so one request can arrive twice.
constexpr long long kSameRequestNs = 1'000'000'000;

long long NowNs() {  // clock_gettime is async-signal-safe
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<long long>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

struct sigaction g_old_int, g_old_term;

extern "C" void OnSignal(int sig) {
  int none = 0;
  if (g_signal.compare_exchange_strong(none, sig)) {
    g_first_ns = NowNs();
    return;
  }
  if (NowNs() - g_first_ns.load() < kSameRequestNs) return;  // the same request, delivered twice
  // a second request: the default action, now
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

}  // namespace

InterruptScope::InterruptScope() {
  [[maybe_unused]] bool was = g_active.exchange(true);
  assert(!was && "one InterruptScope at a time");
  g_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = OnSignal;
  sigemptyset(&sa.sa_mask);  // the handler runs with both signals held back
  sigaddset(&sa.sa_mask, SIGINT);
  sigaddset(&sa.sa_mask, SIGTERM);
  sa.sa_flags = SA_RESTART;  // interrupted reads and writes carry on; the flag is polled
  // a signal the parent set to be ignored stays ignored (a background job of a script does not
  // take the terminal's Ctrl-C)
  for (auto [sig, old] : {std::pair{SIGINT, &g_old_int}, std::pair{SIGTERM, &g_old_term}}) {
    sigaction(sig, nullptr, old);
    if (old->sa_handler != SIG_IGN) sigaction(sig, &sa, nullptr);
  }
}

bool InterruptScope::Active() { return g_active.load(); }

InterruptScope::~InterruptScope() {
  sigaction(SIGINT, &g_old_int, nullptr);
  sigaction(SIGTERM, &g_old_term, nullptr);
  g_active = false;
}

bool InterruptScope::requested() const { return g_signal.load(std::memory_order_relaxed) != 0; }
int InterruptScope::signal_number() const { return g_signal.load(std::memory_order_relaxed); }
std::function<bool()> InterruptScope::stop() const {
  return [] { return g_signal.load(std::memory_order_relaxed) != 0; };
}

}  // namespace burrow
