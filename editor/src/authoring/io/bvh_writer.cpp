#include "labanseg/authoring/io/bvh_writer.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <vector>

#include "labanseg/authoring/io/atomic_write.h"

namespace labanseg {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegreesPerRadian = 180.0 / kPi;
constexpr double kTranslationTolerance = 1e-9;  // metres: below this a joint is rigid

struct Node {
  int joint = 0;
  int depth = 0;
  bool end_site = false;
  bool positions = false;  // writes position channels (always for a root)
  std::vector<int> children;
};

void append_number(std::string& out, double value) {
  char buffer[64];
  const auto result =
      std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::fixed, 6);
  std::string_view text(buffer, static_cast<std::size_t>(result.ptr - buffer));
  if (text == "-0.000000") text = "0.000000";
  out += text;
}

void append_indent(std::string& out, int depth) {
  out.append(static_cast<std::size_t>(depth), '\t');
}

std::string bvh_name(const std::string& name, int joint) {
  if (name.empty()) return "joint" + std::to_string(joint);
  std::string out = name;
  for (char& c : out) {
    if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '{' || c == '}') c = '_';
  }
  return out;
}

bool has_end_suffix(const std::string& name, const std::string& parent) {
  const std::string base = parent + "_end";
  if (name == base) return true;
  if (name.size() <= base.size() + 1 || name.compare(0, base.size(), base) != 0 ||
      name[base.size()] != '_') {
    return false;
  }
  for (std::size_t i = base.size() + 1; i < name.size(); ++i) {
    if (name[i] < '0' || name[i] > '9') return false;
  }
  return true;
}

double wrap_near(double angle, double reference) {
  return angle + 360.0 * std::round((reference - angle) / 360.0);
}

// Intrinsic Z-X-Y Euler angles (degrees) of `q`: R = Rz(z) * Rx(x) * Ry(y). Of the two
// equivalent solutions the one nearest `previous` (each angle unwrapped towards it) is kept.
Eigen::Vector3d zxy_degrees(const Eigen::Quaterniond& q, const Eigen::Vector3d& previous) {
  const Eigen::Matrix3d r = q.normalized().toRotationMatrix();
  // With R = Rz Rx Ry: r(2,1) = sin x, r(0,1) = -sin z cos x, r(1,1) = cos z cos x,
  // r(2,0) = -sin y cos x, r(2,2) = cos y cos x.
  const double cos_x = std::hypot(r(0, 1), r(1, 1));
  double x = std::atan2(r(2, 1), cos_x);
  double z = 0.0;
  double y = 0.0;
  if (cos_x > 1e-9) {
    z = std::atan2(-r(0, 1), r(1, 1));
    y = std::atan2(-r(2, 0), r(2, 2));
  } else {
    // Gimbal lock (x = +-90 degrees): only z + y (x = 90) or z - y (x = -90) is defined.
    // Keep y from the previous frame.
    y = previous.z() / kDegreesPerRadian;
    const double sum = std::atan2(r(1, 0), r(0, 0));
    z = x > 0.0 ? sum - y : sum + y;
  }
  // previous = (z, x, y) in degrees.
  const Eigen::Vector3d a(z * kDegreesPerRadian, x * kDegreesPerRadian, y * kDegreesPerRadian);
  const Eigen::Vector3d b(a.x() + 180.0, 180.0 - a.y(), a.z() + 180.0);
  Eigen::Vector3d best;
  double best_distance = 0.0;
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector3d& c = k == 0 ? a : b;
    const Eigen::Vector3d unwrapped(wrap_near(c.x(), previous.x()), wrap_near(c.y(), previous.y()),
                                    wrap_near(c.z(), previous.z()));
    const double distance = (unwrapped - previous).cwiseAbs().sum();
    if (k == 0 || distance < best_distance) {
      best = unwrapped;
      best_distance = distance;
    }
  }
  return best;
}

class Writer {
 public:
  explicit Writer(const Take& take) : take_(take) {}

  std::string run() {
    validate_take(take_);
    build_nodes();
    std::string out;
    const std::size_t values_per_frame = value_count();
    out.reserve(4096 + static_cast<std::size_t>(take_.frame_count) * values_per_frame * 11);
    out += "HIERARCHY\n";
    for (int j = 0; j < take_.skeleton.joint_count(); ++j) {
      if (take_.skeleton.joints[static_cast<std::size_t>(j)].parent < 0) write_joint(out, j);
    }
    write_motion(out);
    return out;
  }

 private:
  const Joint& joint(int j) const { return take_.skeleton.joints[static_cast<std::size_t>(j)]; }
  Node& node(int j) { return nodes_[static_cast<std::size_t>(j)]; }

