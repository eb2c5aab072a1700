#include "experiments/export/mcap.hpp"

#include <algorithm>
#include <array>
#include <limits>

#include "core/error.hpp"

namespace rlnav::exp {

namespace {

// Record opcodes (mcap.dev/spec).
enum Op : std::uint8_t {
  kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04, kMessage = 0x05, kChunk = 0x06,
  kMessageIndex = 0x07, kChunkIndex = 0x08, kStatistics = 0x0B, kSummaryOffset = 0x0E, kDataEnd = 0x0F,
};
constexpr char kMagic[] = "\x89MCAP0\r\n";
// Chunks of about this many uncompressed bytes: readers decompress and index one at a time.
constexpr std::size_t kChunkBytes = 1 << 20;

void u8(std::string& o, std::uint8_t v) { o.push_back(static_cast<char>(v)); }
template <class T>
void le(std::string& o, T v) {
  for (std::size_t i = 0; i < sizeof(T); ++i) o.push_back(static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xff));
}
void str(std::string& o, const std::string& s) {
  RLNAV_CHECK(s.size() <= std::numeric_limits<std::uint32_t>::max());
  le<std::uint32_t>(o, static_cast<std::uint32_t>(s.size()));
  o += s;
}
// A record: opcode, content length, content.
void record(std::string& o, std::uint8_t op, const std::string& content) {
  u8(o, op);
  le<std::uint64_t>(o, content.size());
  o += content;
}

std::string schema_record(std::uint16_t id, const std::string& name, const std::string& enc, const std::string& data) {
  std::string c;
  le<std::uint16_t>(c, id);
  str(c, name);
  str(c, enc);
  str(c, data);  // uint32 length + bytes
  return c;
}

std::string channel_record(std::uint16_t id, std::uint16_t schema, const std::string& topic, const std::string& enc,
                           const std::map<std::string, std::string>& md) {
  std::string c, m;
  le<std::uint16_t>(c, id);
  le<std::uint16_t>(c, schema);
  str(c, topic);
  str(c, enc);
  for (const auto& [k, v] : md) {
    str(m, k);
    str(m, v);
  }
  str(c, m);  // the map: its byte length, then the pairs
  return c;
}

}  // namespace

std::uint32_t McapWriter::crc32(const std::string& bytes, std::uint32_t crc) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  crc = ~crc;
  for (unsigned char b : bytes) crc = table[(crc ^ b) & 0xff] ^ (crc >> 8);
  return ~crc;
}

McapWriter::McapWriter(std::string profile, std::string library) : profile_(std::move(profile)), library_(std::move(library)) {
  out_.append(kMagic, 8);
  std::string h;
  str(h, profile_);
  str(h, library_);
  record(out_, kHeader, h);
}

std::uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
  RLNAV_CHECK(!data_begun_ && schemas_.size() < 65534);
  schemas_.push_back({static_cast<std::uint16_t>(schemas_.size() + 1), name, encoding, data});
  return schemas_.back().id;
}

std::uint16_t McapWriter::add_channel(const std::string& topic, std::uint16_t schema_id, const std::string& message_encoding,
                                      const std::map<std::string, std::string>& metadata) {
  RLNAV_CHECK(!data_begun_ && channels_.size() < 65534 && schema_id <= schemas_.size());
  channels_.push_back({static_cast<std::uint16_t>(channels_.size() + 1), schema_id, topic, message_encoding, metadata});
  return channels_.back().id;
}

void McapWriter::begin_data() {
  // Schemas and channels once, before any chunk: every reader meets them before their messages.
  for (const Schema& s : schemas_) record(out_, kSchema, schema_record(s.id, s.name, s.encoding, s.data));
  for (const Channel& c : channels_) record(out_, kChannel, channel_record(c.id, c.schema, c.topic, c.encoding, c.metadata));
  data_begun_ = true;
}

void McapWriter::add_message(std::uint16_t channel, std::uint64_t log_time, std::uint64_t publish_time, const std::string& data) {
  RLNAV_CHECK(!finished_ && channel >= 1 && channel <= channels_.size());
  if (!data_begun_) begin_data();
  if (chunk_.empty()) chunk_start_ = chunk_end_ = log_time;
  std::string c;
  le<std::uint16_t>(c, channel);
  le<std::uint32_t>(c, sequence_[channel]++);
  le<std::uint64_t>(c, log_time);
  le<std::uint64_t>(c, publish_time);
  c += data;
  chunk_index_[channel].emplace_back(log_time, chunk_.size());
  record(chunk_, kMessage, c);
  chunk_start_ = std::min(chunk_start_, log_time);
  chunk_end_ = std::max(chunk_end_, log_time);
  first_ = messages_ == 0 ? log_time : std::min(first_, log_time);
  last_ = std::max(last_, log_time);
  ++messages_;
  ++counts_[channel];
  if (chunk_.size() >= kChunkBytes) flush_chunk();
}

