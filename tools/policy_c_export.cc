// ExportPolicyC: the constants as C99 hex-float literals (exact), one function per layer kind.
#include "tools/policy_c_export.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "common/nn/mlp.h"

namespace dronerl {
namespace {

// %a prints the float's exact value; the f suffix keeps the literal a float.
std::string FloatLiteral(float v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%af", static_cast<double>(v));
  return buf;
}

void Array(std::ostringstream& out, const char* name, const float* v, size_t n) {
  out << "static const float " << name << "[" << n << "] = {";
  for (size_t i = 0; i < n; ++i) {
    if (i % 6 == 0) out << "\n   ";
    out << " " << FloatLiteral(v[i]) << (i + 1 < n ? "," : "");
  }
  out << "\n};\n";
}

// Eigen's generic_fast_tanh_float as common/nn/affine_rows.cc writes it.
constexpr const char* kTanh =
    R"(/* tanh as the C++ inference computes it: Eigen's fast float tanh (odd/even minimax
   polynomials), clamped at +-7.9 where the float result is +-1 anyway, and x itself near 0. */
static float dronerl_tanh(float v) {
  const float clamp = 7.90531110763549805f;
  const float x = v < -clamp ? -clamp : (clamp < v ? clamp : v);
  const float x2 = x * x;
  float p = x2 * -2.76076847742355e-16f + 2.00018790482477e-13f;
  float q;
  p = x2 * p + -8.60467152213735e-11f;
  p = x2 * p + 5.12229709037114e-08f;
  p = x2 * p + 1.48572235717979e-05f;
  p = x2 * p + 6.37261928875436e-04f;
  p = x2 * p + 4.89352455891786e-03f;
  p = x * p;
  q = x2 * 1.19825839466702e-06f + 1.18534705686654e-04f;
  q = x2 * q + 2.26843463243900e-03f;
  q = x2 * q + 4.89352518554385e-03f;
  return fabsf(v) < 0.0004f ? v : p / q;
}
)";

// y[j] = b[j] + x[0] w[0][j] + x[1] w[1][j] + ..., added left to right (affine_rows.h).
constexpr const char* kAffine =
    R"(/* y = x W + b, W [in][out] row-major; each output summed from its bias, left to right. */
static void dronerl_affine(const float *x, int in, const float *w, const float *b, int out,
                           float *y) {
  int j, k;
  for (j = 0; j < out; ++j) {
    float acc = b[j];
    for (k = 0; k < in; ++k) acc += x[k] * w[k * out + j];
    y[j] = acc;
  }
}
)";

// The normaliser's constants and the loop that applies it from obs into a[].
void Normaliser(const PolicySnapshot& policy, int obs, std::ostringstream& c) {
  std::vector<float> offset(obs), scale(obs);
  for (int i = 0; i < obs; ++i) {
    // RunningNorm's cached float offset and scale, computed as it computes them.
    offset[i] = static_cast<float>(policy.norm.mean()[i]);
    scale[i] = static_cast<float>(1.0 / std::sqrt(policy.norm.var()[i] + RunningNorm::kVarEpsilon));
  }
  c << "/* The observation normaliser: clamp((raw - offset) * scale, -clip, clip). */\n";
  Array(c, "kNormOffset", offset.data(), obs);
  Array(c, "kNormScale", scale.data(), obs);
  c << "static const float kNormClip = " << FloatLiteral(static_cast<float>(policy.norm.clip()))
    << ";\n\n";
}

void NormaliseInto(bool norm, std::ostringstream& c) {
  if (norm) {
    c << "  for (i = 0; i < DRONERL_OBS_SIZE; ++i) {\n"
      << "    const float v = (obs[i] - kNormOffset[i]) * kNormScale[i];\n"
      << "    a[i] = v < -kNormClip ? -kNormClip : (kNormClip < v ? kNormClip : v);\n  }\n";
  } else {
    c << "  for (i = 0; i < DRONERL_OBS_SIZE; ++i) a[i] = obs[i];\n";
  }
}

