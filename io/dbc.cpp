#include "io/dbc.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace orientd::io {

// The two line forms, parsed by hand (GCC 12 with the sanitizers warns inside std::regex, and
// -Werror makes that an error):
//   BO_ <id> <name>: <dlc> <sender>
//    SG_ <name> [M|m<N>] : <start>|<length>@1<+|-> (<factor>,<offset>) ...
Status load_dbc(const std::string& path, Dbc& out) {
  std::ifstream in(path);
  if (!in) return Status::failure("cannot read " + path);
  out.clear();
  std::string line;
  std::uint32_t current = 0;
  for (int n = 1; std::getline(in, line); ++n) {
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "BO_" && line.rfind("BO_ ", 0) == 0) {
      std::string name;
      ls >> current >> name;
      if (!ls || name.empty() || name.back() != ':') return Status::failure(path + ":" + std::to_string(n) + ": unreadable message line");
      name.pop_back();
      out[current].name = name;
    } else if (tag == "SG_" && line.rfind(" SG_ ", 0) == 0) {
      DbcSignal sig;
      std::string colon, layout, scale;
      ls >> sig.name >> colon;
      if (colon == "M") {
        sig.multiplexor = true;
        ls >> colon;
      } else if (colon.size() > 1 && colon[0] == 'm') {
        sig.mux = std::atoi(colon.c_str() + 1);
        ls >> colon;
      }
      ls >> layout >> scale;
      char bar = 0, at = 0, sign = 0, lp = 0, comma = 0, rp = 0;
      int order = 0;
      std::istringstream lay(layout), sc(scale);
      lay >> sig.start >> bar >> sig.length >> at >> order >> sign;
      sc >> lp >> sig.factor >> comma >> sig.offset >> rp;
      if (colon != ":" || bar != '|' || at != '@' || order != 1 || (sign != '+' && sign != '-') || lp != '(' || comma != ',' ||
          rp != ')' || sig.length == 0 || sig.length > 64 || sig.start + sig.length > 512)
        return Status::failure(path + ":" + std::to_string(n) + ": unreadable signal line (Intel order only)");
      sig.is_signed = sign == '-';
      out[current].signals.push_back(sig);
    }
  }
  return {};
}

double decode_signal(const CanFrame& f, const DbcSignal& s) {
  std::uint64_t raw = 0;
  for (unsigned i = 0; i < s.length; ++i) {
    const unsigned bit = s.start + i;
    if ((f.data[bit / 8] >> (bit % 8)) & 1u) raw |= std::uint64_t{1} << i;
  }
  if (s.is_signed && s.length < 64 && ((raw >> (s.length - 1)) & 1u)) raw |= ~std::uint64_t{0} << s.length;
  const double v = s.is_signed ? static_cast<double>(static_cast<std::int64_t>(raw)) : static_cast<double>(raw);
  return v * s.factor + s.offset;
}

void decode_frame(const Dbc& dbc, const CanFrame& f, std::map<std::string, double>& out) {
  const auto it = dbc.find(f.id);
  if (it == dbc.end()) return;
  int mux = -1;
  for (const DbcSignal& s : it->second.signals)
    if (s.multiplexor) mux = static_cast<int>(decode_signal(f, s));
  for (const DbcSignal& s : it->second.signals)
    if (s.mux < 0 || s.mux == mux) out[it->second.name + "." + s.name] = decode_signal(f, s);
}

}  // namespace orientd::io
