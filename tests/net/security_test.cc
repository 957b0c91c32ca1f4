// CURVE security with real sockets on 127.0.0.1: key files, the allow-list, the ZAP handler
// admitting only allowed keys, and every refused peer (unknown key, no key, wrong learner key)
// receiving nothing while the refusal is counted.
#include <grp.h>
#include <gtest/gtest.h>
#include <spdlog/sinks/ringbuffer_sink.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "common/config/options_yaml.h"
#include "common/net/curve_keys.h"
#include "common/net/socket_security.h"

namespace dronerl {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

// A fresh directory with a learner key pair, an allowed worker, an unknown worker and an
// impostor learner, plus the allow-list naming only the allowed worker.
struct KeyDir {
  fs::path dir;
  CurveKeyPair learner, allowed, unknown, impostor, client;
  SecurityOptions options;

  KeyDir() {
    dir = fs::temp_directory_path() /
          ("dronerl-security-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::remove_all(dir);
    learner = WriteCurveKeyPair(dir, "learner");
    allowed = WriteCurveKeyPair(dir, "allowed");
    unknown = WriteCurveKeyPair(dir, "unknown");
    impostor = WriteCurveKeyPair(dir, "impostor");
    client = WriteCurveKeyPair(dir, "client");
    std::ofstream(dir / "allowed_keys") << "# workers of the test\n"
                                        << allowed.public_key << " allowed-worker\n\n";
    std::ofstream(dir / "client_keys") << client.public_key << " operator\n";
    options.enabled = true;
    options.server_secret_key_file = (dir / "learner.secret").string();
    options.server_public_key_file = (dir / "learner.public").string();
    options.allowed_keys_file = (dir / "allowed_keys").string();
    options.client_keys_file = (dir / "client_keys").string();
  }
  ~KeyDir() { fs::remove_all(dir); }
  CurveClientOptions Client(const std::string& name, const std::string& server = "learner") const {
    return {(dir / (server + ".public")).string(), (dir / (name + ".secret")).string()};
  }
  static inline int counter = 0;
};

std::string BindLoopback(zmq::socket_t& socket) {
  socket.bind("tcp://127.0.0.1:*");
  return socket.get(zmq::sockopt::last_endpoint);
}

// Waits up to `timeout` for one frame; returns false when nothing came.
bool Receive(zmq::socket_t& socket, std::chrono::milliseconds timeout, zmq::message_t* out) {
  zmq::pollitem_t item{socket.handle(), 0, ZMQ_POLLIN, 0};
  if (zmq::poll(&item, 1, timeout) <= 0) return false;
  return static_cast<bool>(socket.recv(*out, zmq::recv_flags::dontwait));
}

// Polls `done` until it is true or 3 s pass.
template <class F>
bool Eventually(F done) {
  for (int i = 0; i < 300 && !done(); ++i) std::this_thread::sleep_for(10ms);
  return done();
}

void Configure(zmq::socket_t& s) {
  s.set(zmq::sockopt::linger, 0);
  s.set(zmq::sockopt::reconnect_ivl, 50);
}

TEST(SecurityKeysTest, KeygenWritesAPrivateSecretAndAMatchingPublicKey) {
  ASSERT_TRUE(CurveAvailable());
  KeyDir keys;
  struct stat st {};
  ASSERT_EQ(::stat((keys.dir / "allowed.secret").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  const CurveKeyPair read = ReadCurveSecretKeyFile((keys.dir / "allowed.secret").string());
  EXPECT_EQ(read.secret_key, keys.allowed.secret_key);
  EXPECT_EQ(read.public_key, keys.allowed.public_key);
  EXPECT_EQ(ReadCurveKeyFile((keys.dir / "allowed.public").string()), keys.allowed.public_key);
  EXPECT_NE(keys.allowed.public_key, keys.unknown.public_key);
  // A key is never overwritten.
  EXPECT_THROW(WriteCurveKeyPair(keys.dir.string(), "allowed"), std::runtime_error);
  EXPECT_EQ(ReadCurveKeyFile((keys.dir / "allowed.public").string()), keys.allowed.public_key);
}

TEST(SecurityKeysTest, KeygenCommandWritesFilesAndRefusesToOverwrite) {
  const fs::path dir = fs::temp_directory_path() / ("dronerl-keygen-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string keygen =
      std::string(DRONERL_BIN_DIR) + "/dronerl keygen --out " + dir.string() + " --name w1";
  ASSERT_EQ(std::system((keygen + " > /dev/null").c_str()), 0);
  const CurveKeyPair keys = ReadCurveSecretKeyFile((dir / "w1.secret").string());
  EXPECT_EQ(ReadCurveKeyFile((dir / "w1.public").string()), keys.public_key);
  EXPECT_NE(std::system((keygen + " > /dev/null 2>&1").c_str()), 0);
  fs::remove_all(dir);
}

TEST(SecurityKeysTest, SecretKeyReadableByGroupOrOthersIsRefused) {
  KeyDir keys;
  const fs::path secret = keys.dir / "learner.secret";
  for (const auto mode : {fs::perms::group_read, fs::perms::others_read}) {
    fs::permissions(secret, fs::perms::owner_read | fs::perms::owner_write | mode);
    try {
      ReadCurveSecretKeyFile(secret.string());
      FAIL() << "a secret readable by group or others was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("chmod 600"), std::string::npos) << e.what();
    }
    zmq::context_t context;
    EXPECT_THROW(LearnerSecurity(context, keys.options, "127.0.0.1"), std::runtime_error);
  }
  fs::permissions(secret, fs::perms::owner_read | fs::perms::owner_write);
  EXPECT_NO_THROW(ReadCurveSecretKeyFile(secret.string()));
}

// Kubernetes mounts a Secret with an fsGroup as root:fsGroup 0440 for a non-root pod: that
// reads. The same mode owned by anyone but root, or with group write, does not.
TEST(SecurityKeysTest, RootOwnedGroupReadableSecretIsReadByANonRootMemberOfTheGroup) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to make root-owned files and drop to a user";
  KeyDir keys;
  fs::permissions(keys.dir, fs::perms::owner_all | fs::perms::group_exec | fs::perms::others_exec);
  const fs::path secret = keys.dir / "learner.secret";
  constexpr uid_t kPodUser = 10001;
  constexpr gid_t kFsGroup = 10001;
  // Runs ReadCurveSecretKeyFile as the pod's user in a child; returns whether it read the key.
  const auto read_as_pod = [&](uid_t owner, gid_t group, fs::perms mode) {
    EXPECT_EQ(::chown(secret.c_str(), owner, group), 0);
    fs::permissions(secret, mode);
    const pid_t child = ::fork();
    if (child == 0) {
      if (::setgroups(0, nullptr) != 0 || ::setgid(kFsGroup) != 0 || ::setuid(kPodUser) != 0)
        ::_exit(2);
      try {
        ReadCurveSecretKeyFile(secret.string());
        ::_exit(0);
      } catch (const std::runtime_error&) {
        ::_exit(1);
      }
    }
    int status = 0;
    ::waitpid(child, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) != 2) << "could not drop to the user";
    return WIFEXITED(status) && WEXITSTATUS(status) == 0;
  };
  const auto r = fs::perms::owner_read, g = fs::perms::group_read;
  EXPECT_TRUE(read_as_pod(0, kFsGroup, r | g));
  EXPECT_TRUE(read_as_pod(kPodUser, kFsGroup, r));
  EXPECT_FALSE(read_as_pod(kPodUser + 1, kFsGroup, r | g)) << "not root's: group-read refused";
  EXPECT_FALSE(read_as_pod(0, kFsGroup, r | g | fs::perms::group_write));
  EXPECT_FALSE(read_as_pod(0, kFsGroup, r | g | fs::perms::others_read));
  EXPECT_FALSE(read_as_pod(0, kFsGroup + 1, r | g)) << "a group the user is not in";
  // As root (the owner reads it anyway), group bits only serve others: refused.
  EXPECT_EQ(::chown(secret.c_str(), 0, kFsGroup), 0);
  EXPECT_THROW(ReadCurveSecretKeyFile(secret.string()), std::runtime_error);
}

TEST(SecurityKeysTest, AllowListReadsKeysNamesAndCommentsAndRejectsGarbage) {
  KeyDir keys;
  const auto list = ReadAllowedKeys(keys.options.allowed_keys_file);
  EXPECT_EQ(list, (std::set<std::string>{keys.allowed.public_key}));
  std::ofstream(keys.dir / "bad_list") << keys.allowed.public_key << "\nnot-a-key\n";
  try {
    ReadAllowedKeys((keys.dir / "bad_list").string());
    FAIL() << "a bad allow-list line was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad_list:2"), std::string::npos) << e.what();
  }
  std::ofstream(keys.dir / "bad_key") << "# comment only\n";
  EXPECT_THROW(ReadCurveKeyFile((keys.dir / "bad_key").string()), std::runtime_error);
}

TEST(SecurityConfigTest, SectionParsesAndEnabledWithoutKeysNamesTheKey) {
  const SecurityOptions c = ParseOptionsSection<SecurityOptions>(
      "security:\n  enabled: false\n  allow_loopback_status: false\n", "security", "t");
  EXPECT_FALSE(c.allow_loopback_status);
  try {
    ParseOptionsSection<SecurityOptions>("security:\n  enabled: true\n", "security", "t.yaml");
    FAIL() << "security without keys was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("security.server_secret_key_file"), std::string::npos)
        << e.what();
  }
}

TEST(SecurityConfigTest, MismatchedPublicKeyFileIsAStartUpError) {
  KeyDir keys;
  zmq::context_t context;
  SecurityOptions options = keys.options;
  options.server_public_key_file = (keys.dir / "impostor.public").string();
  EXPECT_THROW(LearnerSecurity(context, options, "127.0.0.1"), std::runtime_error);
}

TEST(SecurityConfigTest, BindingBeyondLoopbackWithoutKeysWarnsOfTheRisk) {
  auto sink = std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(16);
  spdlog::default_logger()->sinks().push_back(sink);
  zmq::context_t context;
  { LearnerSecurity quiet(context, SecurityOptions{}, "127.0.0.1"); }
  EXPECT_TRUE(sink->last_formatted().empty());
  { LearnerSecurity loud(context, SecurityOptions{}, "0.0.0.0"); }
  spdlog::default_logger()->sinks().pop_back();
  const auto lines = sink->last_formatted();
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NE(lines[0].find("without CURVE keys"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("send rollouts that change the policy"), std::string::npos);
}

TEST(SecurityCurveTest, AllowedKeyExchangesMessagesAndIsTheAuthenticatedId) {
  KeyDir keys;
  zmq::context_t context;
  LearnerSecurity security(context, keys.options, "127.0.0.1");
  zmq::socket_t control(context, zmq::socket_type::router), weights(context, zmq::socket_type::pub);
  Configure(control);
  Configure(weights);
  security.Secure(control, LearnerSocket::kControl);
  security.Secure(weights, LearnerSocket::kWeights);
  const std::string control_endpoint = BindLoopback(control);
  const std::string weights_endpoint = BindLoopback(weights);

  zmq::socket_t worker(context, zmq::socket_type::dealer), sub(context, zmq::socket_type::sub);
  Configure(worker);
  Configure(sub);
  SecureClientSocket(worker, keys.Client("allowed"));
  SecureClientSocket(sub, keys.Client("allowed"));
  sub.set(zmq::sockopt::subscribe, "");
  worker.connect(control_endpoint);
  sub.connect(weights_endpoint);
  worker.send(zmq::str_buffer("hello"), zmq::send_flags::none);

  zmq::message_t routing_id, body;
  ASSERT_TRUE(Receive(control, 3000ms, &routing_id));
  ASSERT_TRUE(control.recv(body));
  EXPECT_EQ(body.to_string(), "hello");
  EXPECT_EQ(AuthenticatedKey(body), keys.allowed.public_key);  // the key, not a claimed id
  EXPECT_EQ(AuthenticatedRole(body), "worker");
  EXPECT_TRUE(security.MayTrain(body));
  control.send(routing_id, zmq::send_flags::sndmore);
  control.send(zmq::str_buffer("welcome"), zmq::send_flags::none);
  zmq::message_t reply;
  ASSERT_TRUE(Receive(worker, 3000ms, &reply));
  EXPECT_EQ(reply.to_string(), "welcome");

  // PUB drops to slow joiners: publish until the subscriber sees a frame.
  zmq::message_t published;
  bool got = false;
  for (int i = 0; i < 100 && !got; ++i) {
    weights.send(zmq::str_buffer("weights v1"), zmq::send_flags::none);
    got = Receive(sub, 30ms, &published);
  }
  ASSERT_TRUE(got);
  EXPECT_EQ(published.to_string(), "weights v1");
  EXPECT_GE(security.counts().admitted, 2u);
  EXPECT_EQ(security.counts().refused(), 0u);
}

// A learner with a control and a weights socket and one intruder: the intruder's hello never
// arrives, it never receives a published frame, and the refusal is counted.
void ExpectRefused(const KeyDir& keys, const CurveClientOptions& intruder_keys,
                   uint64_t ZapAuthenticator::Counts::*counter) {
  zmq::context_t context;
  LearnerSecurity security(context, keys.options, "127.0.0.1");
  zmq::socket_t control(context, zmq::socket_type::router), weights(context, zmq::socket_type::pub);
  Configure(control);
  Configure(weights);
  security.Secure(control, LearnerSocket::kControl);
  security.Secure(weights, LearnerSocket::kWeights);
  const std::string control_endpoint = BindLoopback(control);
  const std::string weights_endpoint = BindLoopback(weights);

  zmq::socket_t intruder(context, zmq::socket_type::dealer), sub(context, zmq::socket_type::sub);
  Configure(intruder);
  Configure(sub);
  SecureClientSocket(intruder, intruder_keys);
  SecureClientSocket(sub, intruder_keys);
  sub.set(zmq::sockopt::subscribe, "");
  intruder.connect(control_endpoint);
  sub.connect(weights_endpoint);
  (void)intruder.send(zmq::str_buffer("rollout"), zmq::send_flags::dontwait);

  ASSERT_TRUE(Eventually([&] { return security.counts().*counter >= 2; }))
      << "refusals were not counted: admitted " << security.counts().admitted;
  zmq::message_t frame;
  for (int i = 0; i < 20; ++i) {
    weights.send(zmq::str_buffer("weights v1"), zmq::send_flags::none);
    EXPECT_FALSE(Receive(sub, 20ms, &frame)) << "a refused subscriber got weights";
  }
  EXPECT_FALSE(Receive(control, 300ms, &frame)) << "a refused worker's message arrived";
  EXPECT_EQ(security.counts().admitted, 0u);
  EXPECT_NE(security.StatusJson().find("\"refused\":"), std::string::npos);
}

TEST(SecurityCurveTest, UnknownKeyIsRefusedAndCounted) {
  KeyDir keys;
  ExpectRefused(keys, keys.Client("unknown"), &ZapAuthenticator::Counts::refused_key);
}

TEST(SecurityCurveTest, NoKeyIsRefusedAndCounted) {
  KeyDir keys;
  ExpectRefused(keys, CurveClientOptions{}, &ZapAuthenticator::Counts::refused_handshake);
}

TEST(SecurityCurveTest, WrongLearnerKeyIsRefusedAndCounted) {
  KeyDir keys;
  // The worker's own key is allowed, but it trusts an impostor's public key as the learner's.
  ExpectRefused(keys, keys.Client("allowed", "impostor"),
                &ZapAuthenticator::Counts::refused_handshake);
}

// A REQ asking "status" of a REP that answers "ok"; returns whether an answer came.
bool AskStatus(zmq::context_t& context, const std::string& endpoint,
               const CurveClientOptions& client, zmq::socket_t& status) {
  zmq::socket_t req(context, zmq::socket_type::req);
  Configure(req);
  SecureClientSocket(req, client);
  req.connect(endpoint);
  req.send(zmq::str_buffer("status"), zmq::send_flags::none);
  zmq::message_t request, answer;
  if (!Receive(status, 1000ms, &request)) return false;
  status.send(zmq::str_buffer("{}"), zmq::send_flags::none);
  return Receive(req, 1000ms, &answer) && answer.to_string() == "{}";
}

TEST(SecurityStatusTest, LoopbackStatusNeedsNoKeyAndIsBoundToLoopback) {
  KeyDir keys;
  zmq::context_t context;
  LearnerSecurity security(context, keys.options, "0.0.0.0");
  EXPECT_EQ(security.StatusBindHost("0.0.0.0"), "127.0.0.1");
  zmq::socket_t status(context, zmq::socket_type::rep);
  Configure(status);
  security.Secure(status, LearnerSocket::kStatus);
  const std::string endpoint = BindLoopback(status);
  EXPECT_TRUE(AskStatus(context, endpoint, CurveClientOptions{}, status));
  EXPECT_NE(security.StatusJson().find("\"status_access\":\"loopback\""), std::string::npos);
}

TEST(SecurityStatusTest, KeyedStatusRefusesKeylessClientsAndAnswersAllowedKeys) {
  KeyDir keys;
  keys.options.allow_loopback_status = false;
  zmq::context_t context;
  LearnerSecurity security(context, keys.options, "0.0.0.0");
  EXPECT_EQ(security.StatusBindHost("0.0.0.0"), "0.0.0.0");
  zmq::socket_t status(context, zmq::socket_type::rep);
  Configure(status);
  security.Secure(status, LearnerSocket::kStatus);
  const std::string endpoint = BindLoopback(status);
  EXPECT_FALSE(AskStatus(context, endpoint, CurveClientOptions{}, status));
  EXPECT_GE(security.counts().refused_handshake, 1u);
  EXPECT_TRUE(AskStatus(context, endpoint, keys.Client("allowed"), status));
}

// A client key (security.client_keys_file) reaches the control socket as role "client", which
// may not train, and is refused on the weights socket.
TEST(SecurityRolesTest, ClientKeyReachesControlAsAClientButNeverGetsWeights) {
  KeyDir keys;
  zmq::context_t context;
  LearnerSecurity security(context, keys.options, "127.0.0.1");
  EXPECT_EQ(security.client_key_count(), 1u);
  zmq::socket_t control(context, zmq::socket_type::router), weights(context, zmq::socket_type::pub);
  Configure(control);
  Configure(weights);
  security.Secure(control, LearnerSocket::kControl);
  security.Secure(weights, LearnerSocket::kWeights);
  const std::string control_endpoint = BindLoopback(control);
  const std::string weights_endpoint = BindLoopback(weights);

  zmq::socket_t client(context, zmq::socket_type::dealer), sub(context, zmq::socket_type::sub);
  Configure(client);
  Configure(sub);
  SecureClientSocket(client, keys.Client("client"));
  SecureClientSocket(sub, keys.Client("client"));
  sub.set(zmq::sockopt::subscribe, "");
  client.connect(control_endpoint);
  sub.connect(weights_endpoint);
  client.send(zmq::str_buffer("hello"), zmq::send_flags::none);
  zmq::message_t routing_id, body;
  ASSERT_TRUE(Receive(control, 3000ms, &routing_id));
  ASSERT_TRUE(control.recv(body));
  EXPECT_EQ(AuthenticatedKey(body), keys.client.public_key);
  EXPECT_EQ(AuthenticatedRole(body), "client");
  EXPECT_FALSE(security.MayTrain(body));
  ASSERT_TRUE(Eventually([&] { return security.counts().refused_key >= 1; }))
      << "the client key's subscription to the weights was not refused";
  zmq::message_t frame;
  for (int i = 0; i < 10; ++i) {
    weights.send(zmq::str_buffer("weights v1"), zmq::send_flags::none);
    EXPECT_FALSE(Receive(sub, 20ms, &frame)) << "a client key got the weights";
  }
  // Status, keyed: the client key is answered.
  keys.options.allow_loopback_status = false;
  zmq::context_t status_context;
  LearnerSecurity keyed(status_context, keys.options, "127.0.0.1");
  zmq::socket_t status(status_context, zmq::socket_type::rep);
  Configure(status);
  keyed.Secure(status, LearnerSocket::kStatus);
  EXPECT_TRUE(AskStatus(status_context, BindLoopback(status), keys.Client("client"), status));
}

// With the handler failing (as on an internal error) after its first answer, the first client
// is admitted and every later connection is refused: libzmq never hears an answer again.
TEST(SecurityFailClosedTest, AStoppedZapHandlerAdmitsNoNewConnection) {
  KeyDir keys;
  ::setenv("DRONERL_TEST_ZAP_FAIL_AFTER", "1", 1);
  zmq::context_t context;
  LearnerSecurity security(context, keys.options, "127.0.0.1");
  ::unsetenv("DRONERL_TEST_ZAP_FAIL_AFTER");
  zmq::socket_t control(context, zmq::socket_type::router);
  Configure(control);
  security.Secure(control, LearnerSocket::kControl);
  const std::string endpoint = BindLoopback(control);
  auto connect_and_say = [&](zmq::socket_t& peer, const char* text) {
    Configure(peer);
    SecureClientSocket(peer, keys.Client("allowed"));
    peer.connect(endpoint);
    (void)peer.send(zmq::buffer(std::string(text)), zmq::send_flags::dontwait);
  };
  zmq::socket_t first(context, zmq::socket_type::dealer), second(context, zmq::socket_type::dealer);
  connect_and_say(first, "first");
  zmq::message_t routing_id, body;
  ASSERT_TRUE(Receive(control, 3000ms, &routing_id));
  ASSERT_TRUE(control.recv(body));
  EXPECT_EQ(body.to_string(), "first");
  EXPECT_FALSE(security.failed());
  connect_and_say(second, "second");
  ASSERT_TRUE(Eventually([&] { return security.failed(); })) << "the fault did not stop ZAP";
  EXPECT_NE(security.failure().find("DRONERL_TEST_ZAP_FAIL_AFTER"), std::string::npos);
  EXPECT_FALSE(Receive(control, 1500ms, &routing_id))
      << "a connection was admitted after ZAP stopped";
  EXPECT_EQ(security.counts().admitted, 1u);
}

}  // namespace
}  // namespace dronerl
