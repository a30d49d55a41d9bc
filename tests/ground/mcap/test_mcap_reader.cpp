// The MCAP reader (mcap/mcap_reader.hpp) on files of the writer and on broken
// ones: every message back in order with its channel, times and bytes;
// truncation, a compressed chunk and a foreign file refused by name.
#include "mcap/mcap_reader.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace mcap = mcq::ground::mcap;
namespace fs = std::filesystem;

namespace {

fs::path tempFile(const std::string& name) {
  return fs::temp_directory_path() / ("mcq_mcap_reader_" + std::to_string(::getpid()) + "_" + name);
}

std::string errorOf(const fs::path& p) {
  try {
    mcap::McapReader r(p.string());
    mcap::MessageView m;
    while (r.next(m)) {
    }
  } catch (const mcap::McapError& e) {
    return e.what();
  }
  return "";
}

TEST(McapReader, ReadsBackEveryMessageOfTheWriterInOrder) {
  const auto path = tempFile("round.mcap");
  mcap::WriterOptions opts;
  opts.chunk_size = 4096;  // many chunks
  {
    mcap::McapWriter w(path.string(), opts);
    const auto s = w.addSchema("mcq::msg::A", "omgidl", "struct A { long x; };");
    const auto a = w.addChannel(s, "mcq/a", "cdr", {{"qos_profile", "mcq.status"}});
    const auto b = w.addChannel(s, "mcq/b", "cdr", {});
    for (std::uint32_t i = 0; i < 3000; ++i) {
      std::vector<std::uint8_t> data(i % 50, static_cast<std::uint8_t>(i));
      w.write(i % 3 ? a : b, 1000 + i, 5 * i, data.data(), data.size());
    }
    w.finish();
  }
  mcap::McapReader r(path.string());
  mcap::MessageView m;
  std::uint32_t n = 0;
  while (r.next(m)) {
    ASSERT_EQ(m.log_time, 1000u + n);
    ASSERT_EQ(m.publish_time, 5u * n);
    ASSERT_EQ(m.size, n % 50u);
    if (m.size) {
      ASSERT_EQ(m.data[0], static_cast<std::uint8_t>(n));
    }
    ASSERT_EQ(r.channels().at(m.channel_id).topic, n % 3 ? "mcq/a" : "mcq/b");
    ++n;
  }
  EXPECT_EQ(n, 3000u);
  ASSERT_EQ(r.channels().size(), 2u);
  const auto& a = r.channels().begin()->second;
  EXPECT_EQ(a.message_encoding, "cdr");
  EXPECT_EQ(a.metadata.at("qos_profile"), "mcq.status");
  EXPECT_EQ(r.schemas().at(a.schema_id).name, "mcq::msg::A");
  EXPECT_EQ(r.schemas().at(a.schema_id).data, "struct A { long x; };");
  EXPECT_FALSE(r.next(m)) << "stays at the end";

  // Cut in the middle: what came before is read, then the cut is named.
  const auto cut = tempFile("cut.mcap");
  fs::copy_file(path, cut, fs::copy_options::overwrite_existing);
  fs::resize_file(cut, fs::file_size(path) / 2);
  const std::string e = errorOf(cut);
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
  EXPECT_NE(e.find(cut.string()), std::string::npos) << e;
  fs::remove(path);
  fs::remove(cut);
}

// A hand-made file: magic, then one record.
void writeWithRecord(const fs::path& p, std::uint8_t op, const std::vector<std::uint8_t>& body) {
  std::ofstream f(p, std::ios::binary);
  f.write(mcap::kMagic, 8);
  f.put(static_cast<char>(op));
  for (int k = 0; k < 8; ++k) f.put(static_cast<char>((body.size() >> (8 * k)) & 0xff));
  f.write(reinterpret_cast<const char*>(body.data()), static_cast<std::streamsize>(body.size()));
}

void le(std::vector<std::uint8_t>& b, std::uint64_t v, int n) {
  for (int k = 0; k < n; ++k) b.push_back(static_cast<std::uint8_t>((v >> (8 * k)) & 0xff));
}

TEST(McapReader, RefusesWhatItCannotReadByName) {
  const auto p = tempFile("bad.mcap");
  std::ofstream(p) << "t_s,x\n0,1\n";
  EXPECT_NE(errorOf(p).find("is not an MCAP file"), std::string::npos) << errorOf(p);

  std::vector<std::uint8_t> chunk;
  le(chunk, 0, 8);
  le(chunk, 0, 8);
  le(chunk, 0, 8);
  le(chunk, 0, 4);
  le(chunk, 4, 4);
  for (char ch : std::string("zstd")) chunk.push_back(static_cast<std::uint8_t>(ch));
  le(chunk, 0, 8);
  writeWithRecord(p, static_cast<std::uint8_t>(mcap::Opcode::Chunk), chunk);
  EXPECT_NE(errorOf(p).find("compressed with 'zstd'"), std::string::npos) << errorOf(p);

  std::vector<std::uint8_t> msg;
  le(msg, 7, 2);
  le(msg, 0, 4);
  le(msg, 1, 8);
  le(msg, 1, 8);
  writeWithRecord(p, static_cast<std::uint8_t>(mcap::Opcode::Message), msg);
  EXPECT_NE(errorOf(p).find("channel 7, which no Channel record announced"), std::string::npos) << errorOf(p);

  std::vector<std::uint8_t> huge;
  writeWithRecord(p, static_cast<std::uint8_t>(mcap::Opcode::Schema), huge);
  {
    // A length field of 2^60: refused before any allocation.
    std::ofstream f(p, std::ios::binary);
    f.write(mcap::kMagic, 8);
    f.put(3);
    for (int k = 0; k < 8; ++k) f.put(static_cast<char>(k == 7 ? 0x10 : 0));
  }
  EXPECT_NE(errorOf(p).find("not plausible"), std::string::npos) << errorOf(p);
  EXPECT_NE(errorOf(tempFile("missing.mcap")).find("cannot open"), std::string::npos);
  fs::remove(p);
}

}  // namespace