void McapWriter::flush_chunk() {
  if (chunk_.empty()) return;
  ChunkIndex ci;
  ci.start_time = chunk_start_;
  ci.end_time = chunk_end_;
  ci.offset = out_.size();
  ci.size = chunk_.size();
  std::string c;
  le<std::uint64_t>(c, chunk_start_);
  le<std::uint64_t>(c, chunk_end_);
  le<std::uint64_t>(c, chunk_.size());
  le<std::uint32_t>(c, crc32(chunk_));
  str(c, "");  // no compression
  le<std::uint64_t>(c, chunk_.size());
  c += chunk_;
  record(out_, kChunk, c);
  ci.length = out_.size() - ci.offset;
  const std::size_t index_start = out_.size();
  for (const auto& [channel, entries] : chunk_index_) {
    ci.index_offsets[channel] = out_.size();
    std::string m;
    le<std::uint16_t>(m, channel);
    le<std::uint32_t>(m, static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      le<std::uint64_t>(m, t);
      le<std::uint64_t>(m, off);
    }
    record(out_, kMessageIndex, m);
  }
  ci.index_length = out_.size() - index_start;
  chunks_.push_back(std::move(ci));
  chunk_.clear();
  chunk_index_.clear();
}

std::string McapWriter::finish() {
  RLNAV_CHECK(!finished_);
  if (!data_begun_) begin_data();
  flush_chunk();
  finished_ = true;
  std::string de;
  le<std::uint32_t>(de, crc32(out_));  // every byte before the Data End record
  record(out_, kDataEnd, de);

  const std::uint64_t summary_start = out_.size();
  struct Group {
    std::uint8_t op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](std::uint8_t op, const std::vector<std::string>& contents) {
    if (contents.empty()) return;
    const std::uint64_t s = out_.size();
    for (const auto& c : contents) record(out_, op, c);
    groups.push_back({op, s, out_.size() - s});
  };
  std::vector<std::string> s, c, st, ci;
  for (const Schema& x : schemas_) s.push_back(schema_record(x.id, x.name, x.encoding, x.data));
  for (const Channel& x : channels_) c.push_back(channel_record(x.id, x.schema, x.topic, x.encoding, x.metadata));
  {
    std::string t, counts;
    le<std::uint64_t>(t, messages_);
    le<std::uint16_t>(t, static_cast<std::uint16_t>(schemas_.size()));
    le<std::uint32_t>(t, static_cast<std::uint32_t>(channels_.size()));
    le<std::uint32_t>(t, 0);  // attachments
    le<std::uint32_t>(t, 0);  // metadata
    le<std::uint32_t>(t, static_cast<std::uint32_t>(chunks_.size()));
    le<std::uint64_t>(t, first_);
    le<std::uint64_t>(t, last_);
    for (const auto& [ch, n] : counts_) {
      le<std::uint16_t>(counts, ch);
      le<std::uint64_t>(counts, n);
    }
    le<std::uint32_t>(t, static_cast<std::uint32_t>(counts.size()));
    t += counts;
    st.push_back(t);
  }
  for (const ChunkIndex& x : chunks_) {
    std::string t;
    le<std::uint64_t>(t, x.start_time);
    le<std::uint64_t>(t, x.end_time);
    le<std::uint64_t>(t, x.offset);
    le<std::uint64_t>(t, x.length);
    le<std::uint32_t>(t, static_cast<std::uint32_t>(x.index_offsets.size() * 10));
    for (const auto& [ch, off] : x.index_offsets) {
      le<std::uint16_t>(t, ch);
      le<std::uint64_t>(t, off);
    }
    le<std::uint64_t>(t, x.index_length);
    str(t, "");
    le<std::uint64_t>(t, x.size);  // compressed = uncompressed
    le<std::uint64_t>(t, x.size);
    ci.push_back(t);
  }
  group(kSchema, s);
  group(kChannel, c);
  group(kStatistics, st);
  group(kChunkIndex, ci);
  const std::uint64_t offsets_start = out_.size();
  for (const Group& g : groups) {
    std::string t;
    u8(t, g.op);
    le<std::uint64_t>(t, g.start);
    le<std::uint64_t>(t, g.length);
    record(out_, kSummaryOffset, t);
  }
  // The footer's CRC covers the summary from its start through the footer's own fields before it.
  std::string f;
  u8(f, kFooter);
  le<std::uint64_t>(f, 20);
  le<std::uint64_t>(f, summary_start);
  le<std::uint64_t>(f, offsets_start);
  const std::uint32_t summary_crc = crc32(f, crc32(out_.substr(summary_start)));
  out_ += f;
  le<std::uint32_t>(out_, summary_crc);
  out_.append(kMagic, 8);
  return std::move(out_);
}

}  // namespace rlnav::exp
