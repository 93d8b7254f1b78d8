// Backend plug-in points. Each backend is a separate static library in its own
// namespace that defines exactly this factory; the vendor-neutral factory
// make_participant() (dds/src/factory.cpp, library kairos_dds) calls it when
// the backend's CMake target exists (compile definitions
// KAIROS_DDS_HAVE_CYCLONE / KAIROS_DDS_HAVE_FASTDDS).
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
