// A second, minimal DBC reader, written for the tests from the Vector DBC grammar alone and sharing
// no code with io/dbc.cpp, so that a DBC syntax only one of the two accepts fails a test:
//
//   message = "BO_" id name ":" size transmitter { signal }
//   signal  = "SG_" name [ "M" | "m" value ] ":" start "|" length "@" order sign
//             "(" factor "," offset ")" "[" min "|" max "]" '"' unit '"' receiver { "," receiver }
//
// It is deliberately stricter than the grammar where common third-party readers are: numbers
// are plain decimals ([-]digits[.digits], no exponent: at least one widely used reader drops a
// signal whose factor reads 1.49E-008), names are C identifiers, and only Intel byte order (@1)
// is read (the file uses no other). Everything else of a DBC (VERSION, NS_, BU_, CM_, BA_, VAL_)
// is skipped line by line.
#pragma once

#include <cctype>
#include <cstdint>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace mini_dbc {

struct Signal {
  std::string name;
  int mux = -1;              // -1 plain, -2 the multiplexer switch, n: present when the switch is n
  int start = 0, length = 0;
  bool is_signed = false;
  double factor = 1, offset = 0;
};

struct Message {
  std::uint32_t id = 0;
  std::string name;
  int size = 0;
  std::vector<Signal> signals;
};

