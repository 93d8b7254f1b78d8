// kairos_mcap writer checked against the MCAP specification by an independent
// minimal parser here (record framing, field layout, offsets, CRCs), plus the
// CDR layouts of the kairos types. Foxglove's own reader is run on writer
// output by the `record` tests (tests/record).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <lz4frame.h>
#include <zstd.h>

#include "kairos/mcap/cdr.hpp"
#include "kairos/mcap/crc32.hpp"
#include "kairos/mcap/kairos_cdr.hpp"
#include "kairos/mcap/writer.hpp"

using namespace kairos::mcap;
using Bytes = std::vector<std::uint8_t>;

namespace {

WriterOptions opts(Compression c, std::size_t chunk) {
  WriterOptions o;
  o.compression = c;
  o.chunk_size = chunk;
  return o;
}

const Bytes kMagic = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "kairos_test_mcap_" + name + ".mcap";
}

Bytes read_all(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(f), {});
}

// Little-endian cursor over a byte range.
struct Cur {
  const Bytes& b;
  std::size_t p;
  std::size_t end;
  template <class T>
  T get() {
    EXPECT_LE(p + sizeof(T), end);
    T v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) v = static_cast<T>(v | (static_cast<T>(b.at(p + i)) << (8 * i)));
    p += sizeof(T);
    return v;
  }
  std::string str() {
    const auto n = get<std::uint32_t>();
    std::string s(b.begin() + static_cast<long>(p), b.begin() + static_cast<long>(p + n));
    p += n;
    return s;
  }
};

struct Record {
  std::uint8_t op;
  std::size_t offset;   // of the opcode
  std::size_t content;  // offset of the content
  std::uint64_t length; // content length
};

// Splits [begin, end) into records; fails the test on a framing error.
std::vector<Record> records(const Bytes& b, std::size_t begin, std::size_t end) {
  std::vector<Record> out;
  std::size_t p = begin;
  while (p < end) {
    Cur c{b, p + 1, end};
    const auto len = c.get<std::uint64_t>();
    out.push_back({b[p], p, p + 9, len});
    p += 9 + len;
  }
  EXPECT_EQ(p, end) << "records overrun their section";
  return out;
}

Bytes decompress(const std::string& comp, const Bytes& b, std::size_t at, std::size_t n, std::size_t raw) {
  Bytes out(raw);
  if (comp.empty()) return Bytes(b.begin() + static_cast<long>(at), b.begin() + static_cast<long>(at + n));
  if (comp == "zstd") {
    EXPECT_EQ(ZSTD_decompress(out.data(), raw, b.data() + at, n), raw);
    return out;
  }
  EXPECT_EQ(comp, "lz4");
  LZ4F_dctx* d = nullptr;
  LZ4F_createDecompressionContext(&d, LZ4F_VERSION);
  std::size_t dst = raw, src = n;
  const std::size_t rc = LZ4F_decompress(d, out.data(), &dst, b.data() + at, &src, nullptr);
  LZ4F_freeDecompressionContext(d);
  EXPECT_EQ(rc, 0u);  // frame fully decoded
  EXPECT_EQ(dst, raw);
  return out;
}

// Everything the tests check about a finished file.
struct Parsed {
  std::vector<Record> data;     // data section records (after Header)
  std::vector<Record> summary;  // summary + summary offset records
  std::uint64_t summary_start = 0, summary_offset_start = 0;
  std::size_t data_end = 0;     // offset of the Data End record
  std::uint64_t messages = 0;   // Message records found inside chunks
  std::vector<std::uint64_t> chunk_uncompressed;
  std::map<std::uint16_t, std::uint64_t> per_channel;
};

