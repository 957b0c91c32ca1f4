// QueryStatus: REQ with poll time-outs and fresh sockets per attempt (zguide's Lazy Pirate).
#include "common/app/status_client.h"

#include <google/protobuf/util/json_util.h>

#include <fstream>
#include <regex>
#include <sstream>
#include <zmq.hpp>

#include "common/net/zmq_sockets.h"

namespace dronerl {

StatusAnswer QueryStatus(const std::string& endpoint, int timeout_ms, int attempts) {
  StatusAnswer answer;
  zmq::context_t context(1);
  SocketSettings settings;
  settings.linger_ms = 0;
  settings.send_timeout_ms = timeout_ms;
  settings.max_message_bytes = 16 << 20;
  for (int attempt = 0; attempt < attempts; ++attempt) {
    try {
      zmq::socket_t socket =
          MakeSocket(context, zmq::socket_type::req, SocketSide::kClient, settings);
      socket.connect(endpoint);
      if (!SendFrame(socket, zmq::str_buffer("status"), zmq::send_flags::none)) continue;
      zmq::pollitem_t item{socket.handle(), 0, ZMQ_POLLIN, 0};
      Poll(&item, 1, std::chrono::milliseconds(timeout_ms));
      if (!(item.revents & ZMQ_POLLIN)) continue;  // silence: drop this socket, try again
      zmq::message_t reply;
      if (!socket.recv(reply, zmq::recv_flags::dontwait)) continue;
      answer.ok = true;
      answer.json = reply.to_string();
      return answer;
    } catch (const zmq::error_t& e) {
      answer.error = "cannot ask " + endpoint + ": " + e.what();
      return answer;
    }
  }
  answer.error = "no learner answered at " + endpoint + " (" + std::to_string(attempts) +
                 " tries, " + std::to_string(timeout_ms) +
                 " ms each): is it running, and is this its status or control endpoint?";
  return answer;
}

bool ParseStatusJson(const std::string& json, wire::StatusReport* out, std::string* error) {
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = true;
  const auto status = google::protobuf::util::JsonStringToMessage(json, out, options);
  if (status.ok()) return true;
  *error = "not a dronerl status answer: " + std::string(status.message());
  return false;
}

std::string EndpointFromRunDir(const std::string& run_dir, const std::string& name,
                               std::string* error) {
  const std::string path = run_dir + "/endpoints.json";
  std::ifstream in(path);
  if (!in) {
    *error = "cannot read " + path + " (has a learner started in this run directory?)";
    return "";
  }
  std::stringstream text;
  text << in.rdbuf();
  const std::regex pattern("\"" + name + "\"\\s*:\\s*\"([^\"]+)\"");
  std::smatch match;
  const std::string content = text.str();
  if (!std::regex_search(content, match, pattern)) {
    *error = path + " has no \"" + name + "\" endpoint";
    return "";
  }
  std::string endpoint = match[1];
  for (const char* wildcard : {"tcp://0.0.0.0:", "tcp://*:"}) {
    const std::string w = wildcard;
    if (endpoint.rfind(w, 0) == 0) endpoint = "tcp://127.0.0.1:" + endpoint.substr(w.size());
  }
  return endpoint;
}

}  // namespace dronerl
