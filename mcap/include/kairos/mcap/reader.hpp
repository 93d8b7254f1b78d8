// Streaming MCAP reader (format: the MCAP specification, major version 0),
// the counterpart of writer.hpp: reads a file front to back, record by
// record, in constant memory (one chunk at a time), and hands out its
// messages in file order. Chunks are decompressed (none, lz4, zstd) and every
// CRC the file carries is checked: each chunk's uncompressed CRC, the data
// section CRC of Data End and the summary CRC of the Footer (a stored 0 means
// "not computed" and is not checked). Records of unknown opcodes are
// skipped, as the specification asks.
//
// A file that is not MCAP, is damaged or was cut short is reported as
// McapFormatError: one line naming the file, the byte offset and the
// problem, never a crash and never an unbounded allocation (every length is
// checked against what is left of the file or chunk, and a chunk's
// uncompressed size against ReaderOptions::max_chunk_bytes).
//
//   McapReader r("run.mcap");
//   McapReader::Message m;
//   while (r.next(m)) { const Channel& c = r.channel(m.channel_id); ... }
//   // next() returned false: the footer and closing magic were read, all CRCs held.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "kairos/mcap/writer.hpp"

namespace kairos::mcap {

// A file that is not a well-formed MCAP file. truncated(): it ends early (a
// recorder killed mid-write), as opposed to holding wrong bytes.
class McapFormatError : public McapError {
 public:
  McapFormatError(const std::string& what, bool truncated) : McapError(what), truncated_(truncated) {}
  bool truncated() const { return truncated_; }

 private:
  bool truncated_;
};

// `s` with control characters shown as '?': text quoted from a file (topic and
// schema names, compression) keeps an error message on one line.
std::string printable(std::string s);

struct ReaderOptions {
  // Largest chunk (uncompressed) accepted; the writer closes chunks at 1 MiB.
  std::uint64_t max_chunk_bytes = 256ull << 20;
};

class McapReader {
 public:
  struct Schema {
    SchemaId id = 0;
    std::string name, encoding, data;
  };
  struct Channel {
    ChannelId id = 0;
    SchemaId schema_id = 0;  // 0: schemaless
    std::string topic, message_encoding;
    std::map<std::string, std::string> metadata;
  };
  // A message; `data` points into the reader's buffer and stays valid until
  // the next call of next().
  struct Message {
    ChannelId channel_id = 0;
    std::uint32_t sequence = 0;
    std::uint64_t log_time_ns = 0, publish_time_ns = 0;
    const std::uint8_t* data = nullptr;
    std::size_t size = 0;
  };

  // Opens `path` and reads the magic and the Header. Throws McapError when
  // the file cannot be opened, McapFormatError when it does not start as MCAP.
  explicit McapReader(const std::string& path, ReaderOptions o = {});
  // The same over bytes in memory (not copied: they must outlive the reader);
  // `name` stands for the file in messages.
  McapReader(const std::uint8_t* data, std::size_t size, std::string name, ReaderOptions o = {});
  ~McapReader();
  McapReader(const McapReader&) = delete;
  McapReader& operator=(const McapReader&) = delete;

  // The next message in file order; false once the Footer and the closing
  // magic are read and every CRC checked. Throws McapFormatError.
  bool next(Message& m);

  // Schemas and channels seen so far (a message's channel is always known).
  const Channel& channel(ChannelId id) const { return channels_.at(id); }
  const std::map<ChannelId, Channel>& channels() const { return channels_; }
  // Null for schema 0 or an unknown id.
  const Schema* schema(SchemaId id) const;
  const std::string& profile() const { return profile_; }
  const std::string& library() const { return library_; }
  const std::string& name() const { return name_; }

  class Source;  // where the bytes come from (a file, memory); defined in reader.cpp

 private:
  class Cursor;
  [[noreturn]] void malformed(std::uint64_t offset, const std::string& what) const;
  [[noreturn]] void truncated(std::uint64_t offset, const std::string& what) const;
  void start();
  bool next_chunk_message(Message& m);
  bool read_outer_record(Message& m);  // true: m holds a message
  void load_chunk(const std::vector<std::uint8_t>& body, std::uint64_t offset);
  void define_schema(Cursor& c, std::uint64_t offset);
  void define_channel(Cursor& c, std::uint64_t offset);
  void read_message(Cursor& c, std::uint64_t offset, Message& m);
  void skip(std::uint64_t len, std::uint64_t at, std::uint8_t op);
  void read_exact(void* out, std::size_t n, std::uint64_t offset, const char* what);

  std::string name_;
  ReaderOptions opt_;
  std::unique_ptr<Source> src_;
  std::uint64_t pos_ = 0;          // offset of the next byte of the file
  bool done_ = false;
  bool after_data_end_ = false;
  std::uint32_t data_crc_ = 0;     // running CRC of the bytes before Data End
  std::uint32_t summary_crc_ = 0;  // running CRC from the first byte after Data End
  std::uint64_t summary_begin_ = 0;
  std::string profile_, library_;
  std::map<SchemaId, Schema> schemas_;
  std::map<ChannelId, Channel> channels_;

  std::vector<std::uint8_t> record_;  // the current outer record's content
  std::vector<std::uint8_t> chunk_;   // the current chunk's records, uncompressed
  std::size_t chunk_pos_ = 0;
  std::uint64_t chunk_offset_ = 0;    // file offset of the current chunk record
  void* zstd_ = nullptr;              // ZSTD_DCtx*
};

}  // namespace kairos::mcap
