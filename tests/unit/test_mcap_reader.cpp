// kairos_mcap's reader (reader.hpp) on the writer's files: every record read
// back as written for each compression and chunk size; every cut-short
// prefix and every single flipped byte of a file reported as McapFormatError
// (the CRCs cover every byte); and the kairos CDR payloads decoded back to
// the messages they were made from (kairos_cdr_read.hpp).
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "kairos/dds/pattern.hpp"
#include "kairos/mcap/kairos_cdr.hpp"
#include "kairos/mcap/kairos_cdr_read.hpp"
#include "kairos/mcap/reader.hpp"
#include "kairos/mcap/writer.hpp"

using namespace kairos::mcap;
namespace msg = kairos::dds::msg;
using Bytes = std::vector<std::uint8_t>;

namespace {

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "kairos_test_mcap_reader_" + name + ".mcap";
}

Bytes read_all(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(f), {});
}

struct Written {
  ChannelId channel;
  std::uint32_t sequence;
  std::uint64_t log, pub;
  Bytes data;
};

// A file of two schemas, three channels (one schemaless, one with metadata)
// and `n` messages of varying sizes (0 included).
std::vector<Written> write_file(const std::string& path, Compression c, std::size_t chunk, int n) {
  WriterOptions o;
  o.compression = c;
  o.chunk_size = chunk;
  o.profile = "kairos-test";
  McapWriter w(path, o);
  const SchemaId s1 = w.add_schema("a::B", "omgidl", "struct B { uint8 x; };");
  const SchemaId s2 = w.add_schema("c::D", "omgidl", std::string(300, 'i'));
  std::vector<ChannelId> ch = {w.add_channel("kairos/x", "cdr", s1), w.add_channel("/viz", "cdr", s2, {{"k", "v"}, {"a", ""}}),
                               w.add_channel("raw", "bytes", 0)};
  std::vector<Written> out;
  for (int i = 0; i < n; ++i) {
    Written m{ch[static_cast<std::size_t>(i) % 3], static_cast<std::uint32_t>(i / 3), 1000u + 7u * static_cast<unsigned>(i),
              static_cast<std::uint64_t>(i) * 3u, Bytes(static_cast<std::size_t>(i % 17) * 5u)};
    for (std::size_t k = 0; k < m.data.size(); ++k) m.data[k] = static_cast<std::uint8_t>(i * 31 + static_cast<int>(k));
    w.write(m.channel, m.sequence, m.log, m.pub, m.data);
    out.push_back(m);
  }
  w.close();
  return out;
}

// Reads every message; throws what the reader throws.
std::size_t read_through(const Bytes& b) {
  McapReader r(b.data(), b.size(), "mem");
  McapReader::Message m;
  std::size_t n = 0;
  while (r.next(m)) ++n;
  return n;
}

class McapReaderCompression : public ::testing::TestWithParam<std::tuple<Compression, std::size_t>> {};

TEST_P(McapReaderCompression, ReadsBackEveryRecordAsWritten) {
  const auto [c, chunk] = GetParam();
  const std::string path = temp_path(std::string(compression_name(c)) + std::to_string(chunk));
  const auto written = write_file(path, c, chunk, 500);
  McapReader r(path);
  EXPECT_EQ(r.profile(), "kairos-test");
  EXPECT_EQ(r.library(), "kairos-mcap");
  McapReader::Message m;
  std::size_t i = 0;
  while (r.next(m)) {
    ASSERT_LT(i, written.size());
    const Written& w = written[i++];
    EXPECT_EQ(m.channel_id, w.channel);
    EXPECT_EQ(m.sequence, w.sequence);
    EXPECT_EQ(m.log_time_ns, w.log);
    EXPECT_EQ(m.publish_time_ns, w.pub);
    EXPECT_EQ(Bytes(m.data, m.data + m.size), w.data);
  }
  EXPECT_EQ(i, written.size());
  EXPECT_FALSE(r.next(m));  // stays at the end
  ASSERT_EQ(r.channels().size(), 3u);
  EXPECT_EQ(r.channel(0).topic, "kairos/x");
  EXPECT_EQ(r.channel(1).metadata, (std::map<std::string, std::string>{{"a", ""}, {"k", "v"}}));
  EXPECT_EQ(r.channel(2).schema_id, 0);
  ASSERT_NE(r.schema(2), nullptr);
  EXPECT_EQ(r.schema(2)->data, std::string(300, 'i'));
  EXPECT_EQ(r.schema(r.channel(0).schema_id)->name, "a::B");
  EXPECT_EQ(r.schema(0), nullptr);
}

