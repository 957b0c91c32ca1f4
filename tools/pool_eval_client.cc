// RunPoolEvaluation: connect, send, poll in short slices until the answer or the deadline.
#include "tools/pool_eval_client.h"

#include <chrono>
#include <stdexcept>
#include <zmq.hpp>

#include "common/net/zmq_sockets.h"
#include "common/wire/eval_wire.h"
#include "common/wire/wire.h"

namespace dronerl {

PoolEvalAnswer RunPoolEvaluation(
    const std::string& control_endpoint, const wire::EvalJob& job, int timeout_ms,
    const std::function<void(uint32_t done, uint32_t total)>& on_progress) {
  zmq::context_t context(1);
  SocketSettings settings;
  settings.linger_ms = 0;
  settings.send_timeout_ms = 2000;
  zmq::socket_t socket =
      MakeSocket(context, zmq::socket_type::dealer, SocketSide::kClient, settings);
  socket.connect(control_endpoint);
  wire::Envelope request;
  *request.mutable_eval_job() = job;
  const std::string bytes = EncodeEnvelope(request);
  if (!socket.send(zmq::buffer(bytes), zmq::send_flags::none))
    throw std::runtime_error("no learner accepted the job at " + control_endpoint);

  WireLimits limits;
  limits.max_message_bytes = 256u << 20;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  std::vector<zmq::message_t> frames;
  while (std::chrono::steady_clock::now() < deadline) {
    zmq::pollitem_t item{socket.handle(), 0, ZMQ_POLLIN, 0};
    zmq::poll(&item, 1, std::chrono::milliseconds(100));
    if (ReceiveMessage(socket, limits.max_message_bytes, 1, &frames) != ReceiveStatus::kOk)
      continue;
    wire::Envelope reply;
    const Status status = DecodeEnvelope(frames[0].data(), frames[0].size(), limits, &reply);
    if (!status.ok()) throw std::runtime_error("bad answer from the learner: " + status.message());
    if (reply.has_eval_job_progress() && on_progress)
      on_progress(reply.eval_job_progress().routes_done(),
                  reply.eval_job_progress().routes_total());
    if (!reply.has_eval_job_result()) continue;
    const auto& r = reply.eval_job_result();
    if (!r.error().empty()) throw std::runtime_error("the learner refused the job: " + r.error());
    if (r.results_size() != job.route_ids_size())
      throw std::runtime_error("the learner answered " + std::to_string(r.results_size()) +
                               " routes for a job of " + std::to_string(job.route_ids_size()));
    PoolEvalAnswer answer;
    for (int i = 0; i < r.results_size(); ++i) {
      const Status s = CheckWireRouteResult(r.results(i));
      if (!s.ok() || r.results(i).route_id() != job.route_ids(i))
        throw std::runtime_error("the learner's result " + std::to_string(i) +
                                 " is malformed: " + (s.ok() ? "another route" : s.message()));
      answer.results.push_back(RouteResultFromWire(r.results(i)));
    }
    answer.config_yaml = r.config_yaml();
    answer.wall_s = r.wall_s();
    answer.workers_used = r.workers_used();
    answer.tasks_reassigned = r.tasks_reassigned();
    answer.duplicates_ignored = r.duplicates_ignored();
    return answer;
  }
  throw std::runtime_error("no evaluation result from the learner at " + control_endpoint +
                           " within " + std::to_string(timeout_ms / 1000) +
                           " s (is it up, with eval-role workers or done training?)");
}

}  // namespace dronerl
