#include "kairos/mcap/kairos_recording.hpp"

namespace kairos::mcap {

KairosRecording::KairosRecording(const std::string& path, WriterOptions options) : w_(path, std::move(options)) {}

KairosRecording::Chan& KairosRecording::channel(const std::string& topic, std::string_view schema_name) {
  auto it = channels_.find(topic);
  if (it != channels_.end()) return it->second;
  auto s = schemas_.find(std::string(schema_name));
  if (s == schemas_.end())
    s = schemas_.emplace(std::string(schema_name), w_.add_schema(schema_name, "omgidl", kairos_idl())).first;
  return channels_.emplace(topic, Chan{w_.add_channel(topic, kCdrEncoding, s->second)}).first->second;
}

}  // namespace kairos::mcap
