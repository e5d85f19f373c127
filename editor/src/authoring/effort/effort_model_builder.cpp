#include "labanseg/authoring/effort/effort_model_builder.h"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "labanseg/authoring/io/input_error.h"
#include "labanseg/authoring/io/take_loader.h"

namespace labanseg {
namespace {

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int b = 0; b < 4; ++b) out.push_back(static_cast<std::uint8_t>(v >> (8 * b)));
}
void put_u64(std::vector<std::uint8_t>& out, std::uint64_t v) {
  put_u32(out, static_cast<std::uint32_t>(v));
  put_u32(out, static_cast<std::uint32_t>(v >> 32));
}
void put_f32(std::vector<std::uint8_t>& out, float v) {
  std::uint32_t bits;
  std::memcpy(&bits, &v, 4);
  put_u32(out, bits);
}
void put_floats(std::vector<std::uint8_t>& out, const std::vector<float>& v, std::size_t expected,
                const char* what) {
  if (v.size() != expected)
    throw std::invalid_argument(std::string("effort model: wrong size of ") + what);
  for (float x : v) put_f32(out, x);
}

std::vector<float> to_floats(const Eigen::MatrixXd& m) {  // row-major
  std::vector<float> out;
  out.reserve(static_cast<std::size_t>(m.size()));
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) out.push_back(static_cast<float>(m(r, c)));
  }
  return out;
}

}  // namespace

bool RawEffortModel::operator==(const RawEffortModel& o) const {
  auto same_nets = [](const std::vector<RawEffortNet>& a, const std::vector<RawEffortNet>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (a[i].inputs != b[i].inputs || a[i].hidden != b[i].hidden || a[i].w1 != b[i].w1 ||
          a[i].b1 != b[i].b1 || a[i].w2 != b[i].w2 || a[i].b2 != b[i].b2) {
        return false;
      }
    }
    return true;
  };
  if (bank_feature_count != o.bank_feature_count || bank_signature != o.bank_signature ||
      max_shift != o.max_shift || standardization != o.standardization ||
      description != o.description || input_features != o.input_features ||
      training_mean != o.training_mean || training_std != o.training_std) {
    return false;
  }
  for (int f = 0; f < kEffortFactorCount; ++f) {
    if (factor_inputs[f] != o.factor_inputs[f] || hidden[f] != o.hidden[f] ||
        !same_nets(nets[f], o.nets[f])) {
      return false;
    }
  }
  return true;
}

RawEffortModel build_raw_effort_model(const EffortTrainedModel& trained, int bank_feature_count,
                                      std::uint64_t bank_signature,
                                      const std::string& description) {
  RawEffortModel raw;
  raw.bank_feature_count = bank_feature_count;
  raw.bank_signature = bank_signature;
  raw.max_shift = trained.options.max_shift;
  raw.standardization = trained.scaling.per_group ? EffortStandardization::kPerGroup
                                                  : EffortStandardization::kTrainingSet;
  raw.description = description;
  const std::vector<int>& inputs = trained.selection.union_features;
  for (int feature : inputs) {
    raw.input_features.push_back(feature);
    raw.training_mean.push_back(static_cast<float>(trained.scaling.mean(feature)));
    raw.training_std.push_back(static_cast<float>(trained.scaling.std(feature)));
  }
  const int shifts = effort_shift_count(raw.max_shift);
  for (int f = 0; f < kEffortFactorCount; ++f) {
    const EffortFactorSelection& sel = trained.selection.factor[f];
    for (int feature : sel.features) {
      const auto it = std::lower_bound(inputs.begin(), inputs.end(), feature);
      raw.factor_inputs[f].push_back(static_cast<std::int32_t>(it - inputs.begin()));
    }
    raw.hidden[f] = sel.hidden;
    if (static_cast<int>(trained.nets[f].size()) != shifts) {
      throw std::invalid_argument("build_raw_effort_model: nets missing for some shifts");
    }
    Eigen::MatrixXd a;
    Eigen::VectorXd c;
    if (sel.pca) sel.pca_model.affine(a, c);
    for (int k = 0; k < shifts; ++k) {
      const MlpNet& net = trained.nets[f][static_cast<std::size_t>(k)].net;
      Eigen::MatrixXd w1 = net.w1;
      Eigen::VectorXd b1 = net.b1;
      if (sel.pca) {
        w1 = net.w1 * a.transpose();
        b1 = net.b1 + net.w1 * c;
      }
      RawEffortNet out;
      out.inputs = static_cast<int>(w1.cols());
      out.hidden = static_cast<int>(w1.rows());
      out.w1 = to_floats(w1);
      out.b1 = to_floats(b1.transpose());
      out.w2 = to_floats(net.w2);
      out.b2 = to_floats(net.b2.transpose());
      raw.nets[f].push_back(std::move(out));
    }
  }
  return raw;
}

