// One pass over the wire bytes with CodedInputStream: tags are read, lengths and counts
// checked, payloads skipped. Counts live in one small node per message instance (singular
// sub-messages share their node, as protobuf merges them); nothing grows with the input.
#include "common/wire/wire_bounds.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/wire_format.h>
#include <google/protobuf/wire_format_lite.h>

#include <limits>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "wire.pb.h"

namespace dronerl {
namespace {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;
using google::protobuf::internal::WireFormat;
using google::protobuf::internal::WireFormatLite;
using google::protobuf::io::CodedInputStream;

constexpr int kMaxDepth = 16;  // the schema nests 4 deep; protobuf's own limit is 100

// The bound a repeated field's count obeys.
enum class CountRule {
  kNone,          // fixed-width numbers: memory no larger than their bytes on the wire
  kDefault,       // max_repeated_default
  kCapabilities,  // max_capabilities
  kRoutes,        // max_routes
  kHidden,        // max_hidden_layers
  kParams,        // max_policy_params
  kObsSize,       // max_obs_size (normaliser mean and var)
  kSteps,         // envs x n_steps (actions, rewards, truncated_index, episodes)
  kStepObs,       // envs x n_steps x obs_size (observations, truncated_obs)
  kEnvObs,        // envs x obs_size (last_obs)
};

CountRule RuleFor(const FieldDescriptor* f) {
  static const std::unordered_map<std::string, CountRule> rules = {
      {"dronerl.wire.Hello.capabilities", CountRule::kCapabilities},
      {"dronerl.wire.Task.route_ids", CountRule::kRoutes},
      {"dronerl.wire.EvalJob.route_ids", CountRule::kRoutes},
      {"dronerl.wire.TaskResult.results", CountRule::kRoutes},
      {"dronerl.wire.EvalJobResult.results", CountRule::kRoutes},
      {"dronerl.wire.Rollout.observations", CountRule::kStepObs},
      {"dronerl.wire.Rollout.truncated_obs", CountRule::kStepObs},
      {"dronerl.wire.Rollout.last_obs", CountRule::kEnvObs},
      {"dronerl.wire.Rollout.actions", CountRule::kSteps},
      {"dronerl.wire.Rollout.rewards", CountRule::kSteps},
      {"dronerl.wire.Rollout.truncated_index", CountRule::kSteps},
      {"dronerl.wire.Rollout.episodes", CountRule::kSteps},
      {"dronerl.proto.PolicyArchitecture.hidden", CountRule::kHidden},
      {"dronerl.proto.PolicyWeights.params", CountRule::kParams},
      {"dronerl.proto.ObservationNormalizer.mean", CountRule::kObsSize},
      {"dronerl.proto.ObservationNormalizer.var", CountRule::kObsSize},
  };
  const auto it = rules.find(f->full_name());
  if (it != rules.end()) return it->second;
  switch (f->type()) {
    case FieldDescriptor::TYPE_FLOAT:
    case FieldDescriptor::TYPE_DOUBLE:
    case FieldDescriptor::TYPE_FIXED32:
    case FieldDescriptor::TYPE_FIXED64:
    case FieldDescriptor::TYPE_SFIXED32:
    case FieldDescriptor::TYPE_SFIXED64:
      return CountRule::kNone;
    default:
      return CountRule::kDefault;
  }
}

int64_t MaxCount(CountRule rule, const WireLimits& l) {
  switch (rule) {
    case CountRule::kNone:
      return std::numeric_limits<int64_t>::max();
    case CountRule::kDefault:
      return l.max_repeated_default;
    case CountRule::kCapabilities:
      return l.max_capabilities;
    case CountRule::kRoutes:
      return l.max_routes;
    case CountRule::kHidden:
      return l.max_hidden_layers;
    case CountRule::kParams:
      return l.max_policy_params;
    case CountRule::kObsSize:
      return l.max_obs_size;
    case CountRule::kSteps:
      return l.max_rollout_steps();
    case CountRule::kStepObs:
      return l.max_rollout_steps() * l.max_obs_size;
    case CountRule::kEnvObs:
      return int64_t{l.max_envs} * l.max_obs_size;
  }
  return 0;
}

// The most bytes a body of the envelope may take, by its field.
size_t MaxBodyBytes(const FieldDescriptor* body, const WireLimits& l) {
  switch (body->number()) {
    case wire::Envelope::kHelloFieldNumber:
    case wire::Envelope::kHeartbeatFieldNumber:
    case wire::Envelope::kWeightsRequestFieldNumber:
      return l.max_small_body_bytes;
    case wire::Envelope::kRejectFieldNumber:
    case wire::Envelope::kPreemptFieldNumber:
      return l.allow_learner_bodies ? l.max_small_body_bytes : 0;
    case wire::Envelope::kWelcomeFieldNumber:
    case wire::Envelope::kWeightsFieldNumber:
    case wire::Envelope::kTaskFieldNumber:
    case wire::Envelope::kEvalJobResultFieldNumber:
      return l.allow_learner_bodies ? l.max_message_bytes : 0;
    default:
      return l.max_message_bytes;
  }
}

// The counts of one message instance.
struct Node {
  explicit Node(const Descriptor* t) : type(t), counts(t->field_count(), 0) {}
  const Descriptor* type;
  std::vector<int64_t> counts;                // by field index
  std::vector<std::unique_ptr<Node>> merged;  // singular message fields, by field index
  int unknown = 0;
};

class Scanner {
 public:
  Scanner(const void* data, size_t size, const WireLimits& limits)
      : in_(static_cast<const uint8_t*>(data), static_cast<int>(size)), limits_(limits) {}

