// ZAP (RFC 27) request handling and handshake-failure monitoring for the learner's sockets.
#include "common/net/zap_authenticator.h"

#include <spdlog/spdlog.h>
#include <zmq.h>

#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace dronerl {
namespace {

constexpr char kZapEndpoint[] = "inproc://zeromq.zap.01";
constexpr int kPollMs = 100;         // how often the thread looks for stop and new monitors
constexpr size_t kMaxLogged = 1000;  // distinct peers logged; later ones are only counted

std::string Z85(const std::string& raw_key) {
  if (raw_key.size() != 32) return "";
  char text[41];
  zmq_z85_encode(text, reinterpret_cast<const uint8_t*>(raw_key.data()), 32);
  return text;
}

bool IsLoopback(const std::string& address) {
  return address.rfind("127.", 0) == 0 || address == "::1" || address.rfind("::ffff:127.", 0) == 0;
}

std::atomic<int> next_monitor_id{0};

// ZMTP metadata (RFC 23): a 1-byte name length, the name, a 4-byte big-endian value length,
// the value. libzmq attaches it to every message of the admitted connection.
std::string Metadata(const std::string& name, const std::string& value) {
  std::string out(1, static_cast<char>(name.size()));
  out += name;
  const auto n = static_cast<uint32_t>(value.size());
  for (int shift = 24; shift >= 0; shift -= 8) out += static_cast<char>((n >> shift) & 0xff);
  return out + value;
}

}  // namespace

ZapAuthenticator::ZapAuthenticator(zmq::context_t& context, std::set<std::string> worker_keys,
                                   std::set<std::string> loopback_null_domains,
                                   std::set<std::string> client_keys,
                                   std::set<std::string> client_domains)
    : context_(context),
      worker_keys_(std::move(worker_keys)),
      loopback_null_domains_(std::move(loopback_null_domains)),
      client_keys_(std::move(client_keys)),
      client_domains_(std::move(client_domains)),
      handler_(context, zmq::socket_type::rep) {
  if (const char* after = std::getenv("DRONERL_TEST_ZAP_FAIL_AFTER"))
    fail_after_ = std::atoll(after);
  handler_.set(zmq::sockopt::linger, 0);
  handler_.bind(kZapEndpoint);  // throws if another handler already owns the context
  thread_ = std::thread([this] { Run(); });
}

ZapAuthenticator::~ZapAuthenticator() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void ZapAuthenticator::WatchHandshakes(zmq::socket_t& socket, const std::string& name) {
  const std::string endpoint = "inproc://dronerl-handshakes-" + std::to_string(next_monitor_id++);
  if (zmq_socket_monitor(socket.handle(), endpoint.c_str(),
                         ZMQ_EVENT_HANDSHAKE_FAILED_NO_DETAIL |
                             ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL | ZMQ_EVENT_HANDSHAKE_FAILED_AUTH |
                             ZMQ_EVENT_MONITOR_STOPPED) != 0)
    throw std::runtime_error("cannot monitor the " + name +
                             " socket: " + zmq_strerror(zmq_errno()));
  Watched watched{zmq::socket_t(context_, zmq::socket_type::pair), name};
  watched.monitor.set(zmq::sockopt::linger, 0);
  watched.monitor.connect(endpoint);
  std::lock_guard lock(pending_mutex_);  // the thread takes it over (sockets may migrate)
  pending_.push_back(std::move(watched));
}

ZapAuthenticator::Counts ZapAuthenticator::counts() const {
  return {admitted_.load(), refused_key_.load(), refused_handshake_.load()};
}

std::string ZapAuthenticator::failure() const {
  std::lock_guard lock(failure_mutex_);
  return failure_;
}

void ZapAuthenticator::Run() {
  std::string error;
  try {
    while (!stop_) {
      {
        std::lock_guard lock(pending_mutex_);
        for (auto& w : pending_) watched_.push_back(std::move(w));
        pending_.clear();
      }
      std::vector<zmq::pollitem_t> items{{handler_.handle(), 0, ZMQ_POLLIN, 0}};
      for (auto& w : watched_) items.push_back({w.monitor.handle(), 0, ZMQ_POLLIN, 0});
      zmq::poll(items, std::chrono::milliseconds(kPollMs));
      if (items[0].revents & ZMQ_POLLIN) Answer();
      for (size_t i = 0; i < watched_.size(); ++i)
        if (items[i + 1].revents & ZMQ_POLLIN) ReadMonitor(watched_[i]);
    }
  } catch (const zmq::error_t& e) {
    if (e.num() != ETERM) error = e.what();
  } catch (const std::exception& e) {
    error = e.what();
  } catch (...) {
    error = "unknown exception";
  }
  if (!error.empty()) {
    // Fail closed: the ZAP socket stays bound and unanswered until the destructor, so every
    // new handshake waits for an answer that never comes instead of being admitted.
    {
      std::lock_guard lock(failure_mutex_);
      failure_ = error;
    }
    failed_ = true;
    spdlog::error("security: ZAP handler stopped: {}; no connection is admitted any more", error);
    while (!stop_) std::this_thread::sleep_for(std::chrono::milliseconds(kPollMs));
  }
  watched_.clear();
  handler_.close();
}

