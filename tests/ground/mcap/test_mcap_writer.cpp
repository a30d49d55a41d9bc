// The MCAP writer read back by a small reader of the specification's records:
// magic at both ends, every record's opcode and length, the chunks' messages,
// the summary (schemas, channels, statistics with per-channel counts, chunk
// indexes) and the summary offsets the footer points to.
#include "mcap/mcap_writer.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace mcap = mcq::ground::mcap;
namespace fs = std::filesystem;
using mcap::Opcode;

namespace {

struct Record {
  std::uint8_t op;
  std::uint64_t offset;  // of the opcode byte
  std::vector<std::uint8_t> body;
};

// Little-endian fields of a record body, read in order.
struct Cursor {
  const std::vector<std::uint8_t>& b;
  std::size_t at = 0;
  template <typename T>
  T le() {
    if (at + sizeof(T) > b.size()) throw std::runtime_error("field beyond the record");
    T v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) v |= static_cast<T>(static_cast<T>(b[at + i]) << (8 * i));
    at += sizeof(T);
    return v;
  }
  std::string str() {
    const auto n = le<std::uint32_t>();
    if (at + n > b.size()) throw std::runtime_error("string beyond the record");
    std::string s(b.begin() + static_cast<long>(at), b.begin() + static_cast<long>(at + n));
    at += n;
    return s;
  }
};

std::vector<std::uint8_t> readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Splits bytes [from, to) into records; fails the test on a record that
// runs past the end.
std::vector<Record> records(const std::vector<std::uint8_t>& f, std::size_t from, std::size_t to) {
  std::vector<Record> out;
  std::size_t at = from;
  while (at < to) {
    EXPECT_LE(at + 9, to) << "record header beyond the end at " << at;
    if (at + 9 > to) break;
    Cursor c{f, at + 1};
    const auto len = c.le<std::uint64_t>();
    EXPECT_LE(at + 9 + len, to) << "record at " << at << " runs past the end";
    if (at + 9 + len > to) break;
    out.push_back({f[at], at, std::vector<std::uint8_t>(f.begin() + static_cast<long>(at + 9),
                                                        f.begin() + static_cast<long>(at + 9 + len))});
    at += 9 + len;
  }
  return out;
}

struct Message {
  std::uint16_t channel;
  std::uint32_t sequence;
  std::uint64_t log_time, publish_time;
  std::string data;
};

Message message(const std::vector<std::uint8_t>& body) {
  Cursor c{body};
  Message m;
  m.channel = c.le<std::uint16_t>();
  m.sequence = c.le<std::uint32_t>();
  m.log_time = c.le<std::uint64_t>();
  m.publish_time = c.le<std::uint64_t>();
  m.data.assign(body.begin() + static_cast<long>(c.at), body.end());
  return m;
}

class McapWriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mcq_mcap_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                                        "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// Two channels, 5 and 3 messages, chunks small enough that there are several.
std::string writeTwoChannels(const fs::path& path, std::size_t chunk_size) {
  mcap::WriterOptions opt;
  opt.chunk_size = chunk_size;
  mcap::McapWriter w(path.string(), opt);
  const auto s1 = w.addSchema("mcq::msg::A", "omgidl", "module mcq { module msg { struct A { long x; }; }; };");
  const auto s2 = w.addSchema("mcq::msg::B", "omgidl", "module mcq { module msg { struct B { double y; }; }; };");
  const auto a = w.addChannel(s1, "mcq/a", "cdr", {{"qos", "mcq.control"}});
  const auto b = w.addChannel(s2, "mcq/b", "cdr");
  for (int i = 0; i < 5; ++i) {
    const std::string payload = "a" + std::to_string(i);
    w.write(a, 1000 + static_cast<std::uint64_t>(i) * 10, 50 + static_cast<std::uint64_t>(i), payload.data(),
            payload.size());
    if (i < 3) {
      const std::string pb(100, static_cast<char>('0' + i));
      w.write(b, 1005 + static_cast<std::uint64_t>(i) * 10, 0, pb.data(), pb.size());
    }
  }
  EXPECT_EQ(w.messageCount(), 8u);
  EXPECT_EQ(w.messageCount(a), 5u);
  EXPECT_EQ(w.messageCount(b), 3u);
  w.finish();
  w.finish();  // idempotent
  return path.string();
}

}  // namespace

