#include "glb_animation.h"

#include <algorithm>
#include <cstring>

#include <tiny_gltf.h>

namespace sample {

namespace {

// Float elements of an accessor; false unless it is tightly packed FLOAT data in range.
bool read_floats(const tinygltf::Model& m, int index, int components, std::vector<float>& out) {
  if (index < 0 || index >= static_cast<int>(m.accessors.size())) return false;
  const tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(index)];
  if (a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT || a.bufferView < 0 ||
      tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type)) != components) {
    return false;
  }
  const tinygltf::BufferView& v = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
  if (v.byteStride != 0 && v.byteStride != sizeof(float) * static_cast<std::size_t>(components))
    return false;
  const std::vector<unsigned char>& data = m.buffers[static_cast<std::size_t>(v.buffer)].data;
  out.resize(a.count * static_cast<std::size_t>(components));
  const std::size_t start = v.byteOffset + a.byteOffset;
  if (start + out.size() * sizeof(float) > data.size()) return false;
  std::memcpy(out.data(), data.data() + start, out.size() * sizeof(float));
  return true;
}

// "direct sudden" from the animation extras' winning elements (neutral ones left out).
std::string effort_summary(const tinygltf::Value& extras) {
  const tinygltf::Value& elements = extras.Get("labanseg").Get("elements");
  if (!elements.IsObject()) return "";
  std::string text;
  for (const char* factor : {"space", "time", "weight", "flow"}) {
    const tinygltf::Value& e = elements.Get(factor);
    if (!e.IsString() || e.Get<std::string>() == "neutral") continue;
    text += (text.empty() ? "" : " ") + e.Get<std::string>();
  }
  return text.empty() ? "neutral" : text;
}

}  // namespace

bool GlbAnimation::load(const std::string& path, std::string& error) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model m;
  std::string warning;
  if (!loader.LoadBinaryFromFile(&m, &error, &warning, path)) {
    if (error.empty()) error = "cannot read " + path;
    return false;
  }
  if (m.skins.empty() || m.scenes.empty()) {
    error = path + ": no skin or scene (not a labanseg export)";
    return false;
  }
  const std::size_t n = m.nodes.size();
  names_.resize(n);
  rest_.resize(n);
  parent_.assign(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    const tinygltf::Node& node = m.nodes[i];
    names_[i] = node.name;
    if (!node.scale.empty() || !node.matrix.empty()) {
      error = path + ": node '" + node.name + "' has a scale or matrix";
      return false;
    }
    if (node.translation.size() == 3) {
      rest_[i].translation = {node.translation[0], node.translation[1], node.translation[2]};
    }
    if (node.rotation.size() == 4) {
      rest_[i].rotation =
          Eigen::Quaterniond(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2])
              .normalized();
    }
    for (int c : node.children) {
      if (c < 0 || static_cast<std::size_t>(c) >= n || parent_[static_cast<std::size_t>(c)] >= 0) {
        error = path + ": the node tree is malformed";
        return false;
      }
      parent_[static_cast<std::size_t>(c)] = static_cast<int>(i);
    }
  }
  // Parents before children: breadth first from the scene roots.
  order_.assign(m.scenes[0].nodes.begin(), m.scenes[0].nodes.end());
  for (std::size_t k = 0; k < order_.size() && order_.size() <= n; ++k) {
    const auto& children = m.nodes[static_cast<std::size_t>(order_[k])].children;
    order_.insert(order_.end(), children.begin(), children.end());
  }
  joints_ = m.skins[0].joints;

  for (const tinygltf::Animation& a : m.animations) {
    Clip clip;
    clip.name = a.name;
    clip.effort = effort_summary(a.extras);
    for (const tinygltf::AnimationChannel& c : a.channels) {
      if (c.sampler < 0 || c.sampler >= static_cast<int>(a.samplers.size()) || c.target_node < 0 ||
          c.target_node >= static_cast<int>(n)) {
        error = path + ": animation '" + a.name + "' has a channel without a sampler or node";
        return false;
      }
      const tinygltf::AnimationSampler& s = a.samplers[static_cast<std::size_t>(c.sampler)];
      Channel channel;
      channel.node = c.target_node;
      channel.rotation = c.target_path == "rotation";
      if (s.interpolation != "LINEAR" || (!channel.rotation && c.target_path != "translation") ||
          !read_floats(m, s.input, 1, channel.times) ||
          !read_floats(m, s.output, channel.rotation ? 4 : 3, channel.values) ||
          channel.times.empty() ||
          channel.values.size() != channel.times.size() * (channel.rotation ? 4u : 3u)) {
        error = path + ": animation '" + a.name + "' has a channel this sample does not read";
        return false;
      }
      clip.duration_s = std::max(clip.duration_s, static_cast<double>(channel.times.back()));
      clip.channels.push_back(std::move(channel));
    }
    clips_.push_back(std::move(clip));
  }

  // The state machine in the scene's extras.
  const tinygltf::Value& sm = m.scenes[0].extras.Get("labanseg").Get("state_machine");
  // (tinygltf 2.7 reads an empty array as null: no "transitions" means none.)
  if (!sm.IsObject() || !sm.Get("states").IsArray()) {
    error = path + ": the scene has no labanseg.state_machine in its extras";
    return false;
  }
  const auto state_index = [&](const tinygltf::Value& name) {
    if (!name.IsString()) return -1;
    const auto it =
        std::find(machine_.states.begin(), machine_.states.end(), name.Get<std::string>());
    return it == machine_.states.end() ? -1 : static_cast<int>(it - machine_.states.begin());
  };
  for (std::size_t s = 0; s < sm.Get("states").ArrayLen(); ++s) {
    const tinygltf::Value& state = sm.Get("states").Get(static_cast<int>(s));
    const int clip = state.Get("clip").IsNumber() ? state.Get("clip").GetNumberAsInt() : -1;
    if (!state.Get("name").IsString() || clip < 0 || clip >= static_cast<int>(clips_.size())) {
      error = path + ": state " + std::to_string(s + 1) + " has no name or no valid clip";
      return false;
    }
    // Variations (motion types): optional; a state without them plays its clip.
    std::vector<int> variations;
    const tinygltf::Value& listed = state.Get("variations");
    for (std::size_t v = 0; listed.IsArray() && v < listed.ArrayLen(); ++v) {
      const tinygltf::Value& index = listed.Get(static_cast<int>(v));
      const int c = index.IsNumber() ? index.GetNumberAsInt() : -1;
      if (c < 0 || c >= static_cast<int>(clips_.size())) {
        error = path + ": state " + std::to_string(s + 1) + " lists a variation that is not a clip";
        return false;
      }
      variations.push_back(c);
    }
    if (variations.empty()) variations.push_back(clip);
    const std::string order = state.Get("order").IsString() ? state.Get("order").Get<std::string>() : "sequence";
    if (order != "sequence" && order != "random") {
      error = path + ": state " + std::to_string(s + 1) + " has order '" + order + "' (expected sequence or random)";
      return false;
    }
    machine_.states.push_back(state.Get("name").Get<std::string>());
    machine_.state_clip.push_back(clip);
    machine_.state_variations.push_back(std::move(variations));
    machine_.state_random.push_back(order == "random");
  }
  for (std::size_t t = 0; t < sm.Get("transitions").ArrayLen(); ++t) {
    const tinygltf::Value& tr = sm.Get("transitions").Get(static_cast<int>(t));
    Transition transition;
    transition.from = state_index(tr.Get("from"));
    transition.to = state_index(tr.Get("to"));
    const tinygltf::Value& condition = tr.Get("condition");
    if (condition.Get("kind").IsString())
      transition.kind = condition.Get("kind").Get<std::string>();
    if (condition.Get("value").IsString())
      transition.value = condition.Get("value").Get<std::string>();
    if (transition.from < 0 || transition.to < 0 || transition.kind.empty()) {
      error =
          path + ": transition " + std::to_string(t + 1) + " names no valid states or condition";
      return false;
    }
    machine_.transitions.push_back(transition);
  }
  machine_.initial = state_index(sm.Get("initial"));
  if (machine_.initial < 0) {
    error = path + ": the state machine's initial state does not exist";
    return false;
  }
  return true;
}

