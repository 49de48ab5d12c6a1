#include "harc/introspection/session.hpp"

#include <fastrtps/utils/IPLocator.h>
#include <unistd.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <harc/base/error.hpp>
#include <harc/msg/type_registry.hpp>
#include <harc/runtime/dds_time.hpp>
#include <harc/runtime/participant.hpp>
#include <harc/runtime/qos_fastdds.hpp>
#include <harc/runtime/type_description.hpp>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "harc/introspection/type_lookup.hpp"

namespace harc::introspection {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
namespace xt = eprosima::fastrtps::types;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

// Only Fast DDS's TypeInformation resolves over Fast DDS's TypeLookup: Cyclone DDS sends
// XTypes 1.3 hashes that no Fast DDS participant can answer.
bool is_eprosima(const rtps::GUID_t& guid) {
  return guid.guidPrefix.value[0] == 0x01 && guid.guidPrefix.value[1] == 0x0f;
}

std::string guid_text(const rtps::GuidPrefix_t& p) {
  std::ostringstream os;
  os << p;
  return os.str();
}
std::string guid_text(const rtps::GUID_t& g) {
  std::ostringstream os;
  os << g;
  return os.str();
}

// What discovery reports of a remote endpoint: the policies harc::Qos has, read by the
// runtime's one mapping, plus those only discovery carries (durability beyond transient
// local, manual liveliness kinds, ownership, partitions).
template <class RtpsQos>
QosSummary summarize(const RtpsQos& q) {
  QosSummary s = summary_of(from_fastdds(q.m_reliability, q.m_durability, dds::HistoryQosPolicy(),
                                         q.m_deadline, q.m_liveliness));
  switch (q.m_durability.kind) {
    case dds::TRANSIENT_DURABILITY_QOS: s.durability = QosSummary::Durability::kTransient; break;
    case dds::PERSISTENT_DURABILITY_QOS: s.durability = QosSummary::Durability::kPersistent; break;
    default: break;
  }
  switch (q.m_liveliness.kind) {
    case dds::AUTOMATIC_LIVELINESS_QOS: s.liveliness = QosSummary::Liveliness::kAutomatic; break;
    case dds::MANUAL_BY_PARTICIPANT_LIVELINESS_QOS:
      s.liveliness = QosSummary::Liveliness::kManualByParticipant;
      break;
    case dds::MANUAL_BY_TOPIC_LIVELINESS_QOS:
      s.liveliness = QosSummary::Liveliness::kManualByTopic;
      break;
  }
  s.exclusive_ownership = q.m_ownership.kind == dds::EXCLUSIVE_OWNERSHIP_QOS;
  for (auto it = q.m_partition.begin(); it != q.m_partition.end(); ++it)
    s.partitions.push_back(it->name());
  return s;
}

int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

QosSummary summary_of(const Qos& qos) {
  const auto seconds = [](const std::optional<Duration>& d) {
    return d ? static_cast<double>(d->count()) / 1e9 : std::numeric_limits<double>::infinity();
  };
  QosSummary s;
  s.reliability = qos.reliability == Qos::Reliability::kReliable
                      ? QosSummary::Reliability::kReliable
                      : QosSummary::Reliability::kBestEffort;
  s.durability = qos.durability == Qos::Durability::kTransientLocal
                     ? QosSummary::Durability::kTransientLocal
                     : QosSummary::Durability::kVolatile;
  s.liveliness = QosSummary::Liveliness::kAutomatic;
  s.deadline_s = seconds(qos.deadline);
  s.liveliness_lease_s = seconds(qos.liveliness_lease);
  return s;
}

Qos reader_qos_for(const std::vector<Endpoint>& writers, int depth) {
  Qos q = qos::sensor(depth);
  bool any = false, all_reliable = true, all_latched = true;
  for (const auto& w : writers) {
    if (!w.is_writer) continue;
    any = true;
    all_reliable = all_reliable && w.qos.reliability == QosSummary::Reliability::kReliable;
    all_latched = all_latched && w.qos.durability >= QosSummary::Durability::kTransientLocal;
  }
  if (any && all_reliable) q.reliable();
  if (any && all_latched) q.transient_local();
  return q;
}

class Session::Listener : public dds::DomainParticipantListener {
 public:
  explicit Listener(Session& s) : s_(s) {}