  Status Run() {
    Node root(wire::Envelope::descriptor());
    return Scan(root, 0);
  }

 private:
  static Status Bad(const std::string& what) {
    return Status::InvalidArgument("wire bounds: " + what);
  }
  static std::string Name(const FieldDescriptor* f) {
    return f->containing_type()->name() + "." + f->name();
  }

  Status Count(Node& node, const FieldDescriptor* f, int64_t n) {
    int64_t& count = node.counts[f->index()];
    count += n;
    const int64_t max = MaxCount(RuleFor(f), limits_);
    if (count > max) return Bad(Name(f) + " has more than " + std::to_string(max) + " entries");
    return Status::Ok();
  }

  // Reads a length prefix and checks that many bytes remain.
  bool ReadLength(uint32_t* length) {
    if (!in_.ReadVarint32(length)) return false;
    const int left = in_.BytesUntilLimit();
    return left < 0 || *length <= static_cast<uint32_t>(left);
  }

  Status SkipUnknown(Node& node, uint32_t tag) {
    if (++node.unknown > limits_.max_unknown_fields)
      return Bad(node.type->name() + " has more than " +
                 std::to_string(limits_.max_unknown_fields) + " unknown fields");
    switch (WireFormatLite::GetTagWireType(tag)) {
      case WireFormatLite::WIRETYPE_VARINT: {
        uint64_t ignored;
        return in_.ReadVarint64(&ignored) ? Status::Ok() : Bad("truncated varint");
      }
      case WireFormatLite::WIRETYPE_FIXED64:
        return in_.Skip(8) ? Status::Ok() : Bad("truncated field");
      case WireFormatLite::WIRETYPE_FIXED32:
        return in_.Skip(4) ? Status::Ok() : Bad("truncated field");
      case WireFormatLite::WIRETYPE_LENGTH_DELIMITED: {
        uint32_t length;
        if (!ReadLength(&length)) return Bad("truncated length-delimited field");
        if (length > limits_.max_string_bytes)
          return Bad("an unknown field of " + node.type->name() + " is longer than " +
                     std::to_string(limits_.max_string_bytes) + " bytes");
        return in_.Skip(static_cast<int>(length)) ? Status::Ok() : Bad("truncated field");
      }
      default:
        return Bad("groups are not part of the protocol");
    }
  }

  // A packed run of `f`: the number of elements it holds, or -1 when malformed.
  int64_t PackedCount(const FieldDescriptor* f, uint32_t length) {
    const auto wire_type = WireFormat::WireTypeForFieldType(f->type());
    if (wire_type == WireFormatLite::WIRETYPE_FIXED32) return length % 4 ? -1 : length / 4;
    if (wire_type == WireFormatLite::WIRETYPE_FIXED64) return length % 8 ? -1 : length / 8;
    // Varints: one element ends at each byte without the continuation bit.
    const void* data = nullptr;
    int available = 0;
    if (!in_.GetDirectBufferPointer(&data, &available) || available < static_cast<int>(length))
      return length == 0 ? 0 : -1;
    const auto* bytes = static_cast<const uint8_t*>(data);
    int64_t ends = 0;
    for (uint32_t i = 0; i < length; ++i) ends += bytes[i] < 0x80;
    if (length > 0 && bytes[length - 1] >= 0x80) return -1;
    return ends;
  }