INSTANTIATE_TEST_SUITE_P(AllCompressions, McapReaderCompression,
                         ::testing::Combine(::testing::Values(Compression::kNone, Compression::kLz4, Compression::kZstd),
                                            ::testing::Values(std::size_t{64}, std::size_t{1} << 20)));

TEST(McapReader, EveryCutShortPrefixIsReportedAsTruncated) {
  for (Compression c : {Compression::kNone, Compression::kZstd}) {
    const std::string path = temp_path("prefix");
    write_file(path, c, 256, 40);
    const Bytes b = read_all(path);
    ASSERT_EQ(read_through(b), 40u);
    for (std::size_t n = 0; n < b.size(); ++n) {
      const Bytes cut(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(n));
      try {
        read_through(cut);
        ADD_FAILURE() << "a prefix of " << n << " of " << b.size() << " bytes read without error";
      } catch (const McapFormatError& e) {
        EXPECT_TRUE(e.truncated()) << n << ": " << e.what();
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
      }
    }
  }
}

TEST(McapReader, EveryFlippedByteIsReported) {
  for (Compression c : {Compression::kNone, Compression::kLz4}) {
    const std::string path = temp_path("flip");
    write_file(path, c, 256, 30);
    const Bytes b = read_all(path);
    for (std::size_t at = 0; at < b.size(); ++at) {
      Bytes f = b;
      f[at] ^= 0x10;
      EXPECT_THROW(read_through(f), McapFormatError) << "flip at byte " << at << " of " << b.size() << " not detected";
    }
  }
}

TEST(McapReader, NotMcapAndMissingFilesAreOneLineErrors) {
  const Bytes text = {'h', 'e', 'l', 'l', 'o', ' ', 'w', 'o', 'r', 'l', 'd', '\n'};
  try {
    read_through(text);
    ADD_FAILURE() << "text read as MCAP";
  } catch (const McapFormatError& e) {
    EXPECT_FALSE(e.truncated());
    EXPECT_NE(std::string(e.what()).find("no MCAP magic"), std::string::npos) << e.what();
  }
  try {
    McapReader r(temp_path("does-not-exist"));
    ADD_FAILURE() << "a missing file opened";
  } catch (const McapFormatError&) {
    ADD_FAILURE() << "a missing file reported as malformed";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos) << e.what();
  }
}

TEST(McapReader, ChunkAboveTheLimitIsRefusedBeforeAllocating) {
  const std::string path = temp_path("limit");
  write_file(path, Compression::kZstd, 1u << 20, 200);
  const Bytes b = read_all(path);
  ReaderOptions o;
  o.max_chunk_bytes = 1024;
  try {
    McapReader r(b.data(), b.size(), "mem", o);
    McapReader::Message m;
    while (r.next(m)) {
    }
    ADD_FAILURE() << "a chunk above max_chunk_bytes was read";
  } catch (const McapFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("above the reader's limit"), std::string::npos) << e.what();
  }
}

template <class T>
void expect_cdr_round_trip() {
  for (std::uint64_t i = 0; i < 5; ++i) {
    const T m = kairos::dds::pattern::make<T>(i, 3);
    Bytes b;
    to_cdr(m, b);
    T back;
    from_cdr(b.data(), b.size(), back);
    EXPECT_TRUE(back == m) << kSchemaName<T> << " sample " << i;
    EXPECT_THROW(from_cdr(b.data(), b.size() - 1, back), McapError) << kSchemaName<T> << " one byte short";
    b.resize(b.size() + 4);
    EXPECT_THROW(from_cdr(b.data(), b.size(), back), McapError) << kSchemaName<T> << " four bytes too many";
  }
}

TEST(KairosCdrRead, DecodesWhatToCdrWrote) {
  expect_cdr_round_trip<msg::VehicleState>();
  expect_cdr_round_trip<msg::Command>();
  expect_cdr_round_trip<msg::Plan>();
  expect_cdr_round_trip<msg::SwarmState>();
  expect_cdr_round_trip<msg::AgentStatus>();
  msg::Command c;
  const Bytes big_endian = {0x00, 0x00, 0x00, 0x00};
  EXPECT_THROW(from_cdr(big_endian.data(), big_endian.size(), c), McapError);
}

}  // namespace