  void on_participant_discovery(dds::DomainParticipant*,
                                rtps::ParticipantDiscoveryInfo&& info) override {
    const auto guid = guid_text(info.info.m_guid.guidPrefix);
    std::lock_guard<std::mutex> g(s_.mutex_);
    if (info.status == rtps::ParticipantDiscoveryInfo::REMOVED_PARTICIPANT ||
        info.status == rtps::ParticipantDiscoveryInfo::DROPPED_PARTICIPANT) {
      s_.graph_.remove_participant(guid);
      return;
    }
    Participant p;
    p.guid = guid;
    p.name = info.info.m_participantName.to_string();
    for (auto it = info.info.m_properties.begin(); it != info.info.m_properties.end(); ++it) {
      const std::string k = it->first(), v = it->second();
      if (k == "harc.host") p.host = v;
      else if (k == "harc.process") p.process = v;
      else if (k == "harc.pid") p.pid = std::atoi(v.c_str());
      else if (k == "harc.tool") p.is_tool = true;
      else if (k == "harc.components") {
        std::stringstream ss(v);
        for (std::string c; std::getline(ss, c, ',');) {
          if (!c.empty()) p.components.push_back(c);
        }
      }
    }
    if (p.host.empty()) {
      // A foreign participant: name its host by the first unicast address it announced.
      for (const auto& l : info.info.metatraffic_locators.unicast) {
        if (l.kind != LOCATOR_KIND_UDPv4) continue;  // shared-memory locators carry no address
        const auto ip = rtps::IPLocator::toIPv4string(l);
        if (ip == "0.0.0.0") continue;
        p.host = ip;
        break;
      }
    }
    s_.graph_.upsert_participant(std::move(p));
  }

  void on_publisher_discovery(dds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) override {
    on_endpoint(info.info, info.status == rtps::WriterDiscoveryInfo::REMOVED_WRITER, true);
  }

  void on_type_discovery(dds::DomainParticipant*, const rtps::SampleIdentity&,
                         const eprosima::fastrtps::string_255& topic,
                         const eprosima::fastrtps::types::TypeIdentifier* identifier,
                         const eprosima::fastrtps::types::TypeObject* object,
                         eprosima::fastrtps::types::DynamicType_ptr) override {
    // get_types replies arrive with no topic name; discovery-time TypeObjects are ignored.
    if (topic.size() != 0 || !identifier || !object) return;
    s_.lookup_->reply(*identifier, *object);
  }

  void on_subscriber_discovery(dds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) override {
    on_endpoint(info.info, info.status == rtps::ReaderDiscoveryInfo::REMOVED_READER, false);
  }

 private:
  /// A writer or reader discovered or removed (their proxy data name the same fields).
  /// Writers that carry type information advertise it to the type lookup.
  template <class ProxyData>
  void on_endpoint(const ProxyData& d, bool removed, bool is_writer) {
    std::lock_guard<std::mutex> g(s_.mutex_);
    const auto guid = guid_text(d.guid());
    if (removed) {
      s_.graph_.remove_endpoint(guid);
      return;
    }
    Endpoint e;
    e.guid = guid;
    e.participant_guid = guid_text(d.guid().guidPrefix);
    e.is_writer = is_writer;
    e.topic = d.topicName().to_string();
    e.type_name = d.typeName().to_string();
    e.qos = summarize(d.m_qos);
    e.has_type_information = is_eprosima(d.guid()) && (d.has_type_information() || d.has_type());
    if (is_writer && e.has_type_information && d.has_type_information() &&
        d.type_information().assigned()) {
      s_.lookup_->advertised(e.type_name, d.type_information().type_information);
    }
    s_.graph_.upsert_endpoint(std::move(e));
  }

  Session& s_;
};

/// This tool's side of rt/_harc/type_information: it reads what harc processes describe
/// (feeding the type lookup, the graph and the schemas) and describes what it publishes.
class Session::Descriptions final : public dds::DataReaderListener {
 public:
  static constexpr std::size_t kMaxSchemaBytes = 1 << 20;

