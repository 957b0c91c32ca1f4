// MetricsServer: one httplib::Server with a one-thread task queue; requests are one short
// GET, so larger bodies, slow senders and other paths are cut off or answered 404.
#include "learner/metrics_server.h"

#include <httplib.h>

#include <chrono>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "learner/prometheus_text.h"

namespace dronerl {

struct MetricsServer::Impl {
  httplib::Server server;
  std::thread thread;
  std::mutex mutex;
  wire::StatusReport snapshot;
  std::string url;
  int port = 0;
};

MetricsServer::MetricsServer(const std::string& host, int port) : impl_(std::make_unique<Impl>()) {
  httplib::Server& s = impl_->server;
  s.new_task_queue = [] { return new httplib::ThreadPool(1); };
  s.set_payload_max_length(4096);
  s.set_read_timeout(2, 0);
  s.set_write_timeout(2, 0);
  s.set_keep_alive_max_count(100);
  // httplib's default also sets SO_REUSEPORT, which would let a second learner share the port
  // silently; SO_REUSEADDR alone still allows a quick restart.
  s.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  s.Get("/metrics", [this](const httplib::Request&, httplib::Response& response) {
    wire::StatusReport report;
    {
      std::lock_guard<std::mutex> lock(impl_->mutex);
      report = impl_->snapshot;
    }
    response.set_content(PrometheusText(report, ReadProcessFigures()),
                         "text/plain; version=0.0.4; charset=utf-8");
  });
  impl_->port = port == 0 ? s.bind_to_any_port(host) : (s.bind_to_port(host, port) ? port : -1);
  if (impl_->port <= 0)
    throw std::runtime_error("metrics: cannot bind http://" + host + ":" + std::to_string(port));
  impl_->url = "http://" + host + ":" + std::to_string(impl_->port) + "/metrics";
  impl_->thread = std::thread([this] { impl_->server.listen_after_bind(); });
  // Serving before returning: a stop() that came before the thread's listen would be lost,
  // and the destructor's join would wait forever.
  for (int ms = 0; !impl_->server.is_running() && ms < 5000; ++ms)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

MetricsServer::~MetricsServer() {
  impl_->server.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

const std::string& MetricsServer::url() const {
  return impl_->url;
}

int MetricsServer::port() const {
  return impl_->port;
}

void MetricsServer::Publish(const wire::StatusReport& report) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->snapshot = report;
}

}  // namespace dronerl