// Parses and cross-checks the whole file; every inconsistency fails the test.
Parsed parse(const Bytes& b, const std::string& compression) {
  Parsed r;
  EXPECT_GE(b.size(), 2 * kMagic.size() + 29);
  EXPECT_TRUE(std::equal(kMagic.begin(), kMagic.end(), b.begin()));
  EXPECT_TRUE(std::equal(kMagic.begin(), kMagic.end(), b.end() - 8));
  const std::size_t footer = b.size() - 8 - 29;
  EXPECT_EQ(b[footer], 0x02);
  Cur f{b, footer + 1, b.size() - 8};
  EXPECT_EQ(f.get<std::uint64_t>(), 20u);
  r.summary_start = f.get<std::uint64_t>();
  r.summary_offset_start = f.get<std::uint64_t>();
  const auto summary_crc = f.get<std::uint32_t>();
  EXPECT_EQ(summary_crc, crc32(b.data() + r.summary_start, footer + 1 + 8 + 16 - r.summary_start));

  auto all = records(b, 8, footer);
  EXPECT_EQ(all.front().op, 0x01);  // Header
  std::size_t i = 1;
  std::map<std::uint64_t, Record> chunks;  // by offset
  for (; i < all.size() && all[i].op != 0x0F; ++i) {
    const Record& rec = all[i];
    r.data.push_back(rec);
    if (rec.op == 0x06) {
      chunks[rec.offset] = rec;
      Cur c{b, rec.content, rec.content + rec.length};
      c.get<std::uint64_t>();
      c.get<std::uint64_t>();
      const auto raw = c.get<std::uint64_t>();
      const auto crc = c.get<std::uint32_t>();
      EXPECT_EQ(c.str(), compression);
      const auto n = c.get<std::uint64_t>();
      EXPECT_EQ(c.p + n, rec.content + rec.length);
      const Bytes inner = decompress(compression, b, c.p, n, raw);
      EXPECT_EQ(crc32(inner.data(), inner.size()), crc);
      r.chunk_uncompressed.push_back(raw);
      for (const Record& m : records(inner, 0, inner.size()))
        if (m.op == 0x05) {
          ++r.messages;
          Cur mc{inner, m.content, m.content + m.length};
          ++r.per_channel[mc.get<std::uint16_t>()];
        }
      // Message Index records follow; each entry points at a Message record.
      for (std::size_t j = i + 1; j < all.size() && all[j].op == 0x07; ++j) {
        Cur mi{b, all[j].content, all[j].content + all[j].length};
        const auto ch = mi.get<std::uint16_t>();
        const auto len = mi.get<std::uint32_t>();
        EXPECT_EQ(len % 16, 0u);
        for (std::uint32_t k = 0; k < len / 16; ++k) {
          const auto t = mi.get<std::uint64_t>();
          const auto off = mi.get<std::uint64_t>();
          if (off + 9 + 22 > inner.size()) {
            ADD_FAILURE() << "message index offset " << off << " outside the chunk";
            break;
          }
          EXPECT_EQ(inner[off], 0x05);
          Cur m{inner, static_cast<std::size_t>(off) + 9, inner.size()};
          EXPECT_EQ(m.get<std::uint16_t>(), ch);
          m.get<std::uint32_t>();
          EXPECT_EQ(m.get<std::uint64_t>(), t);
        }
      }
    }
  }
  EXPECT_LT(i, all.size()) << "no Data End record";
  r.data_end = all[i].offset;
  Cur de{b, all[i].content, all[i].content + 4};
  EXPECT_EQ(all[i].length, 4u);
  EXPECT_EQ(de.get<std::uint32_t>(), crc32(b.data(), r.data_end));
  EXPECT_EQ(all[i].offset + 13, r.summary_start);
  for (++i; i < all.size(); ++i) r.summary.push_back(all[i]);

  // Summary: grouped by opcode; Chunk Index records match the chunks;
  // Summary Offsets cover exactly each group.
  std::map<std::uint8_t, std::pair<std::uint64_t, std::uint64_t>> groups;
  std::uint8_t prev = 0;
  std::size_t chunk_indexes = 0;
  for (const Record& rec : r.summary) {
    if (rec.offset >= r.summary_offset_start) {
      EXPECT_EQ(rec.op, 0x0E);
      Cur c{b, rec.content, rec.content + rec.length};
      const auto op = c.get<std::uint8_t>();
      const auto start = c.get<std::uint64_t>();
      const auto len = c.get<std::uint64_t>();
      EXPECT_EQ(groups.at(op).first, start);
      EXPECT_EQ(groups.at(op).second, len);
      groups.erase(op);
      continue;
    }
    if (rec.op != prev) {
      EXPECT_EQ(groups.count(rec.op), 0u) << "summary opcode " << int(rec.op) << " not grouped";
      groups[rec.op] = {rec.offset, 0};
      prev = rec.op;
    }
    groups[rec.op].second += 9 + rec.length;
    if (rec.op == 0x08) {
      ++chunk_indexes;
      Cur c{b, rec.content, rec.content + rec.length};
      c.get<std::uint64_t>();
      c.get<std::uint64_t>();
      const auto off = c.get<std::uint64_t>();
      const auto len = c.get<std::uint64_t>();
      EXPECT_EQ(chunks.count(off), 1u);
      EXPECT_EQ(len, 9 + chunks[off].length);
      const auto map_len = c.get<std::uint32_t>();
      for (std::uint32_t k = 0; k < map_len / 10; ++k) {
        c.get<std::uint16_t>();
        EXPECT_EQ(b.at(c.get<std::uint64_t>()), 0x07);
      }
      c.get<std::uint64_t>();
      EXPECT_EQ(c.str(), compression);
    }
    if (rec.op == 0x0B) {
      Cur c{b, rec.content, rec.content + rec.length};
      EXPECT_EQ(c.get<std::uint64_t>(), r.messages);
    }
  }
  EXPECT_TRUE(groups.empty()) << "a summary group has no Summary Offset";
  EXPECT_EQ(chunk_indexes, chunks.size());
  return r;
}

}  // namespace

