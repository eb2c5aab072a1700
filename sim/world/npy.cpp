#include "sim/world/npy.hpp"

#include <cstring>

#include "core/error.hpp"
#include "core/fs.hpp"

namespace rlnav {
namespace {

struct HeaderParser {
  const std::string& s;
  std::size_t base;  // the header's offset in the file, for messages
  const std::string& file;
  std::size_t i = 0;

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(file + ": byte " + std::to_string(base + i) + ": " + what);
  }
  void ws() {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\n' || s[i] == '\r')) ++i;
  }
  void expect(char c, const char* what) {
    ws();
    if (i >= s.size() || s[i] != c) fail(std::string("expected ") + what + " in the header");
    ++i;
  }
  std::string str() {
    ws();
    if (i >= s.size() || (s[i] != '\'' && s[i] != '"')) fail("expected a quoted string in the header");
    const char q = s[i++];
    const std::size_t from = i;
    while (i < s.size() && s[i] != q) {
      if (s[i] == '\\') fail("escapes are not part of a NumPy header");
      ++i;
    }
    if (i >= s.size()) fail("a string in the header does not close");
    return s.substr(from, i++ - from);
  }
  bool boolean() {
    ws();
    for (const auto& [word, v] : {std::pair<const char*, bool>{"True", true}, {"False", false}}) {
      const std::size_t n = std::strlen(word);
      if (s.compare(i, n, word) == 0) {
        i += n;
        return v;
      }
    }
    fail("fortran_order must be True or False");
  }
  std::size_t count() {
    ws();
    if (i >= s.size() || s[i] < '0' || s[i] > '9') fail("expected a dimension (a whole number) in the shape");
    std::uint64_t v = 0;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') {
      v = v * 10 + static_cast<std::uint64_t>(s[i] - '0');
      if (v > kMaxNpyElements) fail("a dimension over " + std::to_string(kMaxNpyElements));
      ++i;
    }
    return static_cast<std::size_t>(v);
  }
  std::vector<std::size_t> shape() {
    expect('(', "'(' opening the shape");
    std::vector<std::size_t> d;
    ws();
    if (i < s.size() && s[i] == ')') {
      ++i;
      return d;
    }
    while (true) {
      d.push_back(count());
      if (d.size() > 32) fail("more than 32 dimensions");
      ws();
      if (i < s.size() && s[i] == ')') {
        ++i;
        return d;
      }
      expect(',', "',' or ')' in the shape");
      ws();
      if (i < s.size() && s[i] == ')') {
        ++i;
        return d;
      }
    }
  }
};

std::uint64_t read_le(const std::string& b, std::size_t at, int n) {
  std::uint64_t v = 0;
  for (int k = n - 1; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(b[at + static_cast<std::size_t>(k)]);
  return v;
}

[[noreturn]] void fail_at(const std::string& file, std::size_t at, const std::string& what) {
  throw InputError(file + ": byte " + std::to_string(at) + ": " + what);
}

}  // namespace