  Status Scan(Node& node, int depth) {
    if (depth > kMaxDepth) return Bad("messages nested too deep");
    for (;;) {
      const uint32_t tag = in_.ReadTag();
      if (tag == 0) {
        // The end of this message's bytes, or malformed data where a tag should be.
        if (in_.BytesUntilLimit() > 0 || (depth == 0 && !in_.ExpectAtEnd()))
          return Bad("malformed wire data in " + node.type->name());
        return Status::Ok();
      }
      const FieldDescriptor* f =
          node.type->FindFieldByNumber(static_cast<int>(WireFormatLite::GetTagFieldNumber(tag)));
      const auto wire_type = WireFormatLite::GetTagWireType(tag);
      if (f == nullptr) {
        if (Status s = SkipUnknown(node, tag); !s.ok()) return s;
        continue;
      }
      const auto expected = WireFormat::WireTypeForFieldType(f->type());
      const bool packed = f->is_repeated() && f->is_packable() &&
                          wire_type == WireFormatLite::WIRETYPE_LENGTH_DELIMITED;
      if (wire_type != expected && !packed) {  // protobuf keeps it as an unknown field
        if (Status s = SkipUnknown(node, tag); !s.ok()) return s;
        continue;
      }
      if (Status s = Field(node, f, wire_type, packed, depth); !s.ok()) return s;
    }
  }

  Status Field(Node& node, const FieldDescriptor* f, WireFormatLite::WireType wire_type,
               bool packed, int depth) {
    if (packed) {
      uint32_t length;
      if (!ReadLength(&length)) return Bad("truncated packed " + Name(f));
      const int64_t n = PackedCount(f, length);
      if (n < 0) return Bad("malformed packed " + Name(f));
      if (Status s = Count(node, f, n); !s.ok()) return s;
      return in_.Skip(static_cast<int>(length)) ? Status::Ok() : Bad("truncated " + Name(f));
    }
    if (f->is_repeated())
      if (Status s = Count(node, f, 1); !s.ok()) return s;
    switch (wire_type) {
      case WireFormatLite::WIRETYPE_VARINT: {
        uint64_t ignored;
        return in_.ReadVarint64(&ignored) ? Status::Ok() : Bad("truncated " + Name(f));
      }
      case WireFormatLite::WIRETYPE_FIXED64:
        return in_.Skip(8) ? Status::Ok() : Bad("truncated " + Name(f));
      case WireFormatLite::WIRETYPE_FIXED32:
        return in_.Skip(4) ? Status::Ok() : Bad("truncated " + Name(f));
      case WireFormatLite::WIRETYPE_LENGTH_DELIMITED:
        break;
      default:
        return Bad("groups are not part of the protocol");
    }
    uint32_t length;
    if (!ReadLength(&length)) return Bad("truncated " + Name(f));
    if (f->containing_type() == wire::Envelope::descriptor() && f->containing_oneof() != nullptr) {
      const size_t max = MaxBodyBytes(f, limits_);
      if (max == 0) return Bad("a " + f->name() + " body is never sent to this side");
      if (length > max)
        return Bad("a " + f->name() + " body of " + std::to_string(length) +
                   " bytes exceeds its limit of " + std::to_string(max));
    }
    if (f->type() == FieldDescriptor::TYPE_BYTES) {
      // The rollout's flag arrays: one byte per step.
      if (length > static_cast<uint64_t>(limits_.max_rollout_steps()))
        return Bad(Name(f) + " is longer than " + std::to_string(limits_.max_rollout_steps()));
      return in_.Skip(static_cast<int>(length)) ? Status::Ok() : Bad("truncated " + Name(f));
    }
    if (f->type() == FieldDescriptor::TYPE_STRING) {
      if (length > limits_.max_string_bytes)
        return Bad(Name(f) + " is longer than " + std::to_string(limits_.max_string_bytes) +
                   " bytes");
      return in_.Skip(static_cast<int>(length)) ? Status::Ok() : Bad("truncated " + Name(f));
    }
    // A message: scan it inside its length. A repeated element has counts of its own; a
    // singular one merges with earlier occurrences, as protobuf parses it.
    const auto limit = in_.PushLimit(static_cast<int>(length));
    Status status;
    if (f->is_repeated()) {
      Node element(f->message_type());
      status = Scan(element, depth + 1);
    } else {
      auto& merged = node.merged;
      if (merged.empty()) merged.resize(node.type->field_count());
      if (!merged[f->index()]) merged[f->index()] = std::make_unique<Node>(f->message_type());
      status = Scan(*merged[f->index()], depth + 1);
    }
    in_.PopLimit(limit);
    return status;
  }

  CodedInputStream in_;
  const WireLimits& limits_;
};

}  // namespace

Status CheckEnvelopeBounds(const void* data, size_t size, const WireLimits& limits) {
  if (size > limits.max_message_bytes)
    return Status::InvalidArgument("message of " + std::to_string(size) +
                                   " bytes exceeds the limit of " +
                                   std::to_string(limits.max_message_bytes));
  if (size > static_cast<size_t>(std::numeric_limits<int>::max()))
    return Status::InvalidArgument("message too large to parse");
  Scanner scanner(data, size, limits);
  return scanner.Run();
}

}  // namespace dronerl
