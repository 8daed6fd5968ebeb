#include "config/diff.hpp"

#include "config/schema.hpp"

namespace orientd {
namespace {

using config_detail::Kind;
using config_detail::KeySpec;

template <class T>
const T& at(const KeySpec& s, OrientdConfig& c) {
  return *static_cast<const T*>(s.field(c));
}

bool same(const KeySpec& s, OrientdConfig& a, OrientdConfig& b) {
  switch (s.kind) {
    case Kind::kBool: return at<bool>(s, a) == at<bool>(s, b);
    case Kind::kInt: return at<int>(s, a) == at<int>(s, b);
    case Kind::kDouble: return at<double>(s, a) == at<double>(s, b);
    case Kind::kDuration: return at<Duration>(s, a) == at<Duration>(s, b);
    case Kind::kVec3:
    case Kind::kUnitVec3: return at<Vec3>(s, a) == at<Vec3>(s, b);
    case Kind::kQuat: return at<Quat>(s, a).coeffs() == at<Quat>(s, b).coeffs();
    case Kind::kEnum: return s.get_choice(s.field(a)) == s.get_choice(s.field(b));
    case Kind::kPath:
    case Kind::kIfName: return at<std::string>(s, a) == at<std::string>(s, b);
  }
  return false;
}

void copy(const KeySpec& s, OrientdConfig& from, OrientdConfig& to) {
  void* dst = s.field(to);
  switch (s.kind) {
    case Kind::kBool: *static_cast<bool*>(dst) = at<bool>(s, from); return;
    case Kind::kInt: *static_cast<int*>(dst) = at<int>(s, from); return;
    case Kind::kDouble: *static_cast<double*>(dst) = at<double>(s, from); return;
    case Kind::kDuration: *static_cast<Duration*>(dst) = at<Duration>(s, from); return;
    case Kind::kVec3:
    case Kind::kUnitVec3: *static_cast<Vec3*>(dst) = at<Vec3>(s, from); return;
    case Kind::kQuat: *static_cast<Quat*>(dst) = at<Quat>(s, from); return;
    case Kind::kEnum: s.set_choice(dst, s.get_choice(s.field(from))); return;
    case Kind::kPath:
    case Kind::kIfName: *static_cast<std::string*>(dst) = at<std::string>(s, from); return;
  }
}

}  // namespace

std::vector<ConfigChange> config_changes(const OrientdConfig& old_cfg, const OrientdConfig& new_cfg) {
  // The registry's accessors take a mutable config; these copies are only read.
  OrientdConfig a = old_cfg, b = new_cfg;
  std::vector<ConfigChange> out;
  for (const KeySpec& s : config_detail::key_specs())
    if (!same(s, a, b))
      out.push_back({std::string(s.key), config_detail::value_text(s, a), config_detail::value_text(s, b), s.reloadable});
  return out;
}

void apply_reloadable(const OrientdConfig& from, OrientdConfig& to) {
  OrientdConfig src = from;
  for (const KeySpec& s : config_detail::key_specs())
    if (s.reloadable) copy(s, src, to);
}

std::vector<std::string> reloadable_keys() {
  std::vector<std::string> out;
  for (const KeySpec& s : config_detail::key_specs())
    if (s.reloadable) out.emplace_back(s.key);
  return out;
}

}  // namespace orientd
