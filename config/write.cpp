// OrientdConfig → TOML (every key, file units) and the key documentation.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "config/orientd_config.hpp"
#include "config/schema.hpp"

namespace orientd {
namespace {

using config_detail::Kind;
using config_detail::KeySpec;

// The shortest decimal that the loader turns back into exactly `stored` (it multiplies what the
// file says by `scale`), so 0.005 prints as 0.005 and not 0.0050000000000000001.
std::string num(double stored, double scale = 1.0) {
  double shown = stored / scale;
  for (int digits = 1; digits <= 17; ++digits) {
    char t[40];
    std::snprintf(t, sizeof t, "%.*g", digits, stored / scale);
    const double y = std::strtod(t, nullptr);
    if (y * scale == stored) {
      shown = y;
      break;
    }
  }
  char b[40];
  const auto r = std::to_chars(b, b + sizeof b - 1, shown);  // shortest round trip; fixed when as short
  *r.ptr = '\0';
  std::string s = b;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

// A duration is whole nanoseconds: written exactly, in seconds ("30.0", "0.0015").
std::string seconds(Duration d) {
  const std::int64_t ns = d.ns();
  const std::uint64_t mag = ns < 0 ? 0 - static_cast<std::uint64_t>(ns) : static_cast<std::uint64_t>(ns);
  std::string frac = std::to_string(1000000000 + mag % 1000000000).substr(1);
  while (frac.size() > 1 && frac.back() == '0') frac.pop_back();
  return (ns < 0 ? "-" : "") + std::to_string(mag / 1000000000) + "." + frac;
}


const char* kind_name(Kind k) {
  switch (k) {
    case Kind::kBool: return "bool";
    case Kind::kInt: return "integer";
    case Kind::kDouble: return "float";
    case Kind::kDuration: return "float (s)";
    case Kind::kEnum: return "string";
    case Kind::kPath: return "string (path)";
    case Kind::kIfName: return "string (interface)";
    case Kind::kVec3: return "array of 3 floats";
    case Kind::kUnitVec3: return "unit vector (3 floats)";
    case Kind::kQuat: return "quaternion (4 floats)";
  }
  return "";
}

}  // namespace

namespace config_detail {
std::string value_text(const KeySpec& s, OrientdConfig& c) {
  void* f = s.field(c);
  switch (s.kind) {
    case Kind::kBool: return *static_cast<bool*>(f) ? "true" : "false";
    case Kind::kInt: return std::to_string(*static_cast<int*>(f));
    case Kind::kDouble: return num(*static_cast<double*>(f), s.scale);
    case Kind::kDuration: return seconds(*static_cast<Duration*>(f));
    case Kind::kIfName:
    case Kind::kPath: {
      std::string q = "\"";
      for (const char ch : *static_cast<std::string*>(f)) {
        if (ch == '"' || ch == '\\') q += '\\';
        q += ch;
      }
      return q + "\"";
    }
    case Kind::kEnum: {
      std::string_view choices = s.choices;
      for (int i = s.get_choice(f); i > 0; --i) choices = choices.substr(choices.find('|') + 1);
      return "\"" + std::string(choices.substr(0, choices.find('|'))) + "\"";
    }
    case Kind::kVec3:
    case Kind::kUnitVec3: {
      const Vec3& v = *static_cast<Vec3*>(f);
      return "[" + num(v.x(), s.scale) + ", " + num(v.y(), s.scale) + ", " + num(v.z(), s.scale) + "]";
    }
    case Kind::kQuat: {
      const Quat& q = *static_cast<Quat*>(f);
      return "[" + num(q.w()) + ", " + num(q.x()) + ", " + num(q.y()) + ", " + num(q.z()) + "]";
    }
  }
  return {};
}
}  // namespace config_detail

const char* to_string(SimMotion m) {
  switch (m) {
    case SimMotion::kHold: return "hold";
    case SimMotion::kOrbital: return "orbital";
    case SimMotion::kConstant: return "constant";
    case SimMotion::kAccel: return "accel";
    case SimMotion::kSlew: return "slew";
    case SimMotion::kSlew2: return "slew2";
    case SimMotion::kOrbitalJitter: return "orbital_jitter";
  }
  return "?";
}

std::string to_toml(const OrientdConfig& cfg_in) {
  OrientdConfig cfg = cfg_in;
  std::string out = "# orientd configuration (effective values; units in comments)\n";
  std::string section = "\x01";
  for (const auto& s : config_detail::key_specs()) {
    const auto dot = s.key.rfind('.');
    const std::string sec(s.key.substr(0, dot));
    if (sec != section) {
      out += "\n[" + sec + "]\n";
      section = sec;
    }
    out += std::string(s.key.substr(dot + 1)) + " = " + config_detail::value_text(s, cfg) + "  # " + std::string(s.unit) + "\n";
  }
  return out;
}

std::vector<KeyDoc> config_keys() {
  std::vector<KeyDoc> docs;
  OrientdConfig defaults;
  for (const auto& s : config_detail::key_specs()) {
    KeyDoc d;
    d.key = s.key;
    d.type = kind_name(s.kind);
    d.unit = s.unit;
    d.default_value = config_detail::value_text(s, defaults);
    if (s.kind == Kind::kEnum) d.range = std::string(s.choices);
    else if (s.kind == Kind::kBool) d.range = "true, false";
    else if (s.kind == Kind::kPath) d.range = "absolute path";
    else if (s.kind == Kind::kIfName) d.range = "1..15 of A-Za-z0-9_.-";
    else if (s.kind == Kind::kQuat || s.kind == Kind::kUnitVec3) d.range = "unit norm";
    else d.range = "[" + num(s.min) + ", " + num(s.max) + "]";
    d.help = s.help;
    if (s.reloadable) d.help += " (reloaded on SIGHUP)";
    docs.push_back(d);
  }
  return docs;
}

}  // namespace orientd
