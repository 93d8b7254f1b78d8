#include "kairos/mcap/writer.hpp"

#include <cerrno>
#include <cstring>

#include <lz4frame.h>
#include <zstd.h>

#include "kairos/mcap/crc32.hpp"

namespace kairos::mcap {
namespace {

constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};
enum Op : std::uint8_t {
  kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04, kMessage = 0x05, kChunk = 0x06,
  kMessageIndex = 0x07, kChunkIndex = 0x08, kStatistics = 0x0B, kSummaryOffset = 0x0E, kDataEnd = 0x0F,
};
constexpr std::size_t kMessageFixed = 2 + 4 + 8 + 8;

using Bytes = std::vector<std::uint8_t>;

void put_u8(Bytes& b, std::uint8_t v) { b.push_back(v); }
template <class T>
std::uint8_t* store_le(std::uint8_t* p, T v) {
  for (std::size_t i = 0; i < sizeof(T); ++i) *p++ = static_cast<std::uint8_t>(v >> (8 * i));
  return p;
}
template <class T>
void put_le(Bytes& b, T v) {
  for (std::size_t i = 0; i < sizeof(T); ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void put_u16(Bytes& b, std::uint16_t v) { put_le(b, v); }
void put_u32(Bytes& b, std::uint32_t v) { put_le(b, v); }
void put_u64(Bytes& b, std::uint64_t v) { put_le(b, v); }
void put_bytes(Bytes& b, const void* p, std::size_t n) {
  const auto* c = static_cast<const std::uint8_t*>(p);
  b.insert(b.end(), c, c + n);
}
void put_str(Bytes& b, std::string_view s) {
  put_u32(b, static_cast<std::uint32_t>(s.size()));
  put_bytes(b, s.data(), s.size());
}
void put_str_map(Bytes& b, const std::map<std::string, std::string>& m) {
  std::size_t len = 0;
  for (const auto& [k, v] : m) len += 8 + k.size() + v.size();
  put_u32(b, static_cast<std::uint32_t>(len));
  for (const auto& [k, v] : m) {
    put_str(b, k);
    put_str(b, v);
  }
}
// Opens a record: writes the opcode and a length placeholder, returns the
// position to patch with end_record().
std::size_t begin_record(Bytes& b, std::uint8_t op) {
  put_u8(b, op);
  const std::size_t at = b.size();
  put_u64(b, 0);
  return at;
}
void end_record(Bytes& b, std::size_t at) {
  std::uint64_t len = b.size() - at - 8;
  for (std::size_t i = 0; i < 8; ++i) b[at + i] = static_cast<std::uint8_t>(len >> (8 * i));
}

}  // namespace

Compression parse_compression(std::string_view name) {
  if (name == "none") return Compression::kNone;
  if (name == "lz4") return Compression::kLz4;
  if (name == "zstd") return Compression::kZstd;
  throw McapError("unknown MCAP compression '" + std::string(name) + "' (use none, lz4 or zstd)");
}

std::string_view compression_name(Compression c) {
  switch (c) {
    case Compression::kLz4: return "lz4";
    case Compression::kZstd: return "zstd";
    case Compression::kNone: break;
  }
  return "";
}

McapWriter::McapWriter(const std::string& path, WriterOptions options) : path_(path), opt_(std::move(options)) {
  if (opt_.chunk_size == 0) throw McapError("mcap: chunk_size must be > 0 (" + path_ + ")");
  try {
    file_ = std::fopen(path_.c_str(), "wb");
    if (file_ == nullptr) fail("cannot create the file");
    spool_ = std::tmpfile();
    if (spool_ == nullptr) fail("cannot create a temporary file for the chunk index (check TMPDIR)");
    if (opt_.compression == Compression::kZstd) {
      zstd_ = ZSTD_createCCtx();
      if (zstd_ == nullptr) fail("cannot create a zstd context");
    }
    out(kMagic, sizeof kMagic);
    Bytes h;
    const std::size_t at = begin_record(h, kHeader);
    put_str(h, opt_.profile);
    put_str(h, opt_.library);
    end_record(h, at);
    out(h.data(), h.size());
  } catch (...) {
    release();  // no destructor runs for a constructor that throws
    throw;
  }
}

void McapWriter::release() noexcept {
  if (file_ != nullptr) std::fclose(file_);
  if (spool_ != nullptr) std::fclose(spool_);
  ZSTD_freeCCtx(static_cast<ZSTD_CCtx*>(zstd_));
  file_ = spool_ = nullptr;
  zstd_ = nullptr;
}

McapWriter::~McapWriter() {
  if (!closed_) {
    try {
      close();
    } catch (const McapError&) {
      // Reported only to callers of close().
    }
  }
  release();
}

void McapWriter::fail(const std::string& what) const {
  const int err = errno;
  std::string msg = "mcap: " + path_ + ": " + what;
  if (err != 0) msg += std::string(": ") + std::strerror(err);
  throw McapError(msg);
}

void McapWriter::require_open(const char* op) const {
  if (closed_) throw McapError(std::string("mcap: ") + path_ + ": " + op + " after close()");
}

void McapWriter::out(const void* data, std::size_t n) {
  errno = 0;
  if (n != 0 && std::fwrite(data, 1, n, file_) != n) fail("write failed (disk full?)");
  if (in_summary_)
    summary_crc_ = crc32_update(summary_crc_, data, n);
  else
    data_crc_ = crc32_update(data_crc_, data, n);
  pos_ += n;
}

void McapWriter::out_summary(const std::vector<std::uint8_t>& rec) { out(rec.data(), rec.size()); }

void McapWriter::append_schema_record(Bytes& b, SchemaId id) const {
  const Schema& s = schemas_[id - 1u];
  const std::size_t at = begin_record(b, kSchema);
  put_u16(b, id);
  put_str(b, s.name);
  put_str(b, s.encoding);
  put_str(b, s.data);
  end_record(b, at);
}

void McapWriter::append_channel_record(Bytes& b, ChannelId id) const {
  const Channel& c = channels_[id];
  const std::size_t at = begin_record(b, kChannel);
  put_u16(b, id);
  put_u16(b, c.schema);
  put_str(b, c.topic);
  put_str(b, c.encoding);
  put_str_map(b, c.metadata);
  end_record(b, at);
}

SchemaId McapWriter::add_schema(std::string_view name, std::string_view encoding, std::string_view data) {
  require_open("add_schema");
  if (schemas_.size() >= 0xFFFFu) throw McapError("mcap: " + path_ + ": more than 65535 schemas");
  schemas_.push_back({std::string(name), std::string(encoding), std::string(data)});
  const auto id = static_cast<SchemaId>(schemas_.size());
  append_schema_record(chunk_, id);
  return id;
}

ChannelId McapWriter::add_channel(std::string_view topic, std::string_view message_encoding, SchemaId schema,
                                  const std::map<std::string, std::string>& metadata) {
  require_open("add_channel");
  if (schema > schemas_.size())
    throw McapError("mcap: " + path_ + ": channel '" + std::string(topic) + "' names unknown schema " +
                    std::to_string(schema));
  if (channels_.size() > 0xFFFFu) throw McapError("mcap: " + path_ + ": more than 65536 channels");
  Channel c;
  c.topic = std::string(topic);
  c.encoding = std::string(message_encoding);
  c.schema = schema;
  c.metadata = metadata;
  channels_.push_back(std::move(c));
  const auto id = static_cast<ChannelId>(channels_.size() - 1);
  append_channel_record(chunk_, id);
  return id;
}

void McapWriter::write(ChannelId channel, std::uint32_t sequence, std::uint64_t log_time_ns,
                       std::uint64_t publish_time_ns, const std::uint8_t* data, std::size_t size) {
  require_open("write");
  if (channel >= channels_.size())
    throw McapError("mcap: " + path_ + ": write on unknown channel " + std::to_string(channel));
  Channel& c = channels_[channel];
  if (c.index.empty()) chunk_channels_.push_back(channel);
  c.index.emplace_back(log_time_ns, chunk_.size());
  // Hot path: one resize, fields stored in place.
  const std::size_t at = chunk_.size();
  chunk_.resize(at + 9 + kMessageFixed + size);
  std::uint8_t* p = chunk_.data() + at;
  *p++ = kMessage;
  p = store_le(p, static_cast<std::uint64_t>(kMessageFixed + size));
  p = store_le(p, channel);
  p = store_le(p, sequence);
  p = store_le(p, log_time_ns);
  p = store_le(p, publish_time_ns);
  if (size != 0) std::memcpy(p, data, size);
  ++c.count;

  if (!chunk_has_messages_) {
    chunk_start_ = chunk_end_ = log_time_ns;
    chunk_has_messages_ = true;
  } else {
    if (log_time_ns < chunk_start_) chunk_start_ = log_time_ns;
    if (log_time_ns > chunk_end_) chunk_end_ = log_time_ns;
  }
  if (message_count_ == 0) {
    first_time_ = last_time_ = log_time_ns;
  } else {
    if (log_time_ns < first_time_) first_time_ = log_time_ns;
    if (log_time_ns > last_time_) last_time_ = log_time_ns;
  }
  ++message_count_;
  if (chunk_.size() >= opt_.chunk_size) write_chunk();
}

void McapWriter::flush_chunk() {
  require_open("flush_chunk");
  write_chunk();
  errno = 0;
  if (std::fflush(file_) != 0) fail("write failed (disk full?)");
}

void McapWriter::write_chunk() {
  if (chunk_.empty()) return;
  const std::uint32_t crc = crc32(chunk_.data(), chunk_.size());
  const std::uint8_t* payload = chunk_.data();
  std::size_t payload_size = chunk_.size();
  if (opt_.compression == Compression::kLz4) {
    compressed_.resize(LZ4F_compressFrameBound(chunk_.size(), nullptr));
    const std::size_t n = LZ4F_compressFrame(compressed_.data(), compressed_.size(), chunk_.data(), chunk_.size(), nullptr);
    if (LZ4F_isError(n) != 0u) throw McapError("mcap: " + path_ + ": lz4: " + LZ4F_getErrorName(n));
    payload = compressed_.data();
    payload_size = n;
  } else if (opt_.compression == Compression::kZstd) {
    compressed_.resize(ZSTD_compressBound(chunk_.size()));
    const std::size_t n = ZSTD_compressCCtx(static_cast<ZSTD_CCtx*>(zstd_), compressed_.data(), compressed_.size(),
                                            chunk_.data(), chunk_.size(), ZSTD_CLEVEL_DEFAULT);
    if (ZSTD_isError(n) != 0u) throw McapError("mcap: " + path_ + ": zstd: " + ZSTD_getErrorName(n));
    payload = compressed_.data();
    payload_size = n;
  }
  const std::uint64_t start = chunk_has_messages_ ? chunk_start_ : 0;
  const std::uint64_t end = chunk_has_messages_ ? chunk_end_ : 0;
  const std::string_view comp = compression_name(opt_.compression);

  const std::uint64_t chunk_offset = pos_;
  scratch_.clear();
  put_u8(scratch_, kChunk);
  put_u64(scratch_, 8 + 8 + 8 + 4 + 4 + comp.size() + 8 + payload_size);
  put_u64(scratch_, start);
  put_u64(scratch_, end);
  put_u64(scratch_, chunk_.size());
  put_u32(scratch_, crc);
  put_str(scratch_, comp);
  put_u64(scratch_, payload_size);
  out(scratch_.data(), scratch_.size());
  out(payload, payload_size);
  const std::uint64_t chunk_length = pos_ - chunk_offset;

  // Message Index records, one per channel with messages in the chunk.
  const std::uint64_t index_start = pos_;
  std::vector<std::pair<ChannelId, std::uint64_t>> index_offsets;
  index_offsets.reserve(chunk_channels_.size());
  for (ChannelId id : chunk_channels_) {
    Channel& c = channels_[id];
    scratch_.clear();
    put_u8(scratch_, kMessageIndex);
    put_u64(scratch_, 2 + 4 + 16 * c.index.size());
    put_u16(scratch_, id);
    put_u32(scratch_, static_cast<std::uint32_t>(16 * c.index.size()));
    for (const auto& [t, off] : c.index) {
      put_u64(scratch_, t);
      put_u64(scratch_, off);
    }
    index_offsets.emplace_back(id, pos_);
    out(scratch_.data(), scratch_.size());
    c.index.clear();
  }
  const std::uint64_t index_length = pos_ - index_start;

  // Chunk Index record, spooled until close().
  scratch_.clear();
  const std::size_t at = begin_record(scratch_, kChunkIndex);
  put_u64(scratch_, start);
  put_u64(scratch_, end);
  put_u64(scratch_, chunk_offset);
  put_u64(scratch_, chunk_length);
  put_u32(scratch_, static_cast<std::uint32_t>(10 * index_offsets.size()));
  for (const auto& [id, off] : index_offsets) {
    put_u16(scratch_, id);
    put_u64(scratch_, off);
  }
  put_u64(scratch_, index_length);
  put_str(scratch_, comp);
  put_u64(scratch_, payload_size);
  put_u64(scratch_, chunk_.size());
  end_record(scratch_, at);
  errno = 0;
  if (std::fwrite(scratch_.data(), 1, scratch_.size(), spool_) != scratch_.size())
    fail("cannot write the temporary chunk index file (TMPDIR full?)");
  spool_bytes_ += scratch_.size();

  ++chunk_count_;
  chunk_.clear();
  chunk_channels_.clear();
  chunk_has_messages_ = false;
}

std::size_t McapWriter::buffered_bytes() const {
  std::size_t n = chunk_.capacity() + compressed_.capacity() + scratch_.capacity() +
                  chunk_channels_.capacity() * sizeof(ChannelId);
  for (const Channel& c : channels_) n += c.index.capacity() * sizeof(c.index[0]);
  return n;
}

void McapWriter::close() {
  if (closed_) return;
  closed_ = true;
  write_chunk();

  Bytes b;
  std::size_t at = begin_record(b, kDataEnd);
  put_u32(b, data_crc_);
  end_record(b, at);
  out_summary(b);

  // Summary section, grouped by opcode; groups remembered for Summary Offsets.
  struct Group { std::uint8_t op; std::uint64_t start, length; };
  std::vector<Group> groups;
  const std::uint64_t summary_start = pos_;
  in_summary_ = true;
  auto group = [&](std::uint8_t op, std::uint64_t start) {
    if (pos_ > start) groups.push_back({op, start, pos_ - start});
  };
  std::uint64_t g = pos_;
  for (std::size_t i = 0; i < schemas_.size(); ++i) {
    b.clear();
    append_schema_record(b, static_cast<SchemaId>(i + 1));
    out_summary(b);
  }
  group(kSchema, g);
  g = pos_;
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    b.clear();
    append_channel_record(b, static_cast<ChannelId>(i));
    out_summary(b);
  }
  group(kChannel, g);

  g = pos_;
  b.clear();
  at = begin_record(b, kStatistics);
  put_u64(b, message_count_);
  put_u16(b, static_cast<std::uint16_t>(schemas_.size()));
  put_u32(b, static_cast<std::uint32_t>(channels_.size()));
  put_u32(b, 0);  // attachments
  put_u32(b, 0);  // metadata
  put_u32(b, chunk_count_);
  put_u64(b, message_count_ != 0 ? first_time_ : 0);
  put_u64(b, message_count_ != 0 ? last_time_ : 0);
  put_u32(b, static_cast<std::uint32_t>(10 * channels_.size()));
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    put_u16(b, static_cast<std::uint16_t>(i));
    put_u64(b, channels_[i].count);
  }
  end_record(b, at);
  out_summary(b);
  group(kStatistics, g);

