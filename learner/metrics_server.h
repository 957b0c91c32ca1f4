// The learner's HTTP endpoint: GET /metrics (Prometheus) and the dashboard (GET /, its files,
// /status.json, /metrics.csv, /config.yaml) over HTTP/1.1 (a small poll(2) server,
// learner/metrics_server.cc, with limits on request size, time and connections), served
// from its own thread out of the last status snapshot the learner published and the run
// directory's files. The learner's loop only copies a snapshot in (Publish, a mutex held for
// a protobuf copy); a slow or hostile client costs this thread a connection slot, never the
// learner.
#pragma once

#include <memory>
#include <string>

#include "common/wire/wire.h"

namespace dronerl {

class MetricsServer {
 public:
  // Binds host:port (0 = a free port) and starts serving. `run_dir`: where /metrics.csv and
  // /config.yaml are read from ("" = those routes answer 404). Throws std::runtime_error
  // naming the address when it cannot bind.
  MetricsServer(const std::string& host, int port, std::string run_dir = "");
  ~MetricsServer();  // stops the thread
  MetricsServer(const MetricsServer&) = delete;
  MetricsServer& operator=(const MetricsServer&) = delete;

  const std::string& url() const;  // http://HOST:PORT/metrics
  int port() const;

  // The status the next scrapes and /status.json requests render.
  void Publish(const wire::StatusReport& report);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dronerl
