// Streaming, indexed MCAP writer (format: the MCAP specification, major
// version 0). Messages go into chunks (optionally lz4/zstd compressed), each
// followed by its Message Index records; close() writes Data End, the summary
// section (Schema and Channel copies, Statistics, Chunk Index records), the
// Summary Offset records, the Footer and the closing magic, with the data,
// chunk and summary CRC32s.
//
// Memory is bounded by one chunk (plus the schema/channel tables): the Chunk
// Index records of finished chunks are spooled to an unnamed temporary file
// and copied into the summary at close(), so a run of any length is recorded
// in constant memory. Single-threaded; no clocks: the caller supplies every
// timestamp.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace kairos::mcap {

// Every failure (unwritable path, full disk, misuse) is thrown as McapError
// whose what() is one line naming the file and the problem.
class McapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Compression { kNone, kLz4, kZstd };

// "none" | "lz4" | "zstd"; throws McapError naming the accepted values.
Compression parse_compression(std::string_view name);
// The chunk `compression` string of the MCAP registry ("" for kNone).
std::string_view compression_name(Compression c);

struct WriterOptions {
  Compression compression = Compression::kZstd;
  // A chunk is closed once its uncompressed records reach this many bytes.
  std::size_t chunk_size = 1u << 20;
  std::string profile;                 // Header.profile ("" = none)
  std::string library = "kairos-mcap"; // Header.library
};

using SchemaId = std::uint16_t;   // 1.. (0 = no schema)
using ChannelId = std::uint16_t;  // 0..

// Where channel messages go: an MCAP file (McapWriter) or a live Foxglove
// connection (record/bridge, kairos-foxglove). The publish time is the
// sample's own time; a sink without one (the live protocol) ignores it.
class MessageSink {
 public:
  virtual ~MessageSink() = default;
  virtual SchemaId add_schema(std::string_view name, std::string_view encoding, std::string_view data) = 0;
  // schema 0 = schemaless channel.
  virtual ChannelId add_channel(std::string_view topic, std::string_view message_encoding, SchemaId schema,
                                const std::map<std::string, std::string>& metadata = {}) = 0;
  virtual void write(ChannelId channel, std::uint32_t sequence, std::uint64_t log_time_ns,
                     std::uint64_t publish_time_ns, const std::uint8_t* data, std::size_t size) = 0;
  void write(ChannelId channel, std::uint32_t sequence, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
             const std::vector<std::uint8_t>& data) {
    write(channel, sequence, log_time_ns, publish_time_ns, data.data(), data.size());
  }
};

class McapWriter final : public MessageSink {
 public:
  // Creates (truncates) `path` and writes the magic and Header.
  McapWriter(const std::string& path, WriterOptions options = {});
  // Closes the file if close() was not called; errors are then lost, so call
  // close() to learn about them.
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  SchemaId add_schema(std::string_view name, std::string_view encoding, std::string_view data) override;
  ChannelId add_channel(std::string_view topic, std::string_view message_encoding, SchemaId schema,
                        const std::map<std::string, std::string>& metadata = {}) override;
  void write(ChannelId channel, std::uint32_t sequence, std::uint64_t log_time_ns,
             std::uint64_t publish_time_ns, const std::uint8_t* data, std::size_t size) override;
  using MessageSink::write;
  // Ends the current chunk now (records reach the file; a reader of a file
  // cut short after this point still finds them).
  void flush_chunk();
  // Finishes the file. Idempotent; no writes after it.
  void close();

  // Introspection (tests, progress reports).
  std::uint64_t message_count() const { return message_count_; }
  std::uint32_t chunk_count() const { return chunk_count_; }
  std::uint64_t bytes_written() const { return pos_; }
  // Heap bytes held by the writer's per-chunk buffers (capacity, not size).
  std::size_t buffered_bytes() const;

 private:
  struct Schema { std::string name, encoding, data; };
  struct Channel {
    std::string topic, encoding;
    SchemaId schema;
    std::map<std::string, std::string> metadata;
    std::uint64_t count = 0;
    std::vector<std::pair<std::uint64_t, std::uint64_t>> index;  // (log_time, offset) in current chunk
  };

  void out(const void* data, std::size_t n);       // to file: advances pos_, data CRC
  void out_summary(const std::vector<std::uint8_t>& rec);
  void fail(const std::string& what) const;
  void require_open(const char* op) const;
  void write_chunk();
  void append_schema_record(std::vector<std::uint8_t>& b, SchemaId id) const;
  void append_channel_record(std::vector<std::uint8_t>& b, ChannelId id) const;
  void release() noexcept;

  std::string path_;
  WriterOptions opt_;
  std::FILE* file_ = nullptr;
  std::FILE* spool_ = nullptr;  // Chunk Index records of written chunks
  bool closed_ = false;
  std::uint64_t pos_ = 0;
  std::uint32_t data_crc_ = 0;     // running CRC of everything before Data End
  std::uint32_t summary_crc_ = 0;  // running CRC from summary start
  bool in_summary_ = false;
  std::uint64_t spool_bytes_ = 0;

  std::vector<Schema> schemas_;    // id = index + 1
  std::vector<Channel> channels_;  // id = index

  // Current chunk.
  std::vector<std::uint8_t> chunk_;       // uncompressed records
  std::vector<std::uint8_t> compressed_;
  std::vector<std::uint8_t> scratch_;     // message index / chunk index record building
  std::vector<ChannelId> chunk_channels_; // channels with messages in the chunk, first-use order
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  bool chunk_has_messages_ = false;
  void* zstd_ = nullptr;                  // ZSTD_CCtx*

  std::uint64_t message_count_ = 0;
  std::uint32_t chunk_count_ = 0;
  std::uint64_t first_time_ = 0, last_time_ = 0;
};

}  // namespace kairos::mcap
