#include "kairos/mcap/reader.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cinttypes>
#include <cstring>

#include <lz4frame.h>
#include <zstd.h>

#include "kairos/mcap/crc32.hpp"

namespace kairos::mcap {
namespace {

constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};
enum Op : std::uint8_t {
  kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04, kMessage = 0x05, kChunk = 0x06,
  kDataEnd = 0x0F,
};
// The opcodes the specification defines (0x01-0x0F); the rest are skipped
// outside chunks, except the reserved 0x00.
bool defined_op(std::uint8_t op) { return op >= 0x01 && op <= 0x0F; }
// Bytes a Chunk record may hold beyond max_chunk_bytes: its fixed fields and
// compression name, and (with max_chunk_bytes / 64) lz4/zstd expanding
// incompressible data.
constexpr std::uint64_t kRecordSlack = 1u << 16;

const char* op_name(std::uint8_t op) {
  switch (op) {
    case 0x01: return "Header";
    case 0x02: return "Footer";
    case 0x03: return "Schema";
    case 0x04: return "Channel";
    case 0x05: return "Message";
    case 0x06: return "Chunk";
    case 0x07: return "Message Index";
    case 0x08: return "Chunk Index";
    case 0x09: return "Attachment";
    case 0x0A: return "Attachment Index";
    case 0x0B: return "Statistics";
    case 0x0C: return "Metadata";
    case 0x0D: return "Metadata Index";
    case 0x0E: return "Summary Offset";
    case 0x0F: return "Data End";
    default: return "unknown";
  }
}

std::uint64_t load_le(const std::uint8_t* p, std::size_t n) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}

std::string hex32(std::uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%08" PRIx32, v);
  return b;
}

}  // namespace

class McapReader::Source {
 public:
  virtual ~Source() = default;
  // Up to n bytes; fewer only at the end.
  virtual std::size_t read(void* out, std::size_t n) = 0;
  virtual std::uint64_t size() const = 0;
};

namespace {

class FileSource final : public McapReader::Source {
 public:
  FileSource(std::FILE* f, std::uint64_t size) : f_(f), size_(size) {}
  ~FileSource() override { std::fclose(f_); }
  std::size_t read(void* out, std::size_t n) override { return std::fread(out, 1, n, f_); }
  std::uint64_t size() const override { return size_; }

 private:
  std::FILE* f_;
  std::uint64_t size_;
};

class MemorySource final : public McapReader::Source {
 public:
  MemorySource(const std::uint8_t* p, std::size_t n) : p_(p), n_(n) {}
  std::size_t read(void* out, std::size_t n) override {
    const std::size_t k = n < n_ - at_ ? n : n_ - at_;
    if (k != 0) std::memcpy(out, p_ + at_, k);
    at_ += k;
    return k;
  }
  std::uint64_t size() const override { return n_; }

 private:
  const std::uint8_t* p_;
  std::size_t n_;
  std::size_t at_ = 0;
};

}  // namespace

