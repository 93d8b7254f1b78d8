// The exported entry points of one backend plugin (compiled once per backend
// with KAIROS_DDS_PLUGIN_NS = cyclone | fastdds; see dds/src/factory.cpp).
#include "kairos/dds/backend.hpp"

#ifndef KAIROS_DDS_PLUGIN_NS
#error "KAIROS_DDS_PLUGIN_NS must name the backend namespace"
#endif

extern "C" {
__attribute__((visibility("default"))) extern const int kairos_dds_plugin_abi;
const int kairos_dds_plugin_abi = kairos::dds::kPluginAbi;

__attribute__((visibility("default"))) kairos::dds::Participant* kairos_dds_plugin_make_participant(
    int domain_id, const kairos::dds::ParticipantOptions& options) {
  return kairos::dds::KAIROS_DDS_PLUGIN_NS::make_participant(domain_id, options).release();
}
}