// The check every entry point makes first: a NaN or infinite observation is an error, not an
// action.
constexpr const char* kObsFinite =
    "/* 0 when every observation float is finite, else -1. */\n"
    "static int dronerl_obs_finite(const float *obs) {\n  int i;\n"
    "  for (i = 0; i < DRONERL_OBS_SIZE; ++i)\n    if (!isfinite(obs[i])) return -1;\n"
    "  return 0;\n}\n\n";

// The header's first lines, either kind: where it came from, the network, `about` (the
// kind's own lines), and what the C needs.
void HeaderIntro(std::ostringstream& h, const PolicySnapshot& policy, const std::string& origin,
                 int obs, const char* about) {
  const NetworkShape& shape = policy.net.shape();
  h << "/* dronerl policy, exported by `dronerl export --format c` from " << origin << ".\n"
    << " * Network: " << shape.ToString() << ", policy version " << policy.version << ".\n"
    << about
    << " * C99, float only, no allocation, nothing beyond <math.h>; observation normaliser\n"
    << " * folded in (pass raw observations, in the order of dronerl's docs/task.md"
    << (obs != shape.obs_size ? ", the first " + std::to_string(obs) + " floats only" : "")
    << ").\n";
}

// The greedy step's body, either kind: `logits_call` fills logits, the first largest wins.
std::string GreedyBody(const std::string& logits_call) {
  return "  float logits[DRONERL_ACTION_COUNT];\n  int best = 0, i;\n  if (" + logits_call +
         " != 0) return -1;\n"
         "  for (i = 1; i < DRONERL_ACTION_COUNT; ++i)\n"
         "    if (logits[i] > logits[best]) best = i; /* the first largest, as the C++ */\n"
         "  return best;\n}\n";
}

constexpr const char* kExternCOpen = "#ifdef __cplusplus\nextern \"C\" {\n#endif\n\n";
constexpr const char* kHeaderClose =
    "#ifdef __cplusplus\n}\n#endif\n\n#endif /* DRONERL_POLICY_H */\n";

// The source's first lines, either kind: its origin, its includes, the folded normaliser.
void SourceIntro(std::ostringstream& c, const PolicySnapshot& policy, const std::string& origin,
                 int obs) {
  c << "/* dronerl policy (" << policy.net.shape().ToString() << "), from " << origin
    << ": see policy.h. Generated; do not edit. */\n"
    << "#include \"policy.h\"\n\n#include <math.h>\n\n";
  if (policy.norm.enabled()) Normaliser(policy, obs, c);
}

constexpr const char* kExactness =
    " * Bit-exact with the C++ policy under IEEE single precision without fused\n"
    " * multiply-add contraction (-ffp-contract=off; ISO C modes such as -std=c99 default\n"
    " * to it in GCC) and without x87 excess precision (FLT_EVAL_METHOD 0). */\n";

