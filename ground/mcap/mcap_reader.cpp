#include "mcap/mcap_reader.hpp"

#include <cerrno>
#include <cstring>
#include <limits>

namespace mcq::ground::mcap {

namespace {

// Little-endian fields of a record body, bounds-checked.
class Cursor {
 public:
  Cursor(const std::uint8_t* p, std::size_t n) : p_(p), n_(n) {}
  bool u16(std::uint16_t& v) { return fixed(v); }
  bool u32(std::uint32_t& v) { return fixed(v); }
  bool u64(std::uint64_t& v) { return fixed(v); }
  bool bytes(std::string& s) {  // u32 length + bytes (strings and Schema.data)
    std::uint32_t len = 0;
    if (!u32(len) || len > n_ - i_) return false;
    s.assign(reinterpret_cast<const char*>(p_ + i_), len);
    i_ += len;
    return true;
  }
  bool map(std::map<std::string, std::string>& m) {
    std::uint32_t len = 0;
    if (!u32(len) || len > n_ - i_) return false;
    Cursor inner(p_ + i_, len);
    i_ += len;
    while (inner.i_ < inner.n_) {
      std::string k, v;
      if (!inner.bytes(k) || !inner.bytes(v)) return false;
      m[k] = v;
    }
    return true;
  }
  const std::uint8_t* here() const { return p_ + i_; }
  std::size_t left() const { return n_ - i_; }
  void skip(std::size_t k) { i_ += k; }

 private:
  template <typename T>
  bool fixed(T& v) {
    if (n_ - i_ < sizeof(T)) return false;
    v = 0;
    for (std::size_t k = 0; k < sizeof(T); ++k) v = static_cast<T>(v | (static_cast<T>(p_[i_ + k]) << (8 * k)));
    i_ += sizeof(T);
    return true;
  }
  const std::uint8_t* p_;
  std::size_t n_;
  std::size_t i_ = 0;
};

// A record may not claim more than this (a corrupt length must not allocate the disk's size).
constexpr std::uint64_t kMaxRecord = 1ull << 32;

}  // namespace

McapReader::McapReader(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "rb");
  if (!file_) throw McapError("cannot open " + path + ": " + std::strerror(errno));
  char magic[8];
  if (std::fread(magic, 1, 8, file_) != 8 || std::memcmp(magic, kMagic, 8) != 0) {
    std::fclose(file_);
    file_ = nullptr;
    throw McapError(path + " is not an MCAP file (no magic at its start)");
  }
  offset_ = 8;
  // The file's size bounds every record length before anything is allocated.
  const long end = std::fseek(file_, 0, SEEK_END) == 0 ? std::ftell(file_) : -1L;
  size_ = end < 0 ? 0 : static_cast<std::uint64_t>(end);
  if (end < 8 || std::fseek(file_, 8, SEEK_SET) != 0) {
    std::fclose(file_);
    file_ = nullptr;
    throw McapError("cannot seek in " + path);
  }
}

McapReader::~McapReader() {
  if (file_) std::fclose(file_);
}

void McapReader::fail(const std::string& what, std::uint64_t offset) const {
  throw McapError(path_ + ": " + what + " (record at byte " + std::to_string(offset) + ")");
}

bool McapReader::readRecord(std::uint8_t& op) {
  std::uint8_t head[9];
  const std::size_t got = std::fread(head, 1, 9, file_);
  if (got == 0) return false;
  record_offset_ = offset_;
  if (got != 9) fail("truncated record header", offset_);
  op = head[0];
  std::uint64_t len = 0;
  for (int k = 0; k < 8; ++k) len |= static_cast<std::uint64_t>(head[1 + k]) << (8 * k);
  if (len > kMaxRecord) fail("record length " + std::to_string(len) + " is not plausible", offset_);
  if (len > size_ - offset_ - 9)
    fail("truncated record (" + std::to_string(len) + " bytes expected, " + std::to_string(size_ - offset_ - 9) +
             " left in the file)",
         offset_);
  body_.resize(static_cast<std::size_t>(len));
  if (len > 0 && std::fread(body_.data(), 1, body_.size(), file_) != body_.size())
    fail("truncated record (" + std::to_string(len) + " bytes expected)", offset_);
  offset_ += 9 + len;
  return true;
}

