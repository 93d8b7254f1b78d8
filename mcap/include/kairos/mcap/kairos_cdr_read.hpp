// The inverse of kairos_cdr.hpp: a kairos message type from the XCDR1
// little-endian payload of an MCAP channel (as kairos writes it: the 4-byte
// encapsulation header 00 01 00 00, then the fields in IDL order, each aligned
// to its size). Throws McapError naming the type when the payload is not that
// (wrong encapsulation, too short, or bytes left over beyond 3 bytes of
// final padding).
#pragma once

#include <cstddef>
#include <cstdint>

#include "kairos/dds/messages.hpp"
#include "kairos/mcap/writer.hpp"

namespace kairos::mcap {

void from_cdr(const std::uint8_t* data, std::size_t size, dds::msg::VehicleState& m);
void from_cdr(const std::uint8_t* data, std::size_t size, dds::msg::Command& m);
void from_cdr(const std::uint8_t* data, std::size_t size, dds::msg::Plan& m);
void from_cdr(const std::uint8_t* data, std::size_t size, dds::msg::SwarmState& m);
void from_cdr(const std::uint8_t* data, std::size_t size, dds::msg::AgentStatus& m);
void from_cdr(const std::uint8_t* data, std::size_t size, dds::msg::TargetFix& m);

}  // namespace kairos::mcap
