#include "agdds/dds/shutdown.hpp"

#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace agdds::dds {
namespace {
std::mutex g_mutex;
std::condition_variable g_cv;
std::atomic<bool> g_requested{false};
std::atomic<int> g_signal{0};
std::once_flag g_installed;
}  // namespace

void request_shutdown() {
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    g_requested = true;
  }
  g_cv.notify_all();
}

void install_shutdown_signals() {
  std::call_once(g_installed, [] {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set, nullptr);
    std::thread([set] {
      for (;;) {
        int sig = 0;
        if (sigwait(&set, &sig) == 0) {
          g_signal = sig;
          request_shutdown();
        }
      }
    }).detach();
  });
}

bool shutdown_requested() { return g_requested; }

int shutdown_signal() { return g_signal; }

bool wait_for_shutdown(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(g_mutex);
  if (timeout == std::chrono::milliseconds::max()) {
    g_cv.wait(lock, [] { return g_requested.load(); });
  } else {
    g_cv.wait_for(lock, timeout, [] { return g_requested.load(); });
  }
  return g_requested;
}

}  // namespace agdds::dds
