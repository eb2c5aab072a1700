#include "experiments/export/mcap.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <cstring>

#include "core/fs.hpp"
#include "test_util.hpp"

namespace rlnav::exp {
namespace {

std::uint64_t u64_at(const std::string& s, std::size_t at) {
  std::uint64_t v = 0;
  std::memcpy(&v, s.data() + at, 8);
  return v;
}

TEST(Mcap, Crc32IsTheIeeeOne) {
  EXPECT_EQ(McapWriter::crc32("123456789"), 0xCBF43926u);  // the check value of CRC-32/ISO-HDLC
  EXPECT_EQ(McapWriter::crc32(""), 0u);
  EXPECT_EQ(McapWriter::crc32("56789", McapWriter::crc32("1234")), 0xCBF43926u);  // chained as zlib's
}

// Magic at both ends, a Header first, a Footer last pointing at the summary; and @mcap/core reads
// every record and index of the file, messages in order per channel, both ways.
TEST(Mcap, ReadersReadEveryRecordAndIndex) {
  McapWriter w("", "rlnav-test");
  const auto s = w.add_schema("rlnav.Test", "jsonschema", R"({"type":"object","required":["i"]})");
  const auto a = w.add_channel("/a", s, "json"), b = w.add_channel("/b", s, "json", {{"k", "v"}});
  // Enough messages for several chunks (about 1 MiB each).
  const std::string pad(2000, 'x');
  for (int i = 0; i < 1500; ++i) {
    w.add_message(a, static_cast<std::uint64_t>(i) * 1000, static_cast<std::uint64_t>(i) * 1000,
                  nlohmann::json{{"i", i}, {"pad", pad}}.dump());
    if (i % 3 == 0) w.add_message(b, static_cast<std::uint64_t>(i) * 1000 + 1, 0, nlohmann::json{{"i", i}}.dump());
  }
  const std::string f = w.finish();
  ASSERT_GT(f.size(), 3000000u);
  EXPECT_EQ(f.substr(0, 8), std::string("\x89MCAP0\r\n", 8));
  EXPECT_EQ(f.substr(f.size() - 8), std::string("\x89MCAP0\r\n", 8));
  EXPECT_EQ(f[8], 0x01);                                  // Header
  const std::size_t footer = f.size() - 8 - 29;           // opcode, length, 8 + 8 + 4
  EXPECT_EQ(f[footer], 0x02);
  EXPECT_EQ(u64_at(f, footer + 1), 20u);
  EXPECT_EQ(f[u64_at(f, footer + 9)], 0x03);              // the summary starts with the schemas
  EXPECT_EQ(f[u64_at(f, footer + 17)], 0x0E);             // then the summary offsets

  const test::NodeReaders nr = test::node_readers("@mcap/core");
  if (nr.skip) GTEST_SKIP() << nr.missing;
  ASSERT_EQ(nr.missing, "");
  const auto d = test::temp_dir();
  write_file_atomic(d / "t.mcap", f);
  const std::string out = test::capture("node " + (nr.dir / "mcap_check.js").string() + " " + (d / "t.mcap").string());
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["messages"], 2000);
  EXPECT_EQ(j["stream_messages"], 2000);
  EXPECT_EQ(j["statistics_messages"], 2000);
  EXPECT_GE(j["chunks"].get<int>(), 3);
  EXPECT_EQ(j["topics"]["/a"], 1500);
  EXPECT_EQ(j["topics"]["/b"], 500);
  EXPECT_EQ(j["records"]["ChunkIndex"], j["chunks"]);
  EXPECT_EQ(j["invalid"].size(), 0u) << out;
}

}  // namespace
}  // namespace rlnav::exp
