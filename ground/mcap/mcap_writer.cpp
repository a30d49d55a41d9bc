#include "mcap/mcap_writer.hpp"

#include <cerrno>
#include <algorithm>
#include <cstring>

namespace mcq::ground::mcap {

namespace {
// Little-endian primitives of the specification.
struct Bytes {
  std::vector<std::uint8_t>& out;
  template <typename T>
  void le(T v) {
    for (std::size_t i = 0; i < sizeof(T); ++i) out.push_back(static_cast<std::uint8_t>((v >> (8 * i)) & 0xFFu));
  }
  void u8(std::uint8_t v) { out.push_back(v); }
  void u16(std::uint16_t v) { le(v); }
  void u32(std::uint32_t v) { le(v); }
  void u64(std::uint64_t v) { le(v); }
  void raw(const void* p, std::size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    out.insert(out.end(), b, b + n);
  }
  // String and Bytes fields: uint32 length, then the bytes.
  void str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    raw(s.data(), s.size());
  }
};

std::string systemError() { return std::strerror(errno); }
}  // namespace

McapWriter::McapWriter(const std::string& path, WriterOptions options) : path_(path), options_(std::move(options)) {
  file_ = std::fopen(path_.c_str(), "wb");
  if (!file_) throw McapError("cannot create " + path_ + ": " + systemError());
  std::vector<std::uint8_t> magic(kMagic, kMagic + sizeof kMagic);
  put(magic);
  std::vector<std::uint8_t> body;
  Bytes b{body};
  b.str(options_.profile);
  b.str(options_.library);
  putRecord(Opcode::Header, body);
}

McapWriter::~McapWriter() {
  try {
    finish();
  } catch (const McapError&) {
  }
  if (file_) std::fclose(file_);
}

void McapWriter::check() const {
  if (failed_) throw McapError("cannot write " + path_ + ": an earlier write failed");
  if (finished_) throw McapError("cannot write " + path_ + ": the file is finished");
}

void McapWriter::put(const std::vector<std::uint8_t>& bytes) {
  if (bytes.empty()) return;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    failed_ = true;
    throw McapError("cannot write " + path_ + ": " + systemError());
  }
  offset_ += bytes.size();
}

void McapWriter::putRecord(Opcode op, const std::vector<std::uint8_t>& body) {
  std::vector<std::uint8_t> head;
  Bytes h{head};
  h.u8(static_cast<std::uint8_t>(op));
  h.u64(body.size());
  put(head);
  put(body);
}

std::vector<std::uint8_t> McapWriter::schemaBody(const SchemaRec& s) {
  std::vector<std::uint8_t> body;
  Bytes b{body};
  b.u16(s.id);
  b.str(s.name);
  b.str(s.encoding);
  b.str(s.data);
  return body;
}

std::vector<std::uint8_t> McapWriter::channelBody(const ChannelRec& c) {
  std::vector<std::uint8_t> body;
  Bytes b{body};
  b.u16(c.id);
  b.u16(c.schema_id);
  b.str(c.topic);
  b.str(c.encoding);
  std::vector<std::uint8_t> map;
  Bytes m{map};
  for (const auto& [k, v] : c.metadata) {
    m.str(k);
    m.str(v);
  }
  b.u32(static_cast<std::uint32_t>(map.size()));
  b.raw(map.data(), map.size());
  return body;
}

std::uint16_t McapWriter::addSchema(const std::string& name, const std::string& encoding, const std::string& data) {
  check();
  if (schemas_.size() >= 0xFFFEu) throw McapError(path_ + ": too many schemas");
  SchemaRec s{static_cast<std::uint16_t>(schemas_.size() + 1), name, encoding, data};
  putRecord(Opcode::Schema, schemaBody(s));
  schemas_.push_back(std::move(s));
  return schemas_.back().id;
}

std::uint16_t McapWriter::addChannel(std::uint16_t schema_id, const std::string& topic,
                                     const std::string& message_encoding,
                                     const std::map<std::string, std::string>& metadata) {
  check();
  if (schema_id > schemas_.size()) throw McapError(path_ + ": channel " + topic + " names an unknown schema");
  if (channels_.size() >= 0xFFFEu) throw McapError(path_ + ": too many channels");
  ChannelRec c{static_cast<std::uint16_t>(channels_.size() + 1), schema_id, topic, message_encoding, metadata};
  putRecord(Opcode::Channel, channelBody(c));
  channels_.push_back(std::move(c));
  channel_counts_[channels_.back().id] = 0;
  return channels_.back().id;
}

void McapWriter::write(std::uint16_t channel_id, std::uint64_t log_time, std::uint64_t publish_time,
                       const void* data, std::size_t size) {
  check();
  if (channel_id == 0 || channel_id > channels_.size())
    throw McapError(path_ + ": message on unknown channel " + std::to_string(channel_id));
  ChannelRec& c = channels_[channel_id - 1];
  if (chunk_.empty()) chunk_start_ = chunk_end_ = log_time;
  chunk_start_ = std::min(chunk_start_, log_time);
  chunk_end_ = std::max(chunk_end_, log_time);
  chunk_index_[channel_id].emplace_back(log_time, chunk_.size());
  Bytes b{chunk_};
  b.u8(static_cast<std::uint8_t>(Opcode::Message));
  b.u64(2 + 4 + 8 + 8 + size);
  b.u16(channel_id);
  b.u32(c.next_sequence++);
  b.u64(log_time);
  b.u64(publish_time);
  b.raw(data, size);
  if (message_count_ == 0) start_time_ = end_time_ = log_time;
  start_time_ = std::min(start_time_, log_time);
  end_time_ = std::max(end_time_, log_time);
  ++message_count_;
  ++channel_counts_[channel_id];
  if (chunk_.size() >= options_.chunk_size) closeChunk();
}