// A recurrent actor (common/nn/recurrent_net.h): the encoder's activated layers, the GRU step
// exactly as Gru::StepRows computes it, the linear head; the state is the caller's.
ExportedC ExportRecurrentC(const PolicySnapshot& policy, const std::string& origin) {
  const NetworkShape& shape = policy.net.shape();
  const auto params = policy.net.params();
  const bool tanh = shape.activation == Activation::kTanh;
  const int obs = shape.actor_input(), actions = shape.action_count, n = shape.recurrent_size;
  const int gates = 3 * n;
  // The actor's layout: encoder layers, then Wi bi Wh bh, then the head (policy.proto).
  std::vector<std::pair<int, int>> encoder;  // (in, out) of each encoder layer
  int in = obs;
  for (int width : shape.hidden) {
    encoder.emplace_back(in, width);
    in = width;
  }
  const int core_in = in;
  long long weights = 0, macs = 0, activations = 0;
  for (const auto& [i, o] : encoder) {
    weights += static_cast<long long>(i) * o + o;
    macs += static_cast<long long>(i) * o;
    activations += o;
  }
  weights += static_cast<long long>(core_in + n + 2) * gates + static_cast<long long>(n) * actions +
             actions;
  macs += static_cast<long long>(core_in + n) * gates + static_cast<long long>(n) * actions;
  int widest = obs;
  for (const auto& layer : encoder) widest = std::max(widest, layer.second);
  const bool norm = policy.norm.enabled();
  ExportedC e;
  e.const_bytes = 4 * (weights + (norm ? 2 * obs + 1 : 0));
  // As the feed-forward count, plus the gates: 3N tanh and about 10 flops per state float.
  e.flops_per_decision =
      2 * macs + (activations + gates) * 23 + 10LL * n + (norm ? 4 * obs : 0) + (actions - 1);

  std::ostringstream h;
  HeaderIntro(h, policy, origin, obs,
              " * A recurrent policy: it keeps DRONERL_STATE_SIZE floats of state between "
              "decisions,\n * in memory the caller owns; dronerl_policy_reset zeroes it when a "
              "flight starts.\n");
  h << " * Flash: " << e.const_bytes << " bytes of constant data (weights, biases, normaliser)\n"
    << " *   plus the code (about 2 KB at -O2). Stack: " << (2 * widest + 2 * gates) * 4
    << " bytes; state: " << n * 4 << " bytes.\n"
    << " * Per decision: " << e.flops_per_decision << " flops (" << macs << " multiply-adds).\n"
    << kExactness << "#ifndef DRONERL_POLICY_H\n#define DRONERL_POLICY_H\n\n"
    << "#define DRONERL_OBS_SIZE " << obs << "\n#define DRONERL_ACTION_COUNT " << actions
    << "\n#define DRONERL_STATE_SIZE " << n << "\n#define DRONERL_POLICY_CONST_BYTES "
    << e.const_bytes << "\n#define DRONERL_POLICY_FLOPS " << e.flops_per_decision << "\n\n"
    << kExternCOpen << "/* Zeroes the state: call it when a flight (an episode) starts. */\n"
    << "void dronerl_policy_reset(float state[DRONERL_STATE_SIZE]);\n\n"
    << "/* The greedy action (0 .. DRONERL_ACTION_COUNT-1) for a raw observation; moves the\n"
    << "   state on to the next decision. -1, and the state untouched, when an observation\n"
    << "   float is NaN or infinite. */\n"
    << "int dronerl_policy_step(float state[DRONERL_STATE_SIZE], "
       "const float obs[DRONERL_OBS_SIZE]);\n\n"
    << "/* The actor's logits[DRONERL_ACTION_COUNT] for a raw obs[DRONERL_OBS_SIZE]; moves the\n"
    << "   state on as dronerl_policy_step does. 0, or -1 with the logits and the state\n"
    << "   untouched when an observation float is NaN or infinite. */\n"
    << "int dronerl_policy_logits(float *state, const float *obs, float *logits);\n\n"
    << kHeaderClose;

  std::ostringstream c;
  SourceIntro(c, policy, origin, obs);
  size_t at = 0;
  for (size_t l = 0; l < encoder.size(); ++l) {
    const auto [i, o] = encoder[l];
    c << "/* Encoder layer " << l << ": " << i << " -> " << o << ". */\n";
    Array(c, ("kW" + std::to_string(l)).c_str(), params.data() + at, static_cast<size_t>(i) * o);
    at += static_cast<size_t>(i) * o;
    Array(c, ("kB" + std::to_string(l)).c_str(), params.data() + at, o);
    at += o;
    c << "\n";
  }
  c << "/* GRU core: " << core_in << " -> " << n << ", gates r, z, n. */\n";
  Array(c, "kWi", params.data() + at, static_cast<size_t>(core_in) * gates);
  at += static_cast<size_t>(core_in) * gates;
  Array(c, "kBi", params.data() + at, gates);
  at += gates;
  Array(c, "kWh", params.data() + at, static_cast<size_t>(n) * gates);
  at += static_cast<size_t>(n) * gates;
  Array(c, "kBh", params.data() + at, gates);
  at += gates;
  c << "\n/* Head: " << n << " -> " << actions << ". */\n";
  Array(c, "kWo", params.data() + at, static_cast<size_t>(n) * actions);
  at += static_cast<size_t>(n) * actions;
  Array(c, "kBo", params.data() + at, actions);
  at += actions;
  if (at != policy.net.actor_param_count())
    throw std::logic_error("ExportRecurrentC: the actor's layout does not add up");
  c << "\n" << kAffine << "\n" << kTanh << "\n";
  c << "void dronerl_policy_reset(float state[DRONERL_STATE_SIZE]) {\n"
    << "  int i;\n  for (i = 0; i < DRONERL_STATE_SIZE; ++i) state[i] = 0.0f;\n}\n\n"
    << kObsFinite << "int dronerl_policy_logits(float *state, const float *obs, float *logits) {\n"
    << "  float a[" << widest << "], b[" << widest << "], gi[" << gates << "], gh[" << gates
    << "];\n  int i;\n"
    << "  if (dronerl_obs_finite(obs) != 0) return -1;\n";
  NormaliseInto(norm, c);
  const char* x = "a";
  for (size_t l = 0; l < encoder.size(); ++l) {
    const auto [i, o] = encoder[l];
    const char* out = l % 2 == 0 ? "b" : "a";
    c << "  dronerl_affine(" << x << ", " << i << ", kW" << l << ", kB" << l << ", " << o << ", "
      << out << ");\n"
      << "  for (i = 0; i < " << o << "; ++i) " << out << "[i] = "
      << (tanh ? std::string("dronerl_tanh(") + out + "[i])"
               : std::string(out) + "[i] > 0.0f ? " + out + "[i] : 0.0f")
      << ";\n";
    x = out;
  }
  c << "  dronerl_affine(" << x << ", " << core_in << ", kWi, kBi, " << gates << ", gi);\n"
    << "  dronerl_affine(state, " << n << ", kWh, kBh, " << gates << ", gh);\n"
    << "  /* r and z: sigmoid(v) = (1 + tanh(v / 2)) / 2; then n; then h' = (1 - z) n + z h. */\n"
    << "  for (i = 0; i < " << 2 * n << "; ++i) gi[i] = dronerl_tanh(0.5f * (gi[i] + gh[i]));\n"
    << "  for (i = 0; i < " << n << "; ++i) {\n"
    << "    const float r = 0.5f * (gi[i] + 1.0f);\n"
    << "    gh[i] = dronerl_tanh(gi[" << 2 * n << " + i] + r * gh[" << 2 * n << " + i]);\n  }\n"
    << "  for (i = 0; i < " << n << "; ++i) {\n"
    << "    const float z = 0.5f * (gi[" << n << " + i] + 1.0f);\n"
    << "    state[i] = (1.0f - z) * gh[i] + z * state[i];\n  }\n"
    << "  dronerl_affine(state, " << n << ", kWo, kBo, " << actions << ", logits);\n"
    << "  return 0;\n}\n\n"
    << "int dronerl_policy_step(float state[DRONERL_STATE_SIZE], "
       "const float obs[DRONERL_OBS_SIZE]) {\n"
    << GreedyBody("dronerl_policy_logits(state, obs, logits)");
  e.header = h.str();
  e.source = c.str();
  return e;
}

}  // namespace

