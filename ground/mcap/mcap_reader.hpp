#pragma once
// A small MCAP v1 reader (https://mcap.dev/spec), without DDS: reads a
// mission.mcap back message by message, in file order, for `mcq_ground
// replay` (docs/mcap.md). It reads what mcap_writer.hpp writes and any file
// of the same shape: top-level or uncompressed-chunk Schema, Channel and
// Message records; the summary section is not needed. A compressed chunk, a
// truncated record or a message of an unknown channel throws McapError
// naming the file and the byte offset. Memory: one chunk at a time.
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "mcap/mcap_writer.hpp"  // McapError, Opcode, kMagic

namespace mcq::ground::mcap {

struct SchemaInfo {
  std::uint16_t id = 0;
  std::string name, encoding, data;
};

struct ChannelInfo {
  std::uint16_t id = 0, schema_id = 0;
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};

struct MessageView {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0, publish_time = 0;
  const std::uint8_t* data = nullptr;  // valid until the next call of next()
  std::size_t size = 0;
};

class McapReader {
 public:
  // Opens the file and checks the leading magic. Throws McapError naming it.
  explicit McapReader(const std::string& path);
  ~McapReader();
  McapReader(const McapReader&) = delete;
  McapReader& operator=(const McapReader&) = delete;

  // The next message in file order; false at DataEnd, the Footer or the end
  // of the file. Schemas and channels met on the way are kept.
  bool next(MessageView& out);

  const std::map<std::uint16_t, ChannelInfo>& channels() const { return channels_; }
  const std::map<std::uint16_t, SchemaInfo>& schemas() const { return schemas_; }
  const std::string& path() const { return path_; }

 private:
  // Reads one top-level record into body_; false at the end of the file.
  bool readRecord(std::uint8_t& op);
  // Handles a Schema/Channel/Message body; true (and out set) for a message.
  bool handle(std::uint8_t op, const std::uint8_t* body, std::size_t size, MessageView& out, std::uint64_t offset);
  [[noreturn]] void fail(const std::string& what, std::uint64_t offset) const;

  std::string path_;
  std::FILE* file_ = nullptr;
  std::uint64_t size_ = 0;          // of the file
  std::uint64_t offset_ = 0;        // of the next top-level record
  std::uint64_t record_offset_ = 0; // of the record in body_
  std::vector<std::uint8_t> body_;
  // The open chunk's records and the read position in them.
  std::vector<std::uint8_t> chunk_;
  std::size_t chunk_pos_ = 0;
  std::uint64_t chunk_offset_ = 0;
  bool done_ = false;
  std::map<std::uint16_t, ChannelInfo> channels_;
  std::map<std::uint16_t, SchemaInfo> schemas_;
};

}  // namespace mcq::ground::mcap