void ZapAuthenticator::Answer() {
  std::vector<zmq::message_t> frames;
  for (;;) {
    zmq::message_t frame;
    if (!handler_.recv(frame, zmq::recv_flags::dontwait)) break;
    const bool more = frame.more();
    frames.push_back(std::move(frame));
    if (!more) break;
  }
  auto text = [&](size_t i) { return i < frames.size() ? frames[i].to_string() : std::string(); };
  // version, request id, domain, address, routing id, mechanism, credentials...
  const std::string version = text(0), request_id = text(1), domain = text(2), address = text(3),
                    mechanism = text(5), credentials = text(6);
  if (fail_after_ >= 0 && answered_ >= fail_after_)
    throw std::runtime_error("fault injected by DRONERL_TEST_ZAP_FAIL_AFTER");
  ++answered_;
  std::string user_id, role, reason;
  const bool admit = version == "1.0" && frames.size() >= 6 &&
                     Decide(domain, address, mechanism, credentials, &user_id, &role, &reason);
  if (version != "1.0") reason = "bad ZAP version";
  if (admit) {
    ++admitted_;
  } else {
    ++refused_key_;
    LogRefusal(mechanism == "CURVE" ? "key " + Z85(credentials) + " from " + address : address,
               reason + " on " + (domain.empty() ? "(no domain)" : domain));
  }
  const std::string code = admit ? "200" : "400";
  const std::string status = admit ? "OK" : reason;
  handler_.send(zmq::buffer(version), zmq::send_flags::sndmore);
  handler_.send(zmq::buffer(request_id), zmq::send_flags::sndmore);
  handler_.send(zmq::buffer(code), zmq::send_flags::sndmore);
  handler_.send(zmq::buffer(status), zmq::send_flags::sndmore);
  handler_.send(zmq::buffer(admit ? user_id : std::string()), zmq::send_flags::sndmore);
  handler_.send(zmq::buffer(admit ? Metadata("Role", role) : std::string()), zmq::send_flags::none);
}

bool ZapAuthenticator::Decide(const std::string& domain, const std::string& address,
                              const std::string& mechanism, const std::string& credentials,
                              std::string* user_id, std::string* role, std::string* reason) {
  if (mechanism == "CURVE") {
    const std::string key = Z85(credentials);
    if (!key.empty() && worker_keys_.count(key)) {
      *user_id = key;
      *role = kWorkerRole;
      return true;
    }
    if (!key.empty() && client_keys_.count(key)) {
      if (client_domains_.count(domain)) {
        *user_id = key;
        *role = "client";
        return true;
      }
      *reason = "a client key (security.client_keys_file) may not connect here";
      return false;
    }
    *reason = "public key not on the allow-list";
    return false;
  }
  if (mechanism == "NULL" && loopback_null_domains_.count(domain)) {
    if (IsLoopback(address)) {
      *user_id = "loopback";
      *role = "loopback";
      return true;
    }
    *reason = "key-less access is allowed from loopback only";
    return false;
  }
  *reason = "mechanism " + mechanism + " is not allowed";
  return false;
}

void ZapAuthenticator::ReadMonitor(Watched& watched) {
  zmq::message_t event_frame, address_frame;
  if (!watched.monitor.recv(event_frame, zmq::recv_flags::dontwait)) return;
  if (event_frame.more()) (void)watched.monitor.recv(address_frame, zmq::recv_flags::dontwait);
  if (event_frame.size() < 6) return;
  uint16_t event = 0;
  uint32_t value = 0;
  std::memcpy(&event, event_frame.data(), 2);
  std::memcpy(&value, static_cast<const char*>(event_frame.data()) + 2, 4);
  // ZAP refusals raise HANDSHAKE_FAILED_AUTH too; they were counted in Answer().
  if (event == ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL ||
      event == ZMQ_EVENT_HANDSHAKE_FAILED_NO_DETAIL) {
    ++refused_handshake_;
    const char* why =
        value == ZMQ_PROTOCOL_ERROR_ZMTP_CRYPTOGRAPHIC ? "it does not hold the learner's public key"
        : value == ZMQ_PROTOCOL_ERROR_ZMTP_MECHANISM_MISMATCH ? "it brought no CURVE key"
                                                              : "protocol error";
    LogRefusal("a peer of the " + watched.name + " socket " + address_frame.to_string(),
               std::string("failed the CURVE handshake: ") + why + " (error " +
                   std::to_string(value) + ")");
  }
}

void ZapAuthenticator::LogRefusal(const std::string& who, const std::string& why) {
  if (logged_.size() >= kMaxLogged || !logged_.insert(who + why).second) return;
  spdlog::warn("security: refused {}: {}", who, why);
}

std::string AuthenticatedKey(const zmq::message_t& message) {
  const char* user_id = zmq_msg_gets(message.handle(), "User-Id");
  return user_id ? user_id : "";
}

std::string AuthenticatedRole(const zmq::message_t& message) {
  const char* role = zmq_msg_gets(message.handle(), "Role");
  return role ? role : "";
}

}  // namespace dronerl