TEST(Mcap, Crc32MatchesTheStandardCheckValue) {
  const std::string s = "123456789";
  EXPECT_EQ(crc32(s.data(), s.size()), 0xCBF43926u);
  // Incremental over an odd split equals one pass.
  EXPECT_EQ(crc32_update(crc32(s.data(), 5), s.data() + 5, 4), 0xCBF43926u);
  EXPECT_EQ(crc32(s.data(), 0), 0u);
}

TEST(Mcap, EmptyFileHasHeaderSummaryFooterAndMagic) {
  const auto path = temp_path("empty");
  {
    McapWriter w(path, [] { auto o = opts(Compression::kNone, 1024); o.profile = "kairos"; o.library = "test-lib"; return o; }());
    w.close();
  }
  const Bytes b = read_all(path);
  const Parsed p = parse(b, "");
  EXPECT_TRUE(p.data.empty());
  Cur h{b, 8 + 9, b.size()};
  EXPECT_EQ(h.str(), "kairos");
  EXPECT_EQ(h.str(), "test-lib");
  ASSERT_FALSE(p.summary.empty());
  EXPECT_EQ(p.summary.front().op, 0x0B);  // Statistics only
  std::remove(path.c_str());
}

class McapCompression : public ::testing::TestWithParam<Compression> {};

TEST_P(McapCompression, ChunksIndexesAndSummaryAreConsistent) {
  const auto path = temp_path(std::string("chunks_") + std::string(compression_name(GetParam())));
  constexpr std::size_t kChunk = 4096;
  constexpr int kN = 3000;
  std::size_t record_size = 0;
  {
    McapWriter w(path, opts(GetParam(), kChunk));
    const auto s = w.add_schema("kairos::msg::VehicleState", "omgidl", kairos_idl());
    const auto a = w.add_channel("a", "cdr", s, {{"k", "v"}});
    const auto c = w.add_channel("b", "cdr", s);
    Bytes payload;
    for (int i = 0; i < kN; ++i) {
      kairos::dds::msg::VehicleState v;
      v.step = static_cast<std::uint64_t>(i);
      to_cdr(v, payload);
      w.write(i % 3 == 0 ? c : a, static_cast<std::uint32_t>(i), 1000u + static_cast<std::uint64_t>(i),
              static_cast<std::uint64_t>(i), payload);
    }
    record_size = 9 + 22 + payload.size();
    EXPECT_EQ(w.message_count(), static_cast<std::uint64_t>(kN));
    w.close();
    w.close();  // idempotent
  }
  const Bytes b = read_all(path);
  const Parsed p = parse(b, std::string(compression_name(GetParam())));
  EXPECT_EQ(p.messages, static_cast<std::uint64_t>(kN));
  EXPECT_EQ(p.per_channel.at(0), static_cast<std::uint64_t>(kN - kN / 3));
  EXPECT_EQ(p.per_channel.at(1), static_cast<std::uint64_t>(kN / 3));
  // Every chunk but the last reached chunk_size and stopped within one record
  // of it (the first also holds the Schema and Channel records).
  ASSERT_GT(p.chunk_uncompressed.size(), 10u);
  for (std::size_t i = 0; i + 1 < p.chunk_uncompressed.size(); ++i) {
    EXPECT_GE(p.chunk_uncompressed[i], kChunk);
    if (i > 0) {
      EXPECT_LT(p.chunk_uncompressed[i], kChunk + record_size) << "chunk " << i;
    }
  }
  if (GetParam() != Compression::kNone) {
    EXPECT_LT(b.size(), p.chunk_uncompressed.size() * kChunk);
  }
  std::remove(path.c_str());
}

INSTANTIATE_TEST_SUITE_P(All, McapCompression,
                         ::testing::Values(Compression::kNone, Compression::kLz4, Compression::kZstd));