  g = pos_;
  errno = 0;
  if (std::fflush(spool_) != 0 || std::fseek(spool_, 0, SEEK_SET) != 0) fail("cannot read back the chunk index");
  std::uint8_t buf[1u << 16];
  std::uint64_t left = spool_bytes_;
  while (left > 0) {
    const std::size_t want = left < sizeof buf ? static_cast<std::size_t>(left) : sizeof buf;
    errno = 0;
    if (std::fread(buf, 1, want, spool_) != want) fail("cannot read back the chunk index");
    out(buf, want);
    left -= want;
  }
  group(kChunkIndex, g);

  const std::uint64_t summary_offset_start = pos_;
  for (const Group& gr : groups) {
    b.clear();
    at = begin_record(b, kSummaryOffset);
    put_u8(b, gr.op);
    put_u64(b, gr.start);
    put_u64(b, gr.length);
    end_record(b, at);
    out_summary(b);
  }

  b.clear();
  put_u8(b, kFooter);
  put_u64(b, 8 + 8 + 4);
  put_u64(b, summary_start);
  put_u64(b, summary_offset_start);
  out_summary(b);
  b.clear();
  put_u32(b, summary_crc_);
  in_summary_ = false;
  out_summary(b);
  out(kMagic, sizeof kMagic);

  std::FILE* f = file_;
  file_ = nullptr;
  errno = 0;
  if (std::fclose(f) != 0) fail("write failed at close (disk full?)");
  std::fclose(spool_);
  spool_ = nullptr;
}

}  // namespace kairos::mcap
