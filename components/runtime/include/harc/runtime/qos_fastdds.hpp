#pragma once
// harc::Qos <-> Fast DDS 2.9 QoS: the one mapping, used by the runtime's endpoints and by
// the command-line tools' raw readers and writers (tools/introspection), so that a tool's
// `--qos control:20` endpoint is exactly what a component's qos::control(20ms) one is.
//   reliability, durability, history (depth 0 = keep all), deadline, automatic liveliness
//   with its lease (asserted every lease/3); payloads allocated as samples need them
//   (DYNAMIC_REUSABLE); writers publish synchronously and, when reliable, heartbeat every
//   100 ms so that a lost fragment is repaired within a control period.
// from_fastdds() reads the same policies back (a local QoS, or what discovery reports of a
// remote endpoint).

#include <harc/runtime/qos.hpp>

#include <fastdds/dds/core/policy/QosPolicies.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

namespace harc {

eprosima::fastdds::dds::DataWriterQos to_writer_qos(const Qos& qos);
eprosima::fastdds::dds::DataReaderQos to_reader_qos(const Qos& qos);
/// "RELIABILITY", "DURABILITY", "DEADLINE", ... for a policy id.
const char* policy_name(eprosima::fastdds::dds::QosPolicyId_t id);
/// The harc description of Fast DDS reader/writer policies. Durability beyond volatile reads
/// as transient local; a liveliness lease is kept whatever its kind. Discovery data carries
/// no history: pass a default HistoryQosPolicy and ignore the depth.
Qos from_fastdds(const eprosima::fastdds::dds::ReliabilityQosPolicy& reliability,
                 const eprosima::fastdds::dds::DurabilityQosPolicy& durability,
                 const eprosima::fastdds::dds::HistoryQosPolicy& history,
                 const eprosima::fastdds::dds::DeadlineQosPolicy& deadline,
                 const eprosima::fastdds::dds::LivelinessQosPolicy& liveliness);

}  // namespace harc
