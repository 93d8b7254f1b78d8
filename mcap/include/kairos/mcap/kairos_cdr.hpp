// kairos wire types (idl/kairos.idl, module kairos::msg) as MCAP channels:
// the XCDR1 payload of each message struct (the bytes both DDS vendors put on
// the wire) and its `omgidl` schema (name kairos::msg::<Type>, data = the
// whole kairos IDL, which defines the type and every type it references).
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "kairos/dds/messages.hpp"
#include "kairos/mcap/writer.hpp"

namespace kairos::mcap {

// Serialize into `out` (replacing its contents).
void to_cdr(const dds::msg::VehicleState& m, std::vector<std::uint8_t>& out);
void to_cdr(const dds::msg::Command& m, std::vector<std::uint8_t>& out);
void to_cdr(const dds::msg::Plan& m, std::vector<std::uint8_t>& out);
void to_cdr(const dds::msg::SwarmState& m, std::vector<std::uint8_t>& out);
void to_cdr(const dds::msg::AgentStatus& m, std::vector<std::uint8_t>& out);
void to_cdr(const dds::msg::TargetFix& m, std::vector<std::uint8_t>& out);

// The text of idl/kairos.idl, embedded at build time.
std::string_view kairos_idl();

template <class T> constexpr std::string_view kSchemaName = "";
template <> inline constexpr std::string_view kSchemaName<dds::msg::VehicleState> = "kairos::msg::VehicleState";
template <> inline constexpr std::string_view kSchemaName<dds::msg::Command> = "kairos::msg::Command";
template <> inline constexpr std::string_view kSchemaName<dds::msg::Plan> = "kairos::msg::Plan";
template <> inline constexpr std::string_view kSchemaName<dds::msg::SwarmState> = "kairos::msg::SwarmState";
template <> inline constexpr std::string_view kSchemaName<dds::msg::AgentStatus> = "kairos::msg::AgentStatus";
template <> inline constexpr std::string_view kSchemaName<dds::msg::TargetFix> = "kairos::msg::TargetFix";

// Registers the omgidl schema of T with `w`.
template <class T>
SchemaId add_kairos_schema(McapWriter& w) {
  static_assert(!kSchemaName<T>.empty(), "not a kairos topic type");
  return w.add_schema(kSchemaName<T>, "omgidl", kairos_idl());
}

// Message encoding of every kairos channel.
inline constexpr std::string_view kCdrEncoding = "cdr";

}  // namespace kairos::mcap