class Cursor {
 public:
  explicit Cursor(const std::string& s) : s_(s) {}
  void skip_space() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t')) ++i_;
  }
  bool literal(const char* lit) {
    skip_space();
    const std::string l(lit);
    if (s_.compare(i_, l.size(), l) != 0) return false;
    i_ += l.size();
    return true;
  }
  bool identifier(std::string& out) {
    skip_space();
    const std::size_t b = i_;
    if (i_ >= s_.size() || !(std::isalpha(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_')) return false;
    while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_')) ++i_;
    out = s_.substr(b, i_ - b);
    return true;
  }
  bool unsigned_int(std::uint64_t& out) {
    skip_space();
    const std::size_t b = i_;
    while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
    if (i_ == b || i_ - b > 19) return false;
    out = std::stoull(s_.substr(b, i_ - b));
    return true;
  }
  // [-]digits[.digits]: no exponent, no leading '+', no bare '.5'.
  bool plain_decimal(double& out) {
    skip_space();
    const std::size_t b = i_;
    if (i_ < s_.size() && s_[i_] == '-') ++i_;
    const std::size_t d = i_;
    while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
    if (i_ == d) return false;
    if (i_ < s_.size() && s_[i_] == '.') {
      const std::size_t f = ++i_;
      while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
      if (i_ == f) return false;
    }
    if (i_ < s_.size() && (s_[i_] == 'e' || s_[i_] == 'E')) return false;
    out = std::stod(s_.substr(b, i_ - b));
    return true;
  }
  bool quoted(std::string& out) {
    if (!literal("\"")) return false;
    const std::size_t e = s_.find('"', i_);
    if (e == std::string::npos) return false;
    out = s_.substr(i_, e - i_);
    i_ = e + 1;
    return true;
  }
  bool at_end() {
    skip_space();
    return i_ >= s_.size();
  }

 private:
  const std::string& s_;
  std::size_t i_ = 0;
};

// Parses one "SG_ …" line (leading blanks allowed); false and `why` when it breaks the grammar.
inline bool parse_signal(const std::string& line, Signal& s, std::string& why) {
  Cursor c(line);
  std::uint64_t start = 0, length = 0, order = 0, mux_value = 0;
  double lo = 0, hi = 0;
  std::string unit, receiver;
  if (!c.literal("SG_") || !c.identifier(s.name)) return why = "expected SG_ name", false;
  if (c.literal("M ")) {
    s.mux = -2;
  } else if (c.literal("m")) {
    if (!c.unsigned_int(mux_value)) return why = "expected the multiplexer value after m", false;
    s.mux = static_cast<int>(mux_value);
  }
  if (!c.literal(":") || !c.unsigned_int(start) || !c.literal("|") || !c.unsigned_int(length) || !c.literal("@"))
    return why = "expected : start|length@", false;
  if (!c.unsigned_int(order) || order != 1) return why = "only Intel byte order (@1) is read here", false;
  if (c.literal("+")) s.is_signed = false;
  else if (c.literal("-")) s.is_signed = true;
  else return why = "expected + or - after the byte order", false;
  if (!c.literal("(") || !c.plain_decimal(s.factor) || !c.literal(",") || !c.plain_decimal(s.offset) || !c.literal(")"))
    return why = "expected (factor,offset) in plain decimals", false;
  if (!c.literal("[") || !c.plain_decimal(lo) || !c.literal("|") || !c.plain_decimal(hi) || !c.literal("]"))
    return why = "expected [min|max] in plain decimals", false;
  if (!c.quoted(unit)) return why = "expected a quoted unit", false;
  do {
    if (!c.identifier(receiver)) return why = "expected a receiver", false;
  } while (c.literal(","));
  if (!c.at_end()) return why = "text after the receivers", false;
  if (length == 0 || length > 64 || start + length > 64) return why = "start and length outside 8 bytes", false;
  s.start = static_cast<int>(start);
  s.length = static_cast<int>(length);
  return true;
}

// Reads every message of the file; false with "line N: why" at the first broken BO_ or SG_ line.
inline bool read(const std::string& path, std::map<std::uint32_t, Message>& out, std::string& why) {
  std::ifstream in(path);
  if (!in) return why = "cannot open " + path, false;
  std::string line;
  Message* current = nullptr;
  for (int n = 1; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos) {
      current = nullptr;  // a blank line ends a message's signal list
      continue;
    }
    std::string err;
    if (line.compare(first, 4, "BO_ ") == 0) {
      Cursor c(line);
      Message m;
      std::uint64_t id = 0, size = 0;
      std::string transmitter;
      if (!c.literal("BO_") || !c.unsigned_int(id) || !c.identifier(m.name) || !c.literal(":") || !c.unsigned_int(size) ||
          !c.identifier(transmitter) || !c.at_end() || size > 8 || id > 0x7FF)
        return why = "line " + std::to_string(n) + ": a BO_ line outside the grammar (or not classic CAN)", false;
      m.id = static_cast<std::uint32_t>(id);
      m.size = static_cast<int>(size);
      if (out.count(m.id)) return why = "line " + std::to_string(n) + ": message id defined twice", false;
      current = &(out[m.id] = m);
    } else if (line.compare(first, 4, "SG_ ") == 0) {
      Signal s;
      if (!current) return why = "line " + std::to_string(n) + ": SG_ outside a message", false;
      if (!parse_signal(line, s, err)) return why = "line " + std::to_string(n) + ": " + err, false;
      if (s.start + s.length > 8 * current->size) return why = "line " + std::to_string(n) + ": signal beyond the frame", false;
      current->signals.push_back(s);
    }
  }
  return true;
}

// The raw value of a signal in a frame's payload (little-endian bit numbering), sign-extended.
inline std::int64_t raw(const std::uint8_t* data, const Signal& s) {
  std::uint64_t word = 0;
  for (int i = 7; i >= 0; --i) word = (word << 8) | data[i];
  std::uint64_t v = s.length == 64 ? word >> s.start : (word >> s.start) & ((std::uint64_t{1} << s.length) - 1);
  if (s.is_signed && s.length < 64 && (v >> (s.length - 1)) & 1u) v |= ~((std::uint64_t{1} << s.length) - 1);
  return static_cast<std::int64_t>(v);
}

inline double physical(const std::uint8_t* data, const Signal& s) {
  return static_cast<double>(raw(data, s)) * s.factor + s.offset;
}

}  // namespace mini_dbc