TEST_F(McapWriterTest, RecordsMagicSummaryAndCountsReadBack) {
  const auto path = writeTwoChannels(dir_ / "two.mcap", 150);
  const auto f = readAll(path);
  ASSERT_GT(f.size(), 16u);
  ASSERT_EQ(0, std::memcmp(f.data(), mcap::kMagic, 8));
  ASSERT_EQ(0, std::memcmp(f.data() + f.size() - 8, mcap::kMagic, 8));

  const auto recs = records(f, 8, f.size() - 8);
  ASSERT_GE(recs.size(), 3u);
  EXPECT_EQ(recs.front().op, static_cast<std::uint8_t>(Opcode::Header));
  {
    Cursor c{recs.front().body};
    EXPECT_EQ(c.str(), "");
    EXPECT_EQ(c.str(), "mcq_mcap_writer");
  }
  ASSERT_EQ(recs.back().op, static_cast<std::uint8_t>(Opcode::Footer));
  ASSERT_EQ(recs.back().body.size(), 20u);
  Cursor footer{recs.back().body};
  const auto summary_start = footer.le<std::uint64_t>();
  const auto summary_offset_start = footer.le<std::uint64_t>();

  // Data section: schemas and channels before the chunks, DataEnd last.
  std::vector<Message> messages;
  std::map<std::uint16_t, std::string> topics;
  std::size_t chunks = 0, indexes = 0;
  bool data_end = false;
  for (const auto& r : recs) {
    if (r.offset >= summary_start) break;
    ASSERT_FALSE(data_end) << "record after DataEnd in the data section";
    switch (static_cast<Opcode>(r.op)) {
      case Opcode::Header: break;
      case Opcode::Schema: break;
      case Opcode::Channel: {
        Cursor c{r.body};
        const auto id = c.le<std::uint16_t>();
        c.le<std::uint16_t>();
        topics[id] = c.str();
        break;
      }
      case Opcode::Chunk: {
        ++chunks;
        Cursor c{r.body};
        const auto t0 = c.le<std::uint64_t>(), t1 = c.le<std::uint64_t>();
        const auto size = c.le<std::uint64_t>();
        EXPECT_EQ(c.le<std::uint32_t>(), 0u);
        EXPECT_EQ(c.str(), "");
        const auto n = c.le<std::uint64_t>();
        EXPECT_EQ(n, size);
        ASSERT_EQ(c.at + n, r.body.size());
        for (const auto& inner : records(r.body, c.at, r.body.size())) {
          ASSERT_EQ(inner.op, static_cast<std::uint8_t>(Opcode::Message));
          messages.push_back(message(inner.body));
          EXPECT_GE(messages.back().log_time, t0);
          EXPECT_LE(messages.back().log_time, t1);
          ASSERT_TRUE(topics.count(messages.back().channel)) << "message before its channel";
        }
        break;
      }
      case Opcode::MessageIndex: ++indexes; break;
      case Opcode::DataEnd:
        EXPECT_EQ(r.body.size(), 4u);
        data_end = true;
        break;
      default: ADD_FAILURE() << "unexpected opcode " << int(r.op) << " in the data section";
    }
  }
  EXPECT_TRUE(data_end);
  EXPECT_GE(chunks, 3u);  // 150-byte chunks: the 100-byte messages split them
  EXPECT_GE(indexes, chunks);
  ASSERT_EQ(messages.size(), 8u);
  ASSERT_EQ(topics.size(), 2u);
  EXPECT_EQ(topics[1], "mcq/a");
  EXPECT_EQ(topics[2], "mcq/b");
  std::map<std::uint16_t, std::uint32_t> next_seq;
  for (const auto& m : messages) {
    EXPECT_EQ(m.sequence, next_seq[m.channel]++);
    if (m.channel == 1) {
      EXPECT_EQ(m.data, "a" + std::to_string(m.sequence));
      EXPECT_EQ(m.publish_time, 50 + m.sequence);
    } else {
      EXPECT_EQ(m.data, std::string(100, static_cast<char>('0' + m.sequence)));
    }
  }

  // Summary section: Schema x2, Channel x2, Statistics, ChunkIndex per chunk.
  std::map<std::uint8_t, int> summary_ops;
  std::map<std::uint8_t, std::pair<std::uint64_t, std::uint64_t>> group_bounds;
  std::map<std::uint8_t, std::pair<std::uint64_t, std::uint64_t>> offsets;
  for (const auto& r : recs) {
    if (r.offset < summary_start || r.op == static_cast<std::uint8_t>(Opcode::Footer)) continue;
    if (r.offset < summary_offset_start) {
      ++summary_ops[r.op];
      auto& g = group_bounds.try_emplace(r.op, r.offset, 0).first->second;
      g.second = r.offset + 9 + r.body.size() - g.first;
    } else {
      ASSERT_EQ(r.op, static_cast<std::uint8_t>(Opcode::SummaryOffset));
      Cursor c{r.body};
      const auto op = c.le<std::uint8_t>();
      const auto start = c.le<std::uint64_t>();
      offsets[op] = {start, c.le<std::uint64_t>()};
    }
    if (r.op == static_cast<std::uint8_t>(Opcode::Statistics)) {
      Cursor c{r.body};
      EXPECT_EQ(c.le<std::uint64_t>(), 8u);   // messages
      EXPECT_EQ(c.le<std::uint16_t>(), 2u);   // schemas
      EXPECT_EQ(c.le<std::uint32_t>(), 2u);   // channels
      EXPECT_EQ(c.le<std::uint32_t>(), 0u);   // attachments
      EXPECT_EQ(c.le<std::uint32_t>(), 0u);   // metadata
      EXPECT_EQ(c.le<std::uint32_t>(), chunks);
      EXPECT_EQ(c.le<std::uint64_t>(), 1000u);  // first log time
      EXPECT_EQ(c.le<std::uint64_t>(), 1040u);  // last
      EXPECT_EQ(c.le<std::uint32_t>(), 20u);    // map bytes: 2 x (u16 + u64)
      std::map<std::uint16_t, std::uint64_t> counts;
      for (int i = 0; i < 2; ++i) {
        const auto id = c.le<std::uint16_t>();
        counts[id] = c.le<std::uint64_t>();
      }
      EXPECT_EQ(counts[1], 5u);
      EXPECT_EQ(counts[2], 3u);
      EXPECT_EQ(c.at, r.body.size());
    }
    if (r.op == static_cast<std::uint8_t>(Opcode::ChunkIndex)) {
      Cursor c{r.body};
      c.le<std::uint64_t>();
      c.le<std::uint64_t>();
      const auto chunk_offset = c.le<std::uint64_t>();
      EXPECT_EQ(f.at(chunk_offset), static_cast<std::uint8_t>(Opcode::Chunk));
      const auto chunk_length = c.le<std::uint64_t>();
      EXPECT_EQ(f.at(chunk_offset + chunk_length), static_cast<std::uint8_t>(Opcode::MessageIndex));
      const auto map_len = c.le<std::uint32_t>();
      for (std::uint32_t k = 0; k < map_len / 10; ++k) {
        c.le<std::uint16_t>();
        EXPECT_EQ(f.at(c.le<std::uint64_t>()), static_cast<std::uint8_t>(Opcode::MessageIndex));
      }
    }
  }
  EXPECT_EQ(summary_ops[static_cast<std::uint8_t>(Opcode::Schema)], 2);
  EXPECT_EQ(summary_ops[static_cast<std::uint8_t>(Opcode::Channel)], 2);
  EXPECT_EQ(summary_ops[static_cast<std::uint8_t>(Opcode::Statistics)], 1);
  EXPECT_EQ(summary_ops[static_cast<std::uint8_t>(Opcode::ChunkIndex)], static_cast<int>(chunks));
  // Each summary offset spans exactly its group.
  EXPECT_EQ(offsets, group_bounds);
}

