#pragma once
// A small MCAP v1 writer (https://mcap.dev/spec), without DDS: the mission
// log `mission.mcap` of `mcq_ground record` (docs/mcap.md).
//
// Why a writer of our own: no Debian package offers an MCAP C++ library, and
// the part of the format a recorder needs is small. What it writes:
//
//   magic, Header,
//   [Schema | Channel]* as they are added, Chunk (uncompressed) + its
//   MessageIndex records, ..., DataEnd,
//   summary: Schema*, Channel*, Statistics, ChunkIndex*,
//   summary offsets: one SummaryOffset per group, Footer, magic.
//
// Chunks are closed when they reach `chunk_size` bytes (and at finish()), so
// memory stays bounded and indexed readers (Foxglove, @mcap/core's
// McapIndexedReader) seek by time. CRCs are written as 0, which the
// specification defines as "not computed". Every failure to write throws
// McapError naming the file; after one the writer writes nothing more.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace mcq::ground::mcap {

class McapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Record opcodes of the specification.
enum class Opcode : std::uint8_t {
  Header = 0x01,
  Footer = 0x02,
  Schema = 0x03,
  Channel = 0x04,
  Message = 0x05,
  Chunk = 0x06,
  MessageIndex = 0x07,
  ChunkIndex = 0x08,
  Statistics = 0x0B,
  SummaryOffset = 0x0E,
  DataEnd = 0x0F,
};

// The 8 bytes at both ends of a file.
inline constexpr char kMagic[8] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};

struct WriterOptions {
  std::string profile;               // Header.profile ("" : none of the well-known ones)
  std::string library = "mcq_mcap_writer";
  std::size_t chunk_size = 1u << 20;  // close a chunk once it holds this many bytes
};

class McapWriter {
 public:
  // Creates (truncates) `path` and writes the magic and the Header.
  McapWriter(const std::string& path, WriterOptions options = {});
  // Finishes the file if finish() was not called (errors are swallowed there:
  // call finish() to see them).
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // Ids start at 1 (a channel with schema id 0 has no schema).
  std::uint16_t addSchema(const std::string& name, const std::string& encoding, const std::string& data);
  std::uint16_t addChannel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                           const std::map<std::string, std::string>& metadata = {});
  // One message; times in ns. The sequence number is the channel's own count.
  void write(std::uint16_t channel_id, std::uint64_t log_time, std::uint64_t publish_time, const void* data,
             std::size_t size);
  // Closes the open chunk and writes DataEnd, the summary and the Footer.
  // Idempotent.
  void finish();

  const std::string& path() const { return path_; }
  bool finished() const { return finished_; }
  std::uint64_t messageCount() const { return message_count_; }
  std::uint64_t messageCount(std::uint16_t channel_id) const;

 private:
  struct SchemaRec {
    std::uint16_t id;
    std::string name, encoding, data;
  };
  struct ChannelRec {
    std::uint16_t id, schema_id;
    std::string topic, encoding;
    std::map<std::string, std::string> metadata;
    std::uint32_t next_sequence = 0;
  };
  struct ChunkIndexRec {
    std::uint64_t start_time, end_time, chunk_offset, chunk_length;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
    std::uint64_t index_length, size;
  };

  void check() const;
  void put(const std::vector<std::uint8_t>& bytes);
  void putRecord(Opcode op, const std::vector<std::uint8_t>& body);
  void closeChunk();
  static std::vector<std::uint8_t> schemaBody(const SchemaRec& s);
  static std::vector<std::uint8_t> channelBody(const ChannelRec& c);

  std::string path_;
  WriterOptions options_;
  std::FILE* file_ = nullptr;
  std::uint64_t offset_ = 0;  // bytes written so far
  bool finished_ = false;
  bool failed_ = false;
  std::vector<SchemaRec> schemas_;
  std::vector<ChannelRec> channels_;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::uint64_t message_count_ = 0;
  std::uint64_t start_time_ = 0, end_time_ = 0;
  // The open chunk: its records and, per channel, (log_time, offset in records).
  std::vector<std::uint8_t> chunk_;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::vector<ChunkIndexRec> chunk_indexes_;
};

}  // namespace mcq::ground::mcap