// Bounds-checked little-endian field reader over one record's content.
class McapReader::Cursor {
 public:
  Cursor(const McapReader& r, const std::uint8_t* p, std::size_t n, std::uint64_t offset, std::uint8_t op)
      : r_(r), p_(p), n_(n), offset_(offset), op_(op) {}
  std::uint8_t u8() { return static_cast<std::uint8_t>(load_le(take(1), 1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(load_le(take(2), 2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(load_le(take(4), 4)); }
  std::uint64_t u64() { return load_le(take(8), 8); }
  std::string str() {
    const std::uint32_t n = u32();
    const std::uint8_t* s = take(n);
    return std::string(reinterpret_cast<const char*>(s), n);
  }
  const std::uint8_t* take(std::uint64_t k) {
    if (k > n_ - at_)
      r_.malformed(offset_, std::string(op_name(op_)) + " record: a field runs past the record's end (" +
                                std::to_string(n_) + " bytes long)");
    const std::uint8_t* p = p_ + at_;
    at_ += static_cast<std::size_t>(k);
    return p;
  }
  std::size_t left() const { return n_ - at_; }
  std::uint64_t offset() const { return offset_; }

 private:
  const McapReader& r_;
  const std::uint8_t* p_;
  std::size_t n_;
  std::size_t at_ = 0;
  std::uint64_t offset_;  // of the record (its opcode), for messages
  std::uint8_t op_;
};

McapReader::McapReader(const std::string& path, ReaderOptions o) : name_(path), opt_(o) {
  errno = 0;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) throw McapError(printable("mcap: " + path + ": cannot open: " + std::strerror(errno)));
  struct stat st{};
  if (fstat(fileno(f), &st) != 0 || !S_ISREG(st.st_mode)) {
    std::fclose(f);
    throw McapError(printable("mcap: " + path + ": not a regular file"));
  }
  src_ = std::make_unique<FileSource>(f, static_cast<std::uint64_t>(st.st_size));
  start();
}

McapReader::McapReader(const std::uint8_t* data, std::size_t size, std::string name, ReaderOptions o)
    : name_(std::move(name)), opt_(o), src_(std::make_unique<MemorySource>(data, size)) {
  start();
}

McapReader::~McapReader() { ZSTD_freeDCtx(static_cast<ZSTD_DCtx*>(zstd_)); }

std::string printable(std::string s) {
  for (char& ch : s)
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) ch = '?';
  return s;
}

void McapReader::malformed(std::uint64_t offset, const std::string& what) const {
  throw McapFormatError(printable("mcap: " + name_ + ": byte " + std::to_string(offset) + ": " + what +
                                  " (the file is damaged or not MCAP)"),
                        false);
}

void McapReader::truncated(std::uint64_t offset, const std::string& what) const {
  throw McapFormatError(printable("mcap: " + name_ + ": cut short (" + std::to_string(src_->size()) + " bytes): " + what +
                                  " at byte " + std::to_string(offset) + " (the writer stopped before closing the file)"),
                        true);
}

const McapReader::Schema* McapReader::schema(SchemaId id) const {
  auto it = schemas_.find(id);
  return it == schemas_.end() ? nullptr : &it->second;
}

void McapReader::read_exact(void* out, std::size_t n, std::uint64_t offset, const char* what) {
  if (src_->read(out, n) != n) truncated(offset, std::string("inside ") + what);
  if (after_data_end_)
    summary_crc_ = crc32_update(summary_crc_, out, n);
  else
    data_crc_ = crc32_update(data_crc_, out, n);
  pos_ += n;
}

void McapReader::start() {
  std::uint8_t magic[sizeof kMagic];
  const std::size_t got = src_->read(magic, sizeof magic);
  if (got < sizeof magic && std::memcmp(magic, kMagic, got) == 0) truncated(0, "inside the leading magic");
  if (std::memcmp(magic, kMagic, sizeof kMagic) != 0) malformed(0, "no MCAP magic at the start");
  data_crc_ = crc32(magic, sizeof magic);
  pos_ = sizeof magic;
  Message unused;
  read_outer_record(unused);  // the Header (read_outer_record refuses any other first record)
}

bool McapReader::next(Message& m) {
  for (;;) {
    if (done_) return false;
    if (chunk_pos_ < chunk_.size()) {
      if (next_chunk_message(m)) return true;
      continue;
    }
    if (read_outer_record(m)) return true;
  }
}

// One record of the file (not inside a chunk). True when it is a Message (then in m).
bool McapReader::read_outer_record(Message& m) {
  const std::uint64_t at = pos_;
  std::uint8_t head[9];
  const std::size_t got = src_->read(head, sizeof head);
  if (got == 0) truncated(at, "the file ends before its Footer");
  if (got < sizeof head) truncated(at, "inside a record's opcode and length");
  const std::uint8_t op = head[0];
  const std::uint64_t len = load_le(head + 1, 8);
  if (op == 0x00) malformed(at, "record with the reserved opcode 0x00");
  if (at == sizeof kMagic && op != kHeader) malformed(at, std::string("the first record is a ") + op_name(op) + ", not a Header");
  if (len > src_->size() - (at + sizeof head))
    truncated(at, std::string("inside a ") + op_name(op) + " record of " + std::to_string(len) + " bytes");
  if (op == kDataEnd) {
    // Everything before this record is the data section.
    const std::uint32_t computed = data_crc_;
    if (len < 4) malformed(at, "Data End record of " + std::to_string(len) + " bytes (4 expected)");
    record_.resize(static_cast<std::size_t>(len));
    pos_ += sizeof head;
    if (src_->read(record_.data(), record_.size()) != record_.size()) truncated(at, "inside the Data End record");
    pos_ += len;
    Cursor c(*this, record_.data(), record_.size(), at, op);
    const std::uint32_t stored = c.u32();
    if (stored != 0 && stored != computed)
      malformed(at, "data section CRC mismatch (stored " + hex32(stored) + ", computed " + hex32(computed) + ")");
    after_data_end_ = true;
    summary_begin_ = pos_;
    summary_crc_ = 0;
    return false;
  }
  if (after_data_end_)
    summary_crc_ = crc32_update(summary_crc_, head, sizeof head);
  else
    data_crc_ = crc32_update(data_crc_, head, sizeof head);
  pos_ += sizeof head;
  if (op == kFooter) {
    if (!after_data_end_) malformed(at, "Footer before Data End");
    std::uint8_t f[20];
    if (len != sizeof f) malformed(at, "Footer record of " + std::to_string(len) + " bytes (20 expected)");
    read_exact(f, 16, at, "the Footer record");
    const std::uint32_t computed = summary_crc_;
    if (src_->read(f + 16, 4) != 4) truncated(at, "inside the Footer record");
    pos_ += 4;
    const std::uint64_t summary_start = load_le(f, 8);
    const auto stored = static_cast<std::uint32_t>(load_le(f + 16, 4));
    if (summary_start != 0 && summary_start != summary_begin_)
      malformed(at, "Footer summary_start " + std::to_string(summary_start) + " is not the end of Data End (" +
                        std::to_string(summary_begin_) + ")");
    if (stored != 0 && stored != computed)
      malformed(at, "summary CRC mismatch (stored " + hex32(stored) + ", computed " + hex32(computed) + ")");
    std::uint8_t magic[sizeof kMagic];
    const std::size_t n = src_->read(magic, sizeof magic);
    if (n < sizeof magic && std::memcmp(magic, kMagic, n) == 0) truncated(pos_, "inside the closing magic");
    if (std::memcmp(magic, kMagic, sizeof magic) != 0) malformed(pos_, "no closing magic after the Footer");
    pos_ += sizeof magic;
    std::uint8_t extra;
    if (src_->read(&extra, 1) != 0) malformed(pos_, "bytes after the closing magic");
    done_ = true;
    return false;
  }
  if (op != kHeader && op != kSchema && op != kChannel && op != kMessage && op != kChunk) {
    skip(len, at, op);  // indexes, statistics, attachments, metadata, unknown opcodes
    return false;
  }
  const std::uint64_t limit = opt_.max_chunk_bytes + opt_.max_chunk_bytes / 64 + kRecordSlack;
  if (len > limit)
    malformed(at, std::string(op_name(op)) + " record of " + std::to_string(len) + " bytes, above the reader's limit of " +
                      std::to_string(limit));
  record_.resize(static_cast<std::size_t>(len));
  read_exact(record_.data(), record_.size(), at, (std::string("a ") + op_name(op) + " record").c_str());
  Cursor c(*this, record_.data(), record_.size(), at, op);
  switch (op) {
    case kHeader:
      if (at != sizeof kMagic) malformed(at, "a second Header record");
      profile_ = c.str();
      library_ = c.str();
      return false;
    case kSchema: define_schema(c, at); return false;
    case kChannel: define_channel(c, at); return false;
    case kMessage:
      if (after_data_end_) malformed(at, "Message record in the summary section");
      read_message(c, at, m);
      return true;
    case kChunk:
      if (after_data_end_) malformed(at, "Chunk record in the summary section");
      load_chunk(record_, at);
      return false;
    default:
      return false;
  }
}

void McapReader::skip(std::uint64_t len, std::uint64_t at, std::uint8_t op) {
  std::uint8_t buf[4096];
  const std::string what = std::string("a ") + op_name(op) + " record";
  while (len > 0) {
    const std::size_t n = len < sizeof buf ? static_cast<std::size_t>(len) : sizeof buf;
    read_exact(buf, n, at, what.c_str());
    len -= n;
  }
}

void McapReader::define_schema(Cursor& c, std::uint64_t offset) {
  Schema s;
  s.id = c.u16();
  s.name = c.str();
  s.encoding = c.str();
  s.data = c.str();
  if (s.id == 0) malformed(offset, "Schema record with id 0 (reserved for \"no schema\")");
  auto [it, fresh] = schemas_.emplace(s.id, s);
  if (!fresh && (it->second.name != s.name || it->second.encoding != s.encoding || it->second.data != s.data))
    malformed(offset, "schema " + std::to_string(s.id) + " redefined differently");
}

void McapReader::define_channel(Cursor& c, std::uint64_t offset) {
  Channel ch;
  ch.id = c.u16();
  ch.schema_id = c.u16();
  ch.topic = c.str();
  ch.message_encoding = c.str();
  const std::uint32_t map_len = c.u32();
  Cursor mc(*this, c.take(map_len), map_len, offset, kChannel);
  while (mc.left() > 0) {
    std::string k = mc.str();
    ch.metadata[k] = mc.str();
  }
  if (ch.schema_id != 0 && schemas_.count(ch.schema_id) == 0)
    malformed(offset, "channel " + std::to_string(ch.id) + " ('" + ch.topic + "') names schema " +
                          std::to_string(ch.schema_id) + ", not defined before it");
  auto [it, fresh] = channels_.emplace(ch.id, ch);
  if (!fresh && (it->second.topic != ch.topic || it->second.schema_id != ch.schema_id ||
                 it->second.message_encoding != ch.message_encoding || it->second.metadata != ch.metadata))
    malformed(offset, "channel " + std::to_string(ch.id) + " redefined differently");
}

void McapReader::read_message(Cursor& c, std::uint64_t offset, Message& m) {
  m.channel_id = c.u16();
  m.sequence = c.u32();
  m.log_time_ns = c.u64();
  m.publish_time_ns = c.u64();
  m.size = c.left();
  m.data = c.take(m.size);
  if (channels_.count(m.channel_id) == 0)
    malformed(offset, "Message on channel " + std::to_string(m.channel_id) + ", not defined before it");
}

void McapReader::load_chunk(const std::vector<std::uint8_t>& body, std::uint64_t offset) {
  Cursor c(*this, body.data(), body.size(), offset, kChunk);
  c.u64();  // message_start_time
  c.u64();  // message_end_time
  const std::uint64_t size = c.u64();
  const std::uint32_t stored_crc = c.u32();
  const std::string compression = c.str();
  const std::uint64_t records_len = c.u64();
  if (records_len != c.left())
    malformed(offset, "Chunk records length " + std::to_string(records_len) + " differs from the " +
                          std::to_string(c.left()) + " bytes the record holds");
  const std::uint8_t* in = c.take(records_len);
  if (size > opt_.max_chunk_bytes)
    malformed(offset, "Chunk of " + std::to_string(size) + " bytes uncompressed, above the reader's limit of " +
                          std::to_string(opt_.max_chunk_bytes));
  chunk_.resize(static_cast<std::size_t>(size));
  if (compression.empty()) {
    if (records_len != size)
      malformed(offset, "uncompressed Chunk of " + std::to_string(records_len) + " bytes says " + std::to_string(size));
    if (size != 0) std::memcpy(chunk_.data(), in, chunk_.size());
  } else if (compression == "zstd") {
    if (zstd_ == nullptr) zstd_ = ZSTD_createDCtx();
    if (zstd_ == nullptr) throw McapError("mcap: " + name_ + ": cannot create a zstd context");
    const std::size_t n = ZSTD_decompressDCtx(static_cast<ZSTD_DCtx*>(zstd_), chunk_.data(), chunk_.size(), in,
                                              static_cast<std::size_t>(records_len));
    if (ZSTD_isError(n) != 0u) malformed(offset, std::string("zstd Chunk does not decompress: ") + ZSTD_getErrorName(n));
    if (n != size)
      malformed(offset, "zstd Chunk decompresses to " + std::to_string(n) + " bytes, not the " + std::to_string(size) + " it says");
  } else if (compression == "lz4") {
    LZ4F_dctx* d = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&d, LZ4F_VERSION)) != 0u)
      throw McapError("mcap: " + name_ + ": cannot create an lz4 context");
    std::size_t out_at = 0, in_at = 0, hint = 1;
    while (hint != 0 && in_at < records_len) {  // hint 0: the frame is complete
      std::size_t out_n = chunk_.size() - out_at, in_n = static_cast<std::size_t>(records_len) - in_at;
      hint = LZ4F_decompress(d, chunk_.data() + out_at, &out_n, in + in_at, &in_n, nullptr);
      if (LZ4F_isError(hint) != 0u) {
        const std::string e = LZ4F_getErrorName(hint);
        LZ4F_freeDecompressionContext(d);
        malformed(offset, "lz4 Chunk does not decompress: " + e);
      }
      out_at += out_n;
      in_at += in_n;
      if (out_n == 0 && in_n == 0) break;  // no progress: output full before the frame ended
    }
    LZ4F_freeDecompressionContext(d);
    if (hint == 0 && in_at != records_len) malformed(offset, "lz4 Chunk holds bytes after its frame");
    if (hint != 0 || out_at != size)
      malformed(offset, "lz4 Chunk decompresses to " + std::string(hint != 0 ? "an incomplete frame" : std::to_string(out_at) + " bytes") +
                            ", not the " + std::to_string(size) + " bytes it says");
  } else {
    malformed(offset, "Chunk compression '" + compression + "' is not supported (none, lz4, zstd)");
  }
  if (stored_crc != 0) {
    const std::uint32_t computed = crc32(chunk_.data(), chunk_.size());
    if (computed != stored_crc)
      malformed(offset, "Chunk CRC mismatch (stored " + hex32(stored_crc) + ", computed " + hex32(computed) + ")");
  }
  chunk_pos_ = 0;
  chunk_offset_ = offset;
}

