// Fuzz target: arbitrary bytes as an MCAP file for kairos_mcap's reader
// (mcap/reader.hpp), and every message of a kairos schema through the CDR
// decoder (mcap/kairos_cdr_read.hpp), as kairos replay reads a recording.
// The properties are the reader's contract:
//  * McapFormatError is the only error the reader throws, McapError the only
//    one the decoder throws, each one line;
//  * a message's channel is known, and its schema when it names one;
//  * once next() returned false it keeps returning false.
// Chunks are capped at 1 MiB here so a claimed size cannot make the target
// slow; the cap is checked before any allocation.
#include <string>

#include "fuzz_input.hpp"
#include "kairos/mcap/kairos_cdr.hpp"
#include "kairos/mcap/kairos_cdr_read.hpp"
#include "kairos/mcap/reader.hpp"

namespace {
using namespace kairos;
namespace msg = kairos::dds::msg;
constexpr const char* kTarget = "fuzz_mcap";

void one_line(const char* what) {
  if (std::string(what).find('\n') != std::string::npos) fuzz::fail(kTarget, std::string("error of two lines: ") + what);
}

template <class T>
bool decode_as(const std::string& schema, const mcap::McapReader::Message& m) {
  if (schema != mcap::kSchemaName<T>) return false;
  T v;
  try {
    mcap::from_cdr(m.data, m.size, v);
  } catch (const mcap::McapError& e) {
    one_line(e.what());
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mcap::ReaderOptions o;
  o.max_chunk_bytes = 1u << 20;
  try {
    mcap::McapReader r(data, size, "fuzz", o);
    mcap::McapReader::Message m;
    while (r.next(m)) {
      if (r.channels().count(m.channel_id) == 0) fuzz::fail(kTarget, "a message on an unknown channel");
      const auto& c = r.channel(m.channel_id);
      const auto* s = r.schema(c.schema_id);
      if (c.schema_id != 0 && s == nullptr) fuzz::fail(kTarget, "a channel naming an unknown schema");
      if (s == nullptr) continue;
      decode_as<msg::VehicleState>(s->name, m) || decode_as<msg::Command>(s->name, m) ||
          decode_as<msg::Plan>(s->name, m) || decode_as<msg::SwarmState>(s->name, m) ||
          decode_as<msg::AgentStatus>(s->name, m);
    }
    if (r.next(m)) fuzz::fail(kTarget, "next() returned a message after the end");
  } catch (const mcap::McapFormatError& e) {
    one_line(e.what());
  } catch (const mcap::McapError& e) {
    fuzz::fail(kTarget, std::string("McapError that is not a format error: ") + e.what());
  }
  return 0;
}