TEST_F(McapWriterTest, EmptyFileIsValid) {
  const auto path = (dir_ / "empty.mcap").string();
  { mcap::McapWriter w(path); }  // the destructor finishes it
  const auto f = readAll(path);
  ASSERT_EQ(0, std::memcmp(f.data() + f.size() - 8, mcap::kMagic, 8));
  const auto recs = records(f, 8, f.size() - 8);
  ASSERT_FALSE(recs.empty());
  EXPECT_EQ(recs.back().op, static_cast<std::uint8_t>(Opcode::Footer));
  std::size_t data_end = 0;
  for (const auto& r : recs) data_end += r.op == static_cast<std::uint8_t>(Opcode::DataEnd);
  EXPECT_EQ(data_end, 1u);
}

TEST_F(McapWriterTest, UnwritableFileIsNamed) {
  const auto path = (dir_ / "no-such-dir" / "m.mcap").string();
  try {
    mcap::McapWriter w(path);
    FAIL() << "no error";
  } catch (const mcap::McapError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST_F(McapWriterTest, FullDiskIsNamedAndStopsTheFile) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this system";
  mcap::WriterOptions opt;
  opt.chunk_size = 1;  // every message closes (and flushes) a chunk
  mcap::McapWriter w("/dev/full", opt);
  const auto ch = w.addChannel(0, "t", "cdr");
  const std::string big(1 << 16, 'x');
  try {
    w.write(ch, 1, 1, big.data(), big.size());
    w.finish();
    FAIL() << "no error on a full disk";
  } catch (const mcap::McapError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
  }
  EXPECT_THROW(w.write(ch, 2, 2, big.data(), big.size()), mcap::McapError);
}

TEST_F(McapWriterTest, UnknownChannelIsRefused) {
  mcap::McapWriter w((dir_ / "bad.mcap").string());
  EXPECT_THROW(w.write(3, 1, 1, "x", 1), mcap::McapError);
  EXPECT_THROW(w.addChannel(7, "t", "cdr"), mcap::McapError);
}