TEST(Mcap, MemoryStaysBoundedByOneChunkOverAMillionMessages) {
  const auto path = temp_path("memory");
  constexpr std::size_t kChunk = 64 * 1024;
  McapWriter w(path, opts(Compression::kLz4, kChunk));
  const auto s = w.add_schema("x", "omgidl", "struct x { uint8 a; };");
  std::vector<ChannelId> ch;
  for (int i = 0; i < 16; ++i) ch.push_back(w.add_channel("t" + std::to_string(i), "cdr", s));
  const Bytes payload(100, 0x5A);
  std::size_t after_warmup = 0;
  for (int i = 0; i < 1'000'000; ++i) {
    w.write(ch[static_cast<std::size_t>(i) % ch.size()], static_cast<std::uint32_t>(i), static_cast<std::uint64_t>(i),
            static_cast<std::uint64_t>(i), payload);
    if (i == 20'000) after_warmup = w.buffered_bytes();
  }
  // ~8000 chunks later the buffers have not grown: they hold one chunk (raw
  // and compressed, each < chunk + one record) plus its per-channel index.
  EXPECT_EQ(w.buffered_bytes(), after_warmup);
  EXPECT_LT(w.buffered_bytes(), 4 * kChunk);
  EXPECT_GT(w.chunk_count(), 1000u);
  w.close();
  std::remove(path.c_str());
}

TEST(Mcap, UnwritablePathIsAOneLineError) {
  try {
    McapWriter w("/nonexistent-kairos-dir/run.mcap");
    FAIL() << "no exception";
  } catch (const McapError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("/nonexistent-kairos-dir/run.mcap"), std::string::npos) << m;
    EXPECT_NE(m.find("No such file or directory"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos);
  }
}

TEST(Mcap, FullDiskIsReported) {
  std::ifstream probe("/dev/full");
  if (!probe) {
    GTEST_SKIP() << "/dev/full not available";
  }
  McapWriter w("/dev/full", opts(Compression::kNone, 4096));
  const auto c = w.add_channel("t", "cdr", 0);
  const Bytes payload(1000, 1);
  try {
    for (int i = 0; i < 1000; ++i) w.write(c, 0, 0, 0, payload);
    w.close();
    FAIL() << "no exception";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
  }
}

TEST(Mcap, MisuseIsRejected) {
  const auto path = temp_path("misuse");
  McapWriter w(path, opts(Compression::kNone, 1024));
  EXPECT_THROW(w.add_channel("t", "cdr", 3), McapError);  // unknown schema
  EXPECT_THROW(w.write(5, 0, 0, 0, Bytes{}), McapError);   // unknown channel
  w.close();
  EXPECT_THROW(w.add_schema("a", "b", "c"), McapError);
  EXPECT_THROW(parse_compression("gzip"), McapError);
  EXPECT_EQ(parse_compression("zstd"), Compression::kZstd);
  std::remove(path.c_str());
}

TEST(KairosCdr, LayoutsFollowXcdr1Alignment) {
  namespace msg = kairos::dds::msg;
  Bytes b;
  msg::VehicleState v;
  v.id = 0x01020304;
  v.step = 0x1112131415161718;
  v.stamp_ns = -2;
  to_cdr(v, b);
  ASSERT_EQ(b.size(), 4u + 140u);  // u32, pad 4, u64, 14 doubles, i64, u32
  EXPECT_EQ(Bytes(b.begin(), b.begin() + 4), (Bytes{0, 1, 0, 0}));
  Cur c{b, 4, b.size()};
  EXPECT_EQ(c.get<std::uint32_t>(), 0x01020304u);
  EXPECT_EQ(c.get<std::uint32_t>(), 0u);  // padding
  EXPECT_EQ(c.get<std::uint64_t>(), 0x1112131415161718u);
  c.p = b.size() - 12;
  EXPECT_EQ(c.get<std::uint64_t>(), ~std::uint64_t{1});

  msg::AgentStatus st;
  st.set_note("hi");
  to_cdr(st, b);
  EXPECT_EQ(b.size(), 4u + 104u);  // u32, u8, pad 3, u64, u32, char[64], u32, double, i64
  EXPECT_EQ(b[4 + 20], 'h');

  msg::Plan p;
  to_cdr(p, b);
  EXPECT_EQ(b.size(), 4u + 88u + 4u * 19u * 8u);  // 3 u32, pad, 8 doubles, u8, pad 7, 4 phases of 19 doubles

  msg::Command cmd;
  to_cdr(cmd, b);
  EXPECT_EQ(b.size(), 4u + 64u);

  msg::SwarmState sw;
  to_cdr(sw, b);
  EXPECT_EQ(b.size(), 4u + 32u + 32u * 112u);  // u32, pad, u64, f64, 2 u32; vehicles: u32 u8 pad 3, 13 doubles
}

TEST(KairosCdr, SchemaIsTheWholeKairosIdl) {
  std::ifstream f(KAIROS_IDL_PATH);
  std::stringstream ss;
  ss << f.rdbuf();
  EXPECT_EQ(std::string(kairos_idl()), ss.str());
  EXPECT_EQ(kSchemaName<kairos::dds::msg::Plan>, "kairos::msg::Plan");
}
