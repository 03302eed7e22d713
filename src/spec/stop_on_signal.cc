#include "spec/stop_on_signal.h"

#include <csignal>
#include <mutex>

namespace curious::spec {

namespace {

constexpr int kSignals[] = {SIGINT, SIGTERM};

std::atomic<bool> g_stop{false};
std::mutex g_users_mutex;
int g_users = 0;  // under g_users_mutex
// Written only while no handler of ours is installed, read by the handler.
struct sigaction g_previous[std::size(kSignals)]{};

void on_signal(int signal, siginfo_t* info, void* context) {
  g_stop = true;
  for (std::size_t i = 0; i < std::size(kSignals); ++i) {
    if (kSignals[i] != signal) continue;
    const struct sigaction& previous = g_previous[i];
    if (previous.sa_flags & SA_SIGINFO) {
      if (previous.sa_sigaction != nullptr) previous.sa_sigaction(signal, info, context);
    } else if (previous.sa_handler != SIG_DFL && previous.sa_handler != SIG_IGN) {
      previous.sa_handler(signal);
    }
  }
}

}  // namespace

StopOnSignal::StopOnSignal() {
  std::lock_guard<std::mutex> lock(g_users_mutex);
  if (g_users++ > 0) return;
  g_stop = false;
  struct sigaction action {};
  action.sa_sigaction = on_signal;
  // SA_RESTART: the run database's writes under way go on rather than fail with EINTR.
  action.sa_flags = SA_SIGINFO | SA_RESTART;
  sigemptyset(&action.sa_mask);
  for (std::size_t i = 0; i < std::size(kSignals); ++i) {
    sigaction(kSignals[i], &action, &g_previous[i]);
  }
}

StopOnSignal::~StopOnSignal() {
  std::lock_guard<std::mutex> lock(g_users_mutex);
  if (--g_users > 0) return;
  for (std::size_t i = 0; i < std::size(kSignals); ++i) {
    sigaction(kSignals[i], &g_previous[i], nullptr);
  }
}

const std::atomic<bool>& StopOnSignal::stop_requested() { return g_stop; }

void StopOnSignal::request_stop() { g_stop = true; }

}  // namespace curious::spec
