#include <harc/base/check.hpp>
#include <harc/runtime/dds_time.hpp>
#include <harc/runtime/qos_fastdds.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace harc {

namespace fdds = eprosima::fastdds::dds;

std::string Qos::describe() const {
  std::ostringstream out;
  out << (reliability == Reliability::kReliable ? "reliable" : "best_effort") << ", "
      << (durability == Durability::kTransientLocal ? "transient_local" : "volatile") << ", ";
  if (depth == 0) out << "keep_all";
  else out << "keep_last(" << depth << ")";
  if (deadline) out << ", deadline " << to_seconds(*deadline) * 1e3 << " ms";
  if (liveliness_lease)
    out << ", liveliness lease " << to_seconds(*liveliness_lease) * 1e3 << " ms";
  return out.str();
}

namespace qos {
Qos sensor(int depth) { return Qos{}.best_effort().keep_last(depth); }
Qos reliable(int depth) { return Qos{}.reliable().keep_last(depth); }
Qos latched() { return Qos{}.reliable().transient_local().keep_last(1); }
Qos control(Duration deadline) {
  HARC_THROW_UNLESS(deadline.count() > 0, deadline.count());
  return Qos{}.reliable().keep_last(1).with_deadline(deadline).with_liveliness(
      std::max<Duration>(deadline, 10ms));
}
}  // namespace qos

namespace {

template <class DdsQos>
void fill(const Qos& q, DdsQos& out) {
  out.reliability().kind = q.reliability == Qos::Reliability::kReliable
                               ? fdds::RELIABLE_RELIABILITY_QOS
                               : fdds::BEST_EFFORT_RELIABILITY_QOS;
  out.durability().kind = q.durability == Qos::Durability::kTransientLocal
                              ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS
                              : fdds::VOLATILE_DURABILITY_QOS;
  if (q.depth == 0) {
    out.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  } else {
    out.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    out.history().depth = q.depth;
  }
  if (q.deadline) out.deadline().period = to_dds(*q.deadline);
  if (q.liveliness_lease) {
    out.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
    out.liveliness().lease_duration = to_dds(*q.liveliness_lease);
    // Assert well inside the lease so that only a vanished writer is reported as lost.
    out.liveliness().announcement_period = to_dds(*q.liveliness_lease / 3);
  }
}

}  // namespace

fdds::DataWriterQos to_writer_qos(const Qos& q) {
  fdds::DataWriterQos out = fdds::DATAWRITER_QOS_DEFAULT;
  fill(q, out);
  // Synchronous publishing keeps latency low; large samples are fragmented by the transport.
  out.publish_mode().kind = fdds::SYNCHRONOUS_PUBLISH_MODE;
  out.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  if (q.reliability == Qos::Reliability::kReliable) {
    // Fast heartbeats so that a lost fragment is repaired within a control period.
    out.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 100000000);
  }
  return out;
}

fdds::DataReaderQos to_reader_qos(const Qos& q) {
  fdds::DataReaderQos out = fdds::DATAREADER_QOS_DEFAULT;
  fill(q, out);
  out.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  return out;
}

const char* policy_name(fdds::QosPolicyId_t id) {
  switch (id) {
    case fdds::DURABILITY_QOS_POLICY_ID: return "DURABILITY";
    case fdds::DEADLINE_QOS_POLICY_ID: return "DEADLINE";
    case fdds::LATENCYBUDGET_QOS_POLICY_ID: return "LATENCY_BUDGET";
    case fdds::OWNERSHIP_QOS_POLICY_ID: return "OWNERSHIP";
    case fdds::LIVELINESS_QOS_POLICY_ID: return "LIVELINESS";
    case fdds::RELIABILITY_QOS_POLICY_ID: return "RELIABILITY";
    case fdds::DESTINATIONORDER_QOS_POLICY_ID: return "DESTINATION_ORDER";
    case fdds::HISTORY_QOS_POLICY_ID: return "HISTORY";
    case fdds::PRESENTATION_QOS_POLICY_ID: return "PRESENTATION";
    case fdds::PARTITION_QOS_POLICY_ID: return "PARTITION";
    case fdds::DATAREPRESENTATION_QOS_POLICY_ID: return "DATA_REPRESENTATION";
    default: return "UNKNOWN";
  }
}

Qos from_fastdds(const fdds::ReliabilityQosPolicy& reliability,
                 const fdds::DurabilityQosPolicy& durability, const fdds::HistoryQosPolicy& history,
                 const fdds::DeadlineQosPolicy& deadline,
                 const fdds::LivelinessQosPolicy& liveliness) {
  Qos q;
  q.reliability = reliability.kind == fdds::RELIABLE_RELIABILITY_QOS
                      ? Qos::Reliability::kReliable
                      : Qos::Reliability::kBestEffort;
  q.durability = durability.kind == fdds::VOLATILE_DURABILITY_QOS
                     ? Qos::Durability::kVolatile
                     : Qos::Durability::kTransientLocal;
  q.depth = history.kind == fdds::KEEP_ALL_HISTORY_QOS ? 0 : history.depth;
  if (deadline.period != eprosima::fastrtps::c_TimeInfinite) q.deadline = from_dds(deadline.period);
  if (liveliness.lease_duration != eprosima::fastrtps::c_TimeInfinite)
    q.liveliness_lease = from_dds(liveliness.lease_duration);
  return q;
}

}  // namespace harc