bool McapReader::handle(std::uint8_t op, const std::uint8_t* body, std::size_t size, MessageView& out,
                        std::uint64_t offset) {
  Cursor c(body, size);
  switch (static_cast<Opcode>(op)) {
    case Opcode::Schema: {
      SchemaInfo s;
      if (!c.u16(s.id) || !c.bytes(s.name) || !c.bytes(s.encoding) || !c.bytes(s.data)) fail("bad Schema record", offset);
      schemas_[s.id] = std::move(s);
      return false;
    }
    case Opcode::Channel: {
      ChannelInfo ch;
      if (!c.u16(ch.id) || !c.u16(ch.schema_id) || !c.bytes(ch.topic) || !c.bytes(ch.message_encoding) ||
          !c.map(ch.metadata))
        fail("bad Channel record", offset);
      channels_[ch.id] = std::move(ch);
      return false;
    }
    case Opcode::Message: {
      if (!c.u16(out.channel_id) || !c.u32(out.sequence) || !c.u64(out.log_time) || !c.u64(out.publish_time))
        fail("bad Message record", offset);
      if (!channels_.count(out.channel_id))
        fail("message of channel " + std::to_string(out.channel_id) + ", which no Channel record announced", offset);
      out.data = c.here();
      out.size = c.left();
      return true;
    }
    default:
      return false;  // indexes, statistics, attachments, metadata: not needed to replay
  }
}

bool McapReader::next(MessageView& out) {
  for (;;) {
    // Inside a chunk: its records first.
    while (chunk_pos_ < chunk_.size()) {
      const std::uint64_t at = chunk_offset_;
      if (chunk_.size() - chunk_pos_ < 9) fail("truncated record in a chunk", at);
      const std::uint8_t op = chunk_[chunk_pos_];
      std::uint64_t len = 0;
      for (int k = 0; k < 8; ++k) len |= static_cast<std::uint64_t>(chunk_[chunk_pos_ + 1 + k]) << (8 * k);
      if (len > chunk_.size() - chunk_pos_ - 9) fail("a record runs past its chunk's end", at);
      const std::uint8_t* body = chunk_.data() + chunk_pos_ + 9;
      chunk_pos_ += 9 + static_cast<std::size_t>(len);
      if (handle(op, body, static_cast<std::size_t>(len), out, at)) return true;
    }
    if (done_) return false;
    std::uint8_t op = 0;
    if (!readRecord(op)) return false;
    switch (static_cast<Opcode>(op)) {
      case Opcode::Chunk: {
        Cursor c(body_.data(), body_.size());
        std::uint64_t start = 0, end = 0, size = 0, records = 0;
        std::uint32_t crc = 0;
        std::string compression;
        if (!c.u64(start) || !c.u64(end) || !c.u64(size) || !c.u32(crc) || !c.bytes(compression) || !c.u64(records) ||
            records > c.left())
          fail("bad Chunk record", record_offset_);
        if (!compression.empty())
          fail("chunk compressed with '" + compression + "': only uncompressed chunks are read", record_offset_);
        chunk_.assign(c.here(), c.here() + records);
        chunk_pos_ = 0;
        chunk_offset_ = record_offset_;
        break;
      }
      case Opcode::DataEnd:
      case Opcode::Footer:
        done_ = true;  // the summary repeats schemas and channels only
        return false;
      default:
        if (handle(op, body_.data(), body_.size(), out, record_offset_)) return true;
    }
  }
}

}  // namespace mcq::ground::mcap