void GlbAnimation::sample(int clip, double time_s, std::vector<Eigen::Vector3d>& world) const {
  std::vector<NodeTrs> local = rest_;
  for (const Channel& c : clips_[static_cast<std::size_t>(clip)].channels) {
    // Key interval [i, i + 1] holding time_s, clamped at both ends.
    std::size_t i = 0;
    double alpha = 0.0;
    if (time_s >= c.times.back()) {
      i = c.times.size() - 1;
    } else if (time_s > c.times.front()) {
      i = static_cast<std::size_t>(std::upper_bound(c.times.begin(), c.times.end(), time_s) -
                                   c.times.begin()) -
          1;
      alpha = (time_s - c.times[i]) / (c.times[i + 1] - c.times[i]);
    }
    const std::size_t j = std::min(i + 1, c.times.size() - 1);
    NodeTrs& trs = local[static_cast<std::size_t>(c.node)];
    if (c.rotation) {
      const float* a = &c.values[i * 4];
      const float* b = &c.values[j * 4];
      trs.rotation = Eigen::Quaterniond(a[3], a[0], a[1], a[2])
                         .normalized()
                         .slerp(alpha, Eigen::Quaterniond(b[3], b[0], b[1], b[2]).normalized());
    } else {
      const Eigen::Vector3d a(c.values[i * 3], c.values[i * 3 + 1], c.values[i * 3 + 2]);
      const Eigen::Vector3d b(c.values[j * 3], c.values[j * 3 + 1], c.values[j * 3 + 2]);
      trs.translation = a + alpha * (b - a);
    }
  }
  world.assign(rest_.size(), Eigen::Vector3d::Zero());
  std::vector<Eigen::Quaterniond> rotation(rest_.size(), Eigen::Quaterniond::Identity());
  for (int node : order_) {
    const auto k = static_cast<std::size_t>(node);
    const int p = parent_[k];
    if (p < 0) {
      world[k] = local[k].translation;
      rotation[k] = local[k].rotation;
    } else {
      world[k] = world[static_cast<std::size_t>(p)] +
                 rotation[static_cast<std::size_t>(p)] * local[k].translation;
      rotation[k] = rotation[static_cast<std::size_t>(p)] * local[k].rotation;
    }
  }
}

}  // namespace sample