void McapWriter::closeChunk() {
  if (chunk_.empty()) return;
  ChunkIndexRec idx{};
  idx.start_time = chunk_start_;
  idx.end_time = chunk_end_;
  idx.chunk_offset = offset_;
  idx.size = chunk_.size();
  std::vector<std::uint8_t> head;
  Bytes h{head};
  h.u64(chunk_start_);
  h.u64(chunk_end_);
  h.u64(chunk_.size());  // uncompressed size
  h.u32(0);              // uncompressed CRC: not computed
  h.str("");             // no compression
  h.u64(chunk_.size());  // records, as Bytes with a uint64 length
  std::vector<std::uint8_t> rec;
  Bytes r{rec};
  r.u8(static_cast<std::uint8_t>(Opcode::Chunk));
  r.u64(head.size() + chunk_.size());
  put(rec);
  put(head);
  put(chunk_);
  idx.chunk_length = offset_ - idx.chunk_offset;
  const std::uint64_t index_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    idx.index_offsets[channel] = offset_;
    std::vector<std::uint8_t> body;
    Bytes b{body};
    b.u16(channel);
    b.u32(static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      b.u64(t);
      b.u64(off);
    }
    putRecord(Opcode::MessageIndex, body);
  }
  idx.index_length = offset_ - index_start;
  chunk_indexes_.push_back(std::move(idx));
  chunk_.clear();
  chunk_index_.clear();
  // A full disk shows here at the latest, not only at the end.
  if (std::fflush(file_) != 0) {
    failed_ = true;
    throw McapError("cannot write " + path_ + ": " + systemError());
  }
}

std::uint64_t McapWriter::messageCount(std::uint16_t channel_id) const {
  auto it = channel_counts_.find(channel_id);
  return it == channel_counts_.end() ? 0 : it->second;
}

void McapWriter::finish() {
  if (finished_) return;
  if (failed_) throw McapError("cannot finish " + path_ + ": an earlier write failed");
  closeChunk();
  {
    std::vector<std::uint8_t> body;
    Bytes b{body};
    b.u32(0);  // data section CRC: not computed
    putRecord(Opcode::DataEnd, body);
  }
  struct Group {
    Opcode op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  const std::uint64_t summary_start = offset_;
  auto group = [&](Opcode op, auto&& write_records) {
    const std::uint64_t start = offset_;
    write_records();
    if (offset_ > start) groups.push_back({op, start, offset_ - start});
  };
  group(Opcode::Schema, [&] {
    for (const auto& s : schemas_) putRecord(Opcode::Schema, schemaBody(s));
  });
  group(Opcode::Channel, [&] {
    for (const auto& c : channels_) putRecord(Opcode::Channel, channelBody(c));
  });
  group(Opcode::Statistics, [&] {
    std::vector<std::uint8_t> body;
    Bytes b{body};
    b.u64(message_count_);
    b.u16(static_cast<std::uint16_t>(schemas_.size()));
    b.u32(static_cast<std::uint32_t>(channels_.size()));
    b.u32(0);  // attachments
    b.u32(0);  // metadata
    b.u32(static_cast<std::uint32_t>(chunk_indexes_.size()));
    b.u64(start_time_);
    b.u64(end_time_);
    b.u32(static_cast<std::uint32_t>(channel_counts_.size() * 10));
    for (const auto& [id, n] : channel_counts_) {
      b.u16(id);
      b.u64(n);
    }
    putRecord(Opcode::Statistics, body);
  });
  group(Opcode::ChunkIndex, [&] {
    for (const auto& c : chunk_indexes_) {
      std::vector<std::uint8_t> body;
      Bytes b{body};
      b.u64(c.start_time);
      b.u64(c.end_time);
      b.u64(c.chunk_offset);
      b.u64(c.chunk_length);
      b.u32(static_cast<std::uint32_t>(c.index_offsets.size() * 10));
      for (const auto& [id, off] : c.index_offsets) {
        b.u16(id);
        b.u64(off);
      }
      b.u64(c.index_length);
      b.str("");
      b.u64(c.size);  // compressed size = uncompressed size
      b.u64(c.size);
      putRecord(Opcode::ChunkIndex, body);
    }
  });
  const std::uint64_t summary_offset_start = offset_;
  for (const auto& g : groups) {
    std::vector<std::uint8_t> body;
    Bytes b{body};
    b.u8(static_cast<std::uint8_t>(g.op));
    b.u64(g.start);
    b.u64(g.length);
    putRecord(Opcode::SummaryOffset, body);
  }
  {
    std::vector<std::uint8_t> body;
    Bytes b{body};
    b.u64(summary_start);
    b.u64(summary_offset_start);
    b.u32(0);  // summary CRC: not computed
    putRecord(Opcode::Footer, body);
  }
  put(std::vector<std::uint8_t>(kMagic, kMagic + sizeof kMagic));
  finished_ = true;
  const int rc = std::fclose(file_);
  file_ = nullptr;
  if (rc != 0) {
    failed_ = true;
    throw McapError("cannot write " + path_ + ": " + systemError());
  }
}

}  // namespace mcq::ground::mcap