std::vector<std::uint8_t> serialize_effort_model(const RawEffortModel& raw) {
  const std::size_t u = raw.input_features.size();
  if (raw.max_shift < 0 || raw.max_shift > kEffortModelMaxShift || u == 0 ||
      u > static_cast<std::size_t>(kEffortModelMaxInputs) ||
      raw.description.size() > kEffortModelMaxDescription || raw.bank_feature_count < 1) {
    throw std::invalid_argument("effort model: sizes beyond the format's limits");
  }
  std::vector<std::uint8_t> p;
  put_u32(p, static_cast<std::uint32_t>(raw.bank_feature_count));
  put_u64(p, raw.bank_signature);
  put_u32(p, static_cast<std::uint32_t>(raw.max_shift));
  put_u32(p, static_cast<std::uint32_t>(raw.standardization));
  put_u32(p, static_cast<std::uint32_t>(raw.description.size()));
  p.insert(p.end(), raw.description.begin(), raw.description.end());
  put_u32(p, static_cast<std::uint32_t>(u));
  for (std::int32_t i : raw.input_features) put_u32(p, static_cast<std::uint32_t>(i));
  put_floats(p, raw.training_mean, u, "training mean");
  put_floats(p, raw.training_std, u, "training std");
  const std::size_t shifts = static_cast<std::size_t>(effort_shift_count(raw.max_shift));
  for (int f = 0; f < kEffortFactorCount; ++f) {
    const std::size_t k = raw.factor_inputs[f].size();
    const int h = raw.hidden[f];
    if (k == 0 || h < 1 || h > kEffortModelMaxHidden || raw.nets[f].size() != shifts) {
      throw std::invalid_argument("effort model: factor sizes are inconsistent");
    }
    put_u32(p, static_cast<std::uint32_t>(k));
    for (std::int32_t i : raw.factor_inputs[f]) put_u32(p, static_cast<std::uint32_t>(i));
    put_u32(p, static_cast<std::uint32_t>(h));
    const std::size_t hs = static_cast<std::size_t>(h);
    for (const RawEffortNet& net : raw.nets[f]) {
      put_floats(p, net.w1, hs * k, "W1");
      put_floats(p, net.b1, hs, "b1");
      put_floats(p, net.w2, 3 * hs, "W2");
      put_floats(p, net.b2, 3, "b2");
    }
  }
  std::vector<std::uint8_t> out(kEffortModelMagic, kEffortModelMagic + sizeof(kEffortModelMagic));
  put_u32(out, kEffortModelFormatVersion);
  put_u32(out, static_cast<std::uint32_t>(kEffortModelHeaderSize));
  put_u64(out, p.size());
  put_u64(out, effort_model_checksum(Span<const std::uint8_t>(p.data(), p.size())));
  out.insert(out.end(), p.begin(), p.end());
  return out;
}

RawEffortModel raw_effort_model(const EffortModel& model) {
  RawEffortModel raw;
  raw.bank_feature_count = model.bank_feature_count();
  raw.bank_signature = model.bank_signature();
  raw.max_shift = model.max_shift();
  raw.standardization = model.standardization();
  raw.description = model.description();
  raw.input_features.assign(model.input_features().begin(), model.input_features().end());
  raw.training_mean.assign(model.training_mean().begin(), model.training_mean().end());
  raw.training_std.assign(model.training_std().begin(), model.training_std().end());
  for (int f = 0; f < kEffortFactorCount; ++f) {
    const EffortFactor factor = static_cast<EffortFactor>(f);
    raw.factor_inputs[f].assign(model.factor_inputs(factor).begin(),
                                model.factor_inputs(factor).end());
    raw.hidden[f] = model.hidden_count(factor);
    for (int k = 0; k < model.shift_count(); ++k) {
      const EffortNetView v = model.net(factor, k);
      RawEffortNet net;
      net.inputs = v.inputs;
      net.hidden = v.hidden;
      net.w1.assign(v.w1.begin(), v.w1.end());
      net.b1.assign(v.b1.begin(), v.b1.end());
      net.w2.assign(v.w2.begin(), v.w2.end());
      net.b2.assign(v.b2.begin(), v.b2.end());
      raw.nets[f].push_back(std::move(net));
    }
  }
  return raw;
}

void write_effort_model_file(const std::string& path, const RawEffortModel& raw) {
  const std::vector<std::uint8_t> bytes = serialize_effort_model(raw);
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError::in_file(path, "cannot open for writing");
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
    if (!out) throw InputError::in_file(path, "write failed");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw InputError::in_file(path, "cannot replace the file: " + ec.message());
}

EffortModel read_effort_model_file(const std::string& path, Status* status) {
  const std::string bytes = read_file_bytes(path, std::size_t(1) << 30);
  EffortModel model;
  std::string message;
  const Status s = EffortModel::load(
      Span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()),
      model, &message);
  if (status) *status = s;
  if (s != Status::kOk) throw InputError::in_file(path, message);
  return model;
}

}  // namespace labanseg
