// Fast DDS QoS for kairos: participant defaults (transport, discovery) and the
// mapping of the vendor-neutral QosSpec onto DataWriterQos / DataReaderQos.
#pragma once

#include <string>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "kairos/dds/dds.hpp"

namespace kairos::dds::fastdds {

// Loads the user's XML profiles once per process (DomainParticipantFactory::
// load_profiles(): FASTRTPS_DEFAULT_PROFILES_FILE, ./DEFAULT_FASTRTPS_PROFILES.xml;
// FASTDDS_DEFAULT_PROFILES_FILE, the 3.x name, is loaded too). Must run before
// any default QoS is read.
void load_profiles_once();

// Default participant QoS of the (XML) default profile, with kairos defaults
// applied to every setting the XML left at its Fast DDS default:
//  - transports: UDPv4 only (nothing in /dev/shm), with --transport shm
//    (KAIROS_TRANSPORT=shm) Fast DDS's shared-memory transport beside it.
//  - discovery: multicast plus unicast initial peers 127.0.0.1 (+ the addresses in
//    KAIROS_FASTDDS_PEERS, comma separated) over a participant-id range wide enough
//    for 100+ participants per host, so peers that do not listen to multicast
//    (Cyclone bound to lo) are found at once; fast initial announcements; a
//    short participant lease.
eprosima::fastdds::dds::DomainParticipantQos participant_qos(int domain_id, const ParticipantOptions& options);

// QosSpec -> writer/reader QoS (starting from the publisher's/subscriber's
// default, i.e. the XML default profile). Always XCDR1 and data-sharing off.
void apply(const QosSpec& spec, eprosima::fastdds::dds::DataWriterQos& q);
void apply(const QosSpec& spec, eprosima::fastdds::dds::DataReaderQos& q);

// One-line description of the effective transport/discovery choices (debugging).
std::string describe(const eprosima::fastdds::dds::DomainParticipantQos& q);

}  // namespace kairos::dds::fastdds