  void build_nodes() {
    const int n = take_.skeleton.joint_count();
    nodes_.assign(static_cast<std::size_t>(n), Node{});
    for (int j = 0; j < n; ++j) {
      node(j).joint = j;
      const int parent = joint(j).parent;
      if (parent >= 0) {
        node(parent).children.push_back(j);
        node(j).depth = node(parent).depth + 1;
      }
    }
    for (int j = 0; j < n; ++j) {
      const Joint& jt = joint(j);
      bool rigid = true;
      for (int f = 0; f < take_.frame_count && rigid; ++f) {
        if (!take_.is_present(f, j)) continue;
        rigid = (take_.local_at(f, j).translation - jt.rest_translation).cwiseAbs().maxCoeff() <=
                kTranslationTolerance;
      }
      node(j).positions = jt.parent < 0 || !rigid;
      node(j).end_site = jt.parent >= 0 && rigid && jt.channels.empty() &&
                         node(j).children.empty() && has_end_suffix(jt.name, joint(jt.parent).name);
    }
    // Motion columns follow the hierarchy's depth-first order.
    for (int j = 0; j < n; ++j) {
      if (joint(j).parent < 0) collect_order(j);
    }
  }

  void collect_order(int j) {
    if (node(j).end_site) return;
    order_.push_back(j);
    for (int c : node(j).children) collect_order(c);
  }

  std::size_t value_count() const {
    std::size_t count = 0;
    for (int j : order_) count += nodes_[static_cast<std::size_t>(j)].positions ? 6 : 3;
    return count;
  }

  void write_offset(std::string& out, int depth, const Eigen::Vector3d& offset) {
    append_indent(out, depth);
    out += "OFFSET ";
    append_number(out, offset.x());
    out += ' ';
    append_number(out, offset.y());
    out += ' ';
    append_number(out, offset.z());
    out += '\n';
  }

  void write_joint(std::string& out, int j) {
    const Node& nd = node(j);
    const int depth = nd.depth;
    append_indent(out, depth);
    if (nd.end_site) {
      out += "End Site\n";
      append_indent(out, depth);
      out += "{\n";
      write_offset(out, depth + 1, joint(j).rest_translation);
      append_indent(out, depth);
      out += "}\n";
      return;
    }
    out += joint(j).parent < 0 ? "ROOT " : "JOINT ";
    out += bvh_name(joint(j).name, j);
    out += '\n';
    append_indent(out, depth);
    out += "{\n";
    write_offset(out, depth + 1,
                 joint(j).parent < 0 ? Eigen::Vector3d::Zero() : joint(j).rest_translation);
    append_indent(out, depth + 1);
    out += nd.positions ? "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                        : "CHANNELS 3 Zrotation Xrotation Yrotation\n";
    for (int c : nd.children) write_joint(out, c);
    if (nd.children.empty()) {
      append_indent(out, depth + 1);
      out += "End Site\n";
      append_indent(out, depth + 1);
      out += "{\n";
      write_offset(out, depth + 2, Eigen::Vector3d::Zero());
      append_indent(out, depth + 1);
      out += "}\n";
    }
    append_indent(out, depth);
    out += "}\n";
  }

  void write_motion(std::string& out) {
    out += "MOTION\nFrames: " + std::to_string(take_.frame_count) + "\n";
    char frame_time[64];
    std::snprintf(frame_time, sizeof(frame_time), "Frame Time: %.10g\n", 1.0 / take_.fps);
    out += frame_time;

    const std::size_t n = order_.size();
    std::vector<Eigen::Vector3d> angles(n, Eigen::Vector3d::Zero());  // (z, x, y) degrees
    std::vector<LocalTransform> held(n);
    for (std::size_t k = 0; k < n; ++k) {
      held[k].translation = joint(order_[k]).rest_translation;
      held[k].rotation = joint(order_[k]).rest_rotation;
    }
    for (int f = 0; f < take_.frame_count; ++f) {
      for (std::size_t k = 0; k < n; ++k) {
        const int j = order_[k];
        if (take_.is_present(f, j)) held[k] = take_.local_at(f, j);
        const LocalTransform& l = held[k];
        if (k > 0) out += ' ';
        if (node(j).positions) {
          const Eigen::Vector3d& p = l.translation;  // replaces the OFFSET (bvh_loader.h)
          append_number(out, p.x());
          out += ' ';
          append_number(out, p.y());
          out += ' ';
          append_number(out, p.z());
          out += ' ';
        }
        angles[k] = zxy_degrees(l.rotation, angles[k]);
        append_number(out, angles[k].x());
        out += ' ';
        append_number(out, angles[k].y());
        out += ' ';
        append_number(out, angles[k].z());
      }
      out += '\n';
    }
  }

  const Take& take_;
  std::vector<Node> nodes_;
  std::vector<int> order_;  // joints with channels, depth-first
};

}  // namespace

std::string format_bvh(const Take& take) {
  return Writer(take).run();
}

void write_bvh(const Take& take, const std::string& path) {
  write_file_atomically(path, format_bvh(take));
}

}  // namespace labanseg
