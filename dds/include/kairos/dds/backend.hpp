// Backend plug-in points. Each backend is a static library in its own
// namespace that defines exactly this factory, wrapped into a plugin
// (MODULE library lib/kairos/libkairos-dds-<vendor>.so, dds/src/plugin.cpp)
// that exports it with C linkage. The vendor-neutral make_participant()
// (dds/src/factory.cpp) loads the plugin on first use.
#pragma once

#include <memory>

#include "kairos/dds/dds.hpp"

namespace kairos::dds::cyclone {
// domain_id is already validated. Throws kairos::dds::Error on failure.
std::unique_ptr<Participant> make_participant(int domain_id, const ParticipantOptions& options);
}  // namespace kairos::dds::cyclone

namespace kairos::dds::fastdds {
std::unique_ptr<Participant> make_participant(int domain_id, const ParticipantOptions& options);
}  // namespace kairos::dds::fastdds

namespace kairos::dds {
// The plugin ABI: bump kPluginAbi whenever dds.hpp's Participant interface or
// the message structs change, so a stale plugin is refused, not crashed into.
constexpr int kPluginAbi = 4;
constexpr const char* kPluginPrefix = "libkairos-dds-";
constexpr const char* kPluginAbiSymbol = "kairos_dds_plugin_abi";
constexpr const char* kPluginFactorySymbol = "kairos_dds_plugin_make_participant";
// Returns a new participant (owned by the caller); throws kairos::dds::Error.
using MakeParticipantFn = Participant* (*)(int domain_id, const ParticipantOptions& options);
}  // namespace kairos::dds