NpyArray parse_npy(const std::string& b, const std::string& file) {
  static const char kMagic[] = "\x93NUMPY";
  if (b.size() < 6 || b.compare(0, 6, kMagic, 6) != 0) fail_at(file, 0, "not a NumPy .npy file (no \\x93NUMPY magic)");
  if (b.size() < 8) fail_at(file, b.size(), "the file ends inside the version");
  const int major = static_cast<unsigned char>(b[6]), minor = static_cast<unsigned char>(b[7]);
  if (major < 1 || major > 3 || minor != 0)
    fail_at(file, 6, "format version " + std::to_string(major) + "." + std::to_string(minor) + " (1.0, 2.0 and 3.0 are known)");
  const int len_bytes = major == 1 ? 2 : 4;
  const std::size_t start = 8 + static_cast<std::size_t>(len_bytes);
  if (b.size() < start) fail_at(file, b.size(), "the file ends inside the header length");
  const std::uint64_t hlen = read_le(b, 8, len_bytes);
  if (hlen > b.size() - start) fail_at(file, 8, "a header of " + std::to_string(hlen) + " bytes; the file has " +
                                               std::to_string(b.size() - start) + " after the length");
  const std::string h = b.substr(start, static_cast<std::size_t>(hlen));
  for (std::size_t k = 0; k < h.size(); ++k)
    if (static_cast<unsigned char>(h[k]) >= 0x80 || (h[k] < 0x20 && h[k] != '\n' && h[k] != '\t' && h[k] != '\r'))
      fail_at(file, start + k, "the header is not printable ASCII");

  HeaderParser p{h, start, file};
  std::string descr;
  bool fortran = false, has_descr = false, has_fortran = false, has_shape = false;
  std::vector<std::size_t> shape;
  p.expect('{', "'{' opening the header's dict");
  while (true) {
    p.ws();
    if (p.i < h.size() && h[p.i] == '}') {
      ++p.i;
      break;
    }
    const std::size_t key_at = p.i;
    const std::string key = p.str();
    p.expect(':', "':' after a key");
    bool* seen = key == "descr" ? &has_descr : key == "fortran_order" ? &has_fortran : key == "shape" ? &has_shape : nullptr;
    if (!seen) {
      p.i = key_at;
      p.fail("unknown key '" + key + "' (a NumPy header has descr, fortran_order and shape)");
    }
    if (*seen) {
      p.i = key_at;
      p.fail("'" + key + "' is given twice");
    }
    *seen = true;
    if (key == "descr") descr = p.str();
    else if (key == "fortran_order") fortran = p.boolean();
    else shape = p.shape();
    p.ws();
    if (p.i < h.size() && h[p.i] == ',') ++p.i;
    else if (p.i >= h.size() || h[p.i] != '}') p.fail("expected ',' or '}' after a value");
  }
  p.ws();
  if (p.i != h.size()) p.fail("text after the header's dict");
  if (!has_descr || !has_fortran || !has_shape)
    fail_at(file, start, std::string("the header has no '") + (!has_descr ? "descr" : !has_fortran ? "fortran_order" : "shape") + "'");

  int item = 0;
  if (descr == "<i8") item = 8;
  else if (descr == "<i4") item = 4;
  else if (descr == "<i2") item = 2;
  else if (descr == "|i1" || descr == "<i1") item = 1;
  else fail_at(file, start, "dtype '" + descr + "' (little-endian signed integers are read: <i8, <i4, <i2, |i1)");
  std::uint64_t n = 1;
  for (std::size_t d : shape) {
    n *= d;  // each d <= kMaxNpyElements, so one step cannot overflow
    if (n > kMaxNpyElements) fail_at(file, start, "the shape has more than " + std::to_string(kMaxNpyElements) + " elements");
  }
  const std::size_t data_at = start + static_cast<std::size_t>(hlen);
  const std::uint64_t want = n * static_cast<std::uint64_t>(item);
  if (b.size() - data_at != want)
    fail_at(file, b.size() < data_at + want ? b.size() : data_at + want,
            "the shape needs " + std::to_string(want) + " bytes of data; the file has " + std::to_string(b.size() - data_at));

  NpyArray a;
  a.shape = shape;
  a.data.resize(static_cast<std::size_t>(n));
  for (std::size_t k = 0; k < a.data.size(); ++k) {
    const std::uint64_t u = read_le(b, data_at + k * static_cast<std::size_t>(item), item);
    const int shift = 64 - 8 * item;  // sign-extend
    a.data[k] = static_cast<std::int64_t>(u << shift) >> shift;
  }
  if (fortran && shape.size() > 1) {
    // Column-major to row-major: element (i0..ik) is at sum(i_j * prod(d_0..d_{j-1})) in the file.
    std::vector<std::int64_t> c(a.data.size());
    std::vector<std::size_t> idx(shape.size(), 0);
    for (std::size_t k = 0; k < c.size(); ++k) {
      std::size_t f = 0, stride = 1;
      for (std::size_t j = 0; j < shape.size(); ++j) {
        f += idx[j] * stride;
        stride *= shape[j];
      }
      c[k] = a.data[f];
      for (std::size_t j = shape.size(); j-- > 0;) {
        if (++idx[j] < shape[j]) break;
        idx[j] = 0;
      }
    }
    a.data = std::move(c);
  }
  return a;
}

NpyArray load_npy(const std::string& file) { return parse_npy(read_text_file(file), file); }

}  // namespace rlnav