ExportedC ExportPolicyC(const PolicySnapshot& policy, const std::string& origin) {
  if (policy.net.shape().recurrent()) return ExportRecurrentC(policy, origin);
  const NetworkShape& shape = policy.net.shape();
  const Mlp& actor = policy.net.actor();
  const auto params = policy.net.params();
  const bool tanh = shape.activation == Activation::kTanh;
  const auto& layers = actor.layers();
  // What flies reads only the actor's floats: the first actor_input() of the observation (a
  // critic-only depth grid is not needed on the drone).
  const int obs = shape.actor_input(), actions = shape.action_count;

  int widest = obs;
  long long weights = 0, macs = 0, activations = 0;
  for (size_t l = 0; l < layers.size(); ++l) {
    widest = std::max(widest, layers[l].out);
    weights += static_cast<long long>(layers[l].in) * layers[l].out + layers[l].out;
    macs += static_cast<long long>(layers[l].in) * layers[l].out;
    if (l + 1 < layers.size()) activations += layers[l].out;
  }
  const bool norm = policy.norm.enabled();
  ExportedC e;
  e.const_bytes = 4 * (weights + (norm ? 2 * obs + 1 : 0));
  // A multiply and an add per weight; ~23 per tanh (13 polynomial multiply-adds, a divide,
  // clamps), 1 per relu; 4 per normalised input; a compare per action.
  e.flops_per_decision =
      2 * macs + activations * (tanh ? 23 : 1) + (norm ? 4 * obs : 0) + (actions - 1);

  std::ostringstream h;
  HeaderIntro(h, policy, origin, obs, "");
  h << " * Flash: " << e.const_bytes << " bytes of constant data (weights, biases, normaliser)\n"
    << " *   plus the code (about 1 KB at -O2). Stack: " << 2 * widest * 4 + obs * 4 << " bytes.\n"
    << " * Per decision: " << e.flops_per_decision << " flops (" << macs << " multiply-adds, "
    << activations << (tanh ? " tanh" : " relu") << ").\n"
    << kExactness << "#ifndef DRONERL_POLICY_H\n#define DRONERL_POLICY_H\n\n"
    << "#define DRONERL_OBS_SIZE " << obs << "\n#define DRONERL_ACTION_COUNT " << actions
    << "\n#define DRONERL_POLICY_CONST_BYTES " << e.const_bytes << "\n#define DRONERL_POLICY_FLOPS "
    << e.flops_per_decision << "\n\n"
    << kExternCOpen
    << "/* The greedy action (0 .. DRONERL_ACTION_COUNT-1) for a raw observation, or -1 when\n"
    << " * an observation float is NaN or infinite (no action is chosen for it). */\n"
    << "int dronerl_policy_act(const float obs[DRONERL_OBS_SIZE]);\n\n"
    << "/* The actor's logits[DRONERL_ACTION_COUNT] for a raw obs[DRONERL_OBS_SIZE]: returns 0,\n"
    << " * or -1 with logits untouched when an observation float is NaN or infinite. */\n"
    << "int dronerl_policy_logits(const float *obs, float *logits);\n\n"
    << kHeaderClose;

  std::ostringstream c;
  SourceIntro(c, policy, origin, obs);
  for (size_t l = 0; l < layers.size(); ++l) {
    const auto& layer = layers[l];
    c << "/* Layer " << l << ": " << layer.in << " -> " << layer.out << ". */\n";
    Array(c, ("kW" + std::to_string(l)).c_str(), params.data() + layer.weight_offset,
          static_cast<size_t>(layer.in) * layer.out);
    Array(c, ("kB" + std::to_string(l)).c_str(), params.data() + layer.bias_offset, layer.out);
    c << "\n";
  }
  c << kAffine << "\n";
  if (tanh) c << kTanh << "\n";
  c << kObsFinite << "int dronerl_policy_logits(const float *obs, float *logits) {\n"
    << "  float a[" << widest << "], b[" << widest << "];\n  int i;\n"
    << "  if (dronerl_obs_finite(obs) != 0) return -1;\n";
  NormaliseInto(norm, c);
  for (size_t l = 0; l < layers.size(); ++l) {
    const auto& layer = layers[l];
    const bool last = l + 1 == layers.size();
    const char* in = l % 2 == 0 ? "a" : "b";
    const char* out = last ? "logits" : (l % 2 == 0 ? "b" : "a");
    c << "  dronerl_affine(" << in << ", " << layer.in << ", kW" << l << ", kB" << l << ", "
      << layer.out << ", " << out << ");\n";
    if (!last)
      c << "  for (i = 0; i < " << layer.out << "; ++i) " << out << "[i] = "
        << (tanh ? std::string("dronerl_tanh(") + out + "[i])"
                 : std::string(out) + "[i] > 0.0f ? " + out + "[i] : 0.0f")
        << ";\n";
  }
  c << "  return 0;\n}\n\n"
    << "int dronerl_policy_act(const float obs[DRONERL_OBS_SIZE]) {\n"
    << GreedyBody("dronerl_policy_logits(obs, logits)");
  e.header = h.str();
  e.source = c.str();
  return e;
}

}  // namespace dronerl