// The next record inside the current chunk; true when it is a Message.
bool McapReader::next_chunk_message(Message& m) {
  const std::size_t left = chunk_.size() - chunk_pos_;
  const std::string where = " in the Chunk at byte " + std::to_string(chunk_offset_) + " (its byte " + std::to_string(chunk_pos_) + ")";
  if (left < 9) malformed(chunk_offset_, "a record header runs past the end of its chunk" + where);
  const std::uint8_t op = chunk_[chunk_pos_];
  const std::uint64_t len = load_le(chunk_.data() + chunk_pos_ + 1, 8);
  if (len > left - 9) malformed(chunk_offset_, std::string(op_name(op)) + " record runs past the end of its chunk" + where);
  const std::uint8_t* body = chunk_.data() + chunk_pos_ + 9;
  chunk_pos_ += 9 + static_cast<std::size_t>(len);
  if (op == 0x00 || (defined_op(op) && op != kSchema && op != kChannel && op != kMessage))
    malformed(chunk_offset_, std::string(op_name(op)) + " record inside a chunk" + where);
  Cursor c(*this, body, static_cast<std::size_t>(len), chunk_offset_, op);
  switch (op) {
    case kSchema: define_schema(c, chunk_offset_); return false;
    case kChannel: define_channel(c, chunk_offset_); return false;
    case kMessage: read_message(c, chunk_offset_, m); return true;
    default: return false;
  }
}

}  // namespace kairos::mcap
