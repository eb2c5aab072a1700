#pragma once
// NumPy's .npy format (numpy.lib.format, versions 1.0-3.0), read by us: the magic, the header's
// Python dict literal ('descr', 'fortran_order', 'shape'), and the data. Integer arrays only: what
// BARN's path files hold (docs/worlds.md#barn).
#include <cstdint>
#include <string>
#include <vector>

namespace rlnav {

struct NpyArray {
  std::vector<std::size_t> shape;
  std::vector<std::int64_t> data;  // C order (a Fortran-order file is transposed on reading)
};

// The most elements a file may declare: a path file holds tens.
inline constexpr std::uint64_t kMaxNpyElements = 10'000'000;

// `bytes` is the whole file. dtypes '<i8', '<i4', '<i2', '|i1' (little-endian signed integers, as
// NumPy writes them on x86). InputError naming `file`, the byte offset and what is wrong: a bad
// magic or version, a header that is cut, not ASCII or not the dict NumPy writes, an unknown or
// repeated key, a missing key, an unsupported dtype, a shape of more than kMaxNpyElements, or data
// that is not exactly shape x item size long.
NpyArray parse_npy(const std::string& bytes, const std::string& file);
NpyArray load_npy(const std::string& file);

}  // namespace rlnav