  Descriptions(Session& s, dds::DomainParticipant* p) : s_(s), participant_(p) {
    publisher_ = p->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = p->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    if (!publisher_ || !subscriber_) throw DdsError("cannot create the type description endpoints");
    writer_ = std::make_unique<TypeDescriptionWriter>(p, publisher_);
    reader_ = subscriber_->create_datareader(type_description_topic(p),
                                             type_description_reader_qos(), this);
    if (!reader_) throw DdsError(std::string("cannot create a reader on ") + kTypeDescriptionTopic);
  }
  ~Descriptions() override {
    reader_->set_listener(nullptr);
    subscriber_->delete_datareader(reader_);
    participant_->delete_subscriber(subscriber_);
    writer_.reset();
    participant_->delete_publisher(publisher_);
  }
  TypeDescriptionWriter& writer() { return *writer_; }

  void on_data_available(dds::DataReader* reader) override {
    harc_msgs::msg::TypeDescription d;
    dds::SampleInfo info;
    while (reader->take_next_sample(&d, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const std::string& name = d.type_name();
      if (name.empty() || name.size() > kMaxTypeNameBytes) continue;
      if (!d.fastdds_type_information().empty()) {
        try {
          s_.lookup_->advertised(name, decode_type_information(d.fastdds_type_information()));
        } catch (const FormatError&) {
          continue;  // a broken description: the type stays unknown, as without one
        }
      }
      std::lock_guard<std::mutex> g(s_.mutex_);
      if (s_.remote_schemas_.size() >= static_cast<std::size_t>(kMaxDescribedTypes)) continue;
      s_.graph_.add_described_type(name);
      if (!d.ros2idl().empty() && d.ros2idl().size() <= kMaxSchemaBytes)
        s_.remote_schemas_[name] = d.ros2idl();
    }
  }

 private:
  Session& s_;
  dds::DomainParticipant* participant_;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  std::unique_ptr<TypeDescriptionWriter> writer_;
  dds::DataReader* reader_ = nullptr;
};

Session::Session(SessionOptions options)
    : listener_(std::make_unique<Listener>(*this)), lookup_(std::make_unique<TypeLookup>()) {
  domain_id_ = resolve_domain_id(options.domain_id);
  ParticipantOptions po;
  po.domain_id = domain_id_;
  po.name = options.tool_name;
  po.profile_file = options.profile_file;
  if (po.profile_file.empty()) {
    if (const char* env = std::getenv("HARC_DDS_PROFILE"); env && *env) po.profile_file = env;
  }
  po.properties = {{"harc.host", host_name()},
                   {"harc.process", options.tool_name},
                   {"harc.pid", std::to_string(getpid())},
                   {"harc.tool", "1"}};
  // Answer TypeLookup for what pub/play advertise, like every harc process, and ask for
  // the types this binary does not link (resolve_remote_type()).
  po.type_lookup.server = true;
  po.type_lookup.client = true;
  participant_ = create_participant(po, listener_.get(), dds::StatusMask::none());
  try {
    descriptions_ = std::make_unique<Descriptions>(*this, participant_);
  } catch (...) {
    participant_->set_listener(nullptr);
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    throw;
  }
}

std::string Session::schema_for(const std::string& type_name) const {
  if (auto text = msg::TypeRegistry::instance().ros2idl_schema(type_name); !text.empty())
    return text;
  std::lock_guard<std::mutex> g(mutex_);
  const auto it = remote_schemas_.find(type_name);
  return it == remote_schemas_.end() ? std::string() : it->second;
}

std::optional<Session::McapSchema> Session::mcap_schema_for(const std::string& type_name) const {
  if (auto text = msg::TypeRegistry::instance().ros2msg_schema(type_name))
    return McapSchema{"ros2msg", std::move(*text)};
  if (auto text = schema_for(type_name); !text.empty()) return McapSchema{"ros2idl", text};
  return std::nullopt;
}

Session::~Session() {
  descriptions_.reset();
  if (participant_) {
    participant_->set_listener(nullptr);
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

xt::DynamicType_ptr Session::resolve_remote_type(const std::string& type_name,
                                                 std::chrono::milliseconds timeout,
                                                 std::string* why) {
  return lookup_->resolve(*participant_, type_name, timeout, why);
}

void Session::settle(std::chrono::milliseconds wait,
                     const std::function<bool(const Graph&)>& done) {
  const auto end = std::chrono::steady_clock::now() + wait;
  while (std::chrono::steady_clock::now() < end) {
    if (done) {
      std::lock_guard<std::mutex> g(mutex_);
      if (done(graph_)) return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

Graph Session::graph() const {
  std::lock_guard<std::mutex> g(mutex_);
  return graph_;
}

namespace {

// One topic per (name, type) in this participant: Fast DDS refuses a second create_topic.
// `describe`: when set, a harc type published here is described to other tools as a harc
// process describes it (type_description.hpp), its TypeObjects bound to answer TypeLookup.
dds::Topic* topic_for(dds::DomainParticipant* p, const std::string& name,
                      const std::string& type_name, TypeDescriptionWriter* describe) {
  if (!p->find_type(type_name)) {
    dds::TypeSupport raw(new RawType(type_name));
    if (raw.register_type(p) != ReturnCode_t::RETCODE_OK) {
      throw DdsError("cannot register type " + type_name);
    }
  }
  if (describe) {
    if (const auto* entry = msg::TypeRegistry::instance().find(type_name)) {
      entry->register_type_objects();
      describe->describe(type_name);
    }
  }
  if (auto* d = p->lookup_topicdescription(name)) return static_cast<dds::Topic*>(d);
  auto* t = p->create_topic(name, type_name, dds::TOPIC_QOS_DEFAULT);
  if (!t) throw DdsError("cannot create topic " + name + " of type " + type_name);
  return t;
}

class RawReader final : public Session::Subscription, public dds::DataReaderListener {
 public:
  RawReader(dds::DomainParticipant* p, dds::Topic* topic, const Qos& qos,
            std::function<void(RawSample&&)> cb)
      : participant_(p), callback_(std::move(cb)) {
    subscriber_ = p->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    reader_ =
        subscriber_ ? subscriber_->create_datareader(topic, to_reader_qos(qos), this) : nullptr;
    if (!reader_) throw DdsError("cannot create a reader on " + topic->get_name());
  }
  ~RawReader() override {
    reader_->set_listener(nullptr);
    subscriber_->delete_datareader(reader_);
    participant_->delete_subscriber(subscriber_);
  }
  uint64_t received() const override { return received_; }
  uint64_t lost() const override { return lost_; }

  void on_data_available(dds::DataReader* reader) override {
    RawBytes data;
    dds::SampleInfo info;
    while (reader->take_next_sample(&data, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      ++received_;
      RawSample s;
      s.data = std::move(data);
      s.source_ns = from_dds(info.source_timestamp).nanoseconds();
      s.reception_ns = now_ns();
      callback_(std::move(s));
      data = RawBytes();
    }
  }
  void on_sample_lost(dds::DataReader*, const dds::SampleLostStatus& status) override {
    lost_ = static_cast<uint64_t>(status.total_count);
  }

 private:
  dds::DomainParticipant* participant_;
  dds::Subscriber* subscriber_ = nullptr;
  dds::DataReader* reader_ = nullptr;
  std::function<void(RawSample&&)> callback_;
  std::atomic<uint64_t> received_{0}, lost_{0};
};

class RawWriter final : public Session::Publication {
 public:
  RawWriter(dds::DomainParticipant* p, dds::Topic* topic, const Qos& qos) : participant_(p) {
    publisher_ = p->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    writer_ = publisher_ ? publisher_->create_datawriter(topic, to_writer_qos(qos)) : nullptr;
    if (!writer_) throw DdsError("cannot create a writer on " + topic->get_name());
  }
  ~RawWriter() override {
    publisher_->delete_datawriter(writer_);
    participant_->delete_publisher(publisher_);
  }
  bool publish(const RawBytes& payload) override {
    return writer_->write(const_cast<RawBytes*>(&payload));
  }
  int matched() const override {
    dds::PublicationMatchedStatus s;
    writer_->get_publication_matched_status(s);
    return s.current_count;
  }

 private:
  dds::DomainParticipant* participant_;
  dds::Publisher* publisher_ = nullptr;
  dds::DataWriter* writer_ = nullptr;
};

}  // namespace

std::unique_ptr<Session::Subscription> Session::subscribe(
    const std::string& dds_topic, const std::string& type_name, const Qos& qos,
    std::function<void(RawSample&&)> on_sample) {
  auto* t = topic_for(participant_, dds_topic, type_name, nullptr);
  return std::make_unique<RawReader>(participant_, t, qos, std::move(on_sample));
}

std::unique_ptr<Session::Publication> Session::advertise(const std::string& dds_topic,
                                                         const std::string& type_name,
                                                         const Qos& qos) {
  auto* t = topic_for(participant_, dds_topic, type_name, &descriptions_->writer());
  return std::make_unique<RawWriter>(participant_, t, qos);
}

}  // namespace harc::introspection
