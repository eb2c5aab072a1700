#include "sim/world/npy.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.hpp"
#include "test_util.hpp"

namespace rlnav {
namespace {

// A file as NumPy writes it: magic, version, header padded with spaces to 64 bytes, '\n', data.
std::string npy(const std::string& dict, const std::string& data, int major = 1) {
  std::string h = dict;
  const std::size_t pre = major == 1 ? 10 : 12;
  while ((pre + h.size() + 1) % 64 != 0) h += ' ';
  h += '\n';
  std::string s = "\x93NUMPY";
  s += static_cast<char>(major);
  s += '\0';
  const std::size_t n = h.size();
  s += static_cast<char>(n & 0xff);
  s += static_cast<char>((n >> 8) & 0xff);
  if (major > 1) s += std::string(2, '\0');
  return s + h + data;
}

std::string le(std::int64_t v, int bytes) {
  std::string s;
  for (int k = 0; k < bytes; ++k) s += static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * k)) & 0xff);
  return s;
}

std::string error_of(const std::string& bytes) {
  try {
    parse_npy(bytes, "p.npy");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Npy, ReadsWhatNumpyWrites) {
  std::string d;
  for (std::int64_t v : {26, 0, 25, 1, -3, 4}) d += le(v, 8);
  const NpyArray a = parse_npy(npy("{'descr': '<i8', 'fortran_order': False, 'shape': (3, 2), }", d), "p.npy");
  EXPECT_EQ(a.shape, (std::vector<std::size_t>{3, 2}));
  EXPECT_EQ(a.data, (std::vector<std::int64_t>{26, 0, 25, 1, -3, 4}));
  // Version 2.0's four-byte length, narrower dtypes sign-extended, a 1-D shape, a scalar.
  std::string d4 = le(-1, 4) + le(70000, 4);
  const NpyArray b = parse_npy(npy("{'descr': '<i4', 'fortran_order': False, 'shape': (2,), }", d4, 2), "p.npy");
  EXPECT_EQ(b.shape, (std::vector<std::size_t>{2}));
  EXPECT_EQ(b.data, (std::vector<std::int64_t>{-1, 70000}));
  EXPECT_EQ(parse_npy(npy("{'descr': '|i1', 'fortran_order': False, 'shape': (), }", le(-128, 1)), "p").data,
            (std::vector<std::int64_t>{-128}));
  EXPECT_EQ(parse_npy(npy("{\"shape\": (0, 2), \"descr\": \"<i2\", \"fortran_order\": False}", ""), "p").shape,
            (std::vector<std::size_t>{0, 2}));
}

TEST(Npy, FortranOrderIsTransposedToCOrder) {
  // The 2 x 3 matrix [[1 2 3] [4 5 6]] column by column.
  std::string d;
  for (std::int64_t v : {1, 4, 2, 5, 3, 6}) d += le(v, 8);
  const NpyArray a = parse_npy(npy("{'descr': '<i8', 'fortran_order': True, 'shape': (2, 3), }", d), "p.npy");
  EXPECT_EQ(a.data, (std::vector<std::int64_t>{1, 2, 3, 4, 5, 6}));
}

TEST(Npy, EveryMalformationNamesTheFileAndByte) {
  const std::string ok = "{'descr': '<i8', 'fortran_order': False, 'shape': (1, 2), }";
  const std::string d = le(1, 8) + le(2, 8);
  const std::pair<std::string, std::string> cases[] = {
      {"", "p.npy: byte 0: not a NumPy .npy file"},
      {"\x93NUMPZ", "byte 0: not a NumPy"},
      {"\x93NUMPY", "byte 6: the file ends inside the version"},
      {std::string("\x93NUMPY\x04\x00", 8), "byte 6: format version 4.0"},
      {std::string("\x93NUMPY\x01\x00", 8), "byte 8: the file ends inside the header length"},
      {std::string("\x93NUMPY\x01\x00\x10", 9), "byte 9: the file ends inside the header length"},
      {std::string("\x93NUMPY\x01\x00\xff\x00", 10) + "{}", "byte 8: a header of 255 bytes; the file has 2"},
      {npy("{'descr': '<f8', 'fortran_order': False, 'shape': (1, 2), }", d), "byte 10: dtype '<f8'"},
      {npy("{'descr': '>i8', 'fortran_order': False, 'shape': (1, 2), }", d), "dtype '>i8'"},
      {npy("{'descr': '<i8', 'fortran_order': False, }", d), "byte 10: the header has no 'shape'"},
      {npy("{'descr': '<i8', 'fortran_order': False, 'shape': (1, 2), 'x': 1}", d), "byte 68: unknown key 'x'"},
      {npy("{'descr': '<i8', 'descr': '<i8', 'fortran_order': False, 'shape': (1, 2)}", d), "'descr' is given twice"},
      {npy("{'descr': '<i8', 'fortran_order': Maybe, 'shape': (1, 2)}", d), "fortran_order must be True or False"},
      {npy("{'descr': '<i8', 'fortran_order': False, 'shape': (1, -2)}", d), "expected a dimension"},
      {npy("{'descr': '<i8', 'fortran_order': False, 'shape': (1 2)}", d), "expected ',' or ')' in the shape"},
      {npy("{'descr': '<i8', 'fortran_order': False, 'shape': (99999999999, 2)}", d), "a dimension over 10000000"},
      {npy("{'descr': '<i8', 'fortran_order': False, 'shape': (10000, 10000)}", d), "more than 10000000 elements"},
      {npy("{'descr': '<i8, 'fortran_order': False, 'shape': (1, 2)}", d), "byte 27: expected ',' or '}' after a value"},
      {npy("{'descr': '<i8', 'fortran_order': False, 'shape': (1, 2)} x", d), "text after the header's dict"},
      {npy("['descr']", d), "byte 10: expected '{'"},
      {npy("{'descr': '\xc3\xa9', 'fortran_order': False, 'shape': (1, 2)}", d), "byte 21: the header is not printable ASCII"},
      {npy(ok, d + "x"), "byte 144: the shape needs 16 bytes of data; the file has 17"},
      {npy(ok, d.substr(0, 15)), "byte 143: the shape needs 16 bytes of data; the file has 15"},
  };
  for (const auto& [bytes, want] : cases) {
    const std::string e = error_of(bytes);
    EXPECT_NE(e.find(want), std::string::npos) << "want '" << want << "', got '" << e << "'";
    EXPECT_EQ(e.rfind("p.npy: byte ", 0), 0u) << e;
  }
}

// BARN's path files: (n, 2) int64 cells of the 30 x 30 field, from column 0 to column 29.
TEST(Npy, ReadsBarnsPathFiles) {
  const std::string dir = test::testdata_dir() + "/barn/path_files";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "shared testdata absent: " << dir;
  for (int i = 0; i < 300; ++i) {
    const NpyArray a = load_npy(dir + "/path_" + std::to_string(i) + ".npy");
    ASSERT_EQ(a.shape.size(), 2u);
    ASSERT_EQ(a.shape[1], 2u);
    ASSERT_GE(a.shape[0], 30u);
    EXPECT_EQ(a.data[1], 0) << i;
    EXPECT_EQ(a.data.back(), 29) << i;
    for (std::int64_t v : a.data) ASSERT_TRUE(v >= 0 && v < 30) << i;
  }
}

}  // namespace
}  // namespace rlnav
