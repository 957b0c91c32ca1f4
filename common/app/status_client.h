// Asking a learner for its status, the Lazy Pirate way: a REQ socket sends "status", waits a
// bounded time, and on silence closes the socket and tries again with a fresh one; after the
// last attempt it gives up with a clear message instead of hanging. Any thread; no state.
#pragma once

#include <string>

#include "common/wire/wire.h"

namespace dronerl {

struct StatusAnswer {
  bool ok = false;
  std::string json;   // the learner's JSON when ok
  std::string error;  // one line when not ok
};

// Asks `endpoint` (the learner's status or control endpoint, tcp://HOST:PORT).
StatusAnswer QueryStatus(const std::string& endpoint, int timeout_ms = 1500, int attempts = 3);

// The JSON of a status answer as a StatusReport (unknown fields ignored); false + error
// when it is not one.
bool ParseStatusJson(const std::string& json, wire::StatusReport* out, std::string* error);

// Reads DIR/endpoints.json; returns the named endpoint ("control", "weights" or "status"),
// with a wildcard bind host (0.0.0.0, *) replaced by 127.0.0.1, or "" and `error`.
std::string EndpointFromRunDir(const std::string& run_dir, const std::string& name,
                               std::string* error);

}  // namespace dronerl
