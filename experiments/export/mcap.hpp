#pragma once
// An MCAP writer of our own (the format: mcap.dev/spec, major version 0): schemas and channels in
// the data section, messages in uncompressed chunks with their message indexes, and a summary
// (schemas, channels, statistics, chunk indexes, summary offsets) with both CRCs, so readers can
// stream the file or seek through its index. The whole file is built in memory.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace rlnav::exp {

class McapWriter {
 public:
  explicit McapWriter(std::string profile = "", std::string library = "rlnav");
  // Ids from 1; a schema's data is its definition (JSON Schema text for "jsonschema").
  std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  std::uint16_t add_channel(const std::string& topic, std::uint16_t schema_id, const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata = {});
  // Messages in log-time order per channel (times in ns); channels must all be added first.
  void add_message(std::uint16_t channel, std::uint64_t log_time, std::uint64_t publish_time, const std::string& data);
  // The file's bytes; the writer is spent.
  std::string finish();

  static std::uint32_t crc32(const std::string& bytes, std::uint32_t crc = 0);  // IEEE 802.3, as zlib's

 private:
  struct Schema {
    std::uint16_t id;
    std::string name, encoding, data;
  };
  struct Channel {
    std::uint16_t id, schema;
    std::string topic, encoding;
    std::map<std::string, std::string> metadata;
  };
  struct ChunkIndex {
    std::uint64_t start_time, end_time, offset, length, index_length, size;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
  };
  void flush_chunk();
  void begin_data();

  std::string profile_, library_, out_, chunk_;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::vector<ChunkIndex> chunks_;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;  // channel -> (time, offset)
  std::map<std::uint16_t, std::uint64_t> counts_;
  std::map<std::uint16_t, std::uint32_t> sequence_;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0, first_ = 0, last_ = 0, messages_ = 0;
  bool data_begun_ = false, finished_ = false;
};

}  // namespace rlnav::exp
