#include <harc/runtime/participant.hpp>

#include <harc/base/check.hpp>
#include <harc/base/env.hpp>
#include <harc/runtime/dds_time.hpp>

#include <harc/msg/type_registry.hpp>
#include <harc/security/enclave.hpp>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <unistd.h>

#include <chrono>
#include <cstdlib>

namespace harc {

namespace fdds = eprosima::fastdds::dds;

int resolve_domain_id(std::optional<int> explicit_id) {
  long long id = 0;  // wide: a huge $HARC_DOMAIN_ID must not wrap into range
  if (explicit_id) {
    id = *explicit_id;
  } else if (const auto env = env_integer("HARC_DOMAIN_ID", "an integer")) {
    id = *env;
  }
  if (id < 0 || id > 232)
    throw ConfigError("domain id " + std::to_string(id) + " out of range [0, 232]");
  return static_cast<int>(id);
}

std::optional<size_t> resolve_shm_segment_bytes(std::optional<size_t> explicit_bytes) {
  constexpr size_t kMin = 64u << 10, kMax = size_t{1} << 30;
  std::optional<size_t> bytes = explicit_bytes;
  std::string source = "shm_segment_bytes";
  const auto out_of_range = [&source](long long kib) {
    return ConfigError(source + ": shared-memory segment of " + std::to_string(kib) +
                       " KiB out of range [64 KiB, 1 GiB]");
  };
  if (!bytes) {
    const auto kib = env_integer("HARC_SHM_SEGMENT_KIB", "a size in KiB");
    if (!kib) return std::nullopt;
    source = "HARC_SHM_SEGMENT_KIB";
    // Checked in KiB: a negative or huge value must not wrap into range as bytes.
    if (*kib < 0 || *kib > static_cast<long long>(kMax >> 10)) throw out_of_range(*kib);
    bytes = static_cast<size_t>(*kib) << 10;
  }
  if (*bytes < kMin || *bytes > kMax) throw out_of_range(static_cast<long long>(*bytes >> 10));
  return bytes;
}

SecurityOptions resolve_security(const SecurityOptions& explicit_options) {
  SecurityOptions s = explicit_options;
  auto env = [](const char* name) {
    const char* v = std::getenv(name);
    return std::string(v != nullptr ? v : "");
  };
  if (s.keystore.empty()) s.keystore = env("HARC_SECURITY_KEYSTORE");
  if (s.enclave.empty()) s.enclave = env("HARC_SECURITY_ENCLAVE");
  if (s.keystore.empty() != s.enclave.empty()) {
    throw ConfigError(s.keystore.empty()
                          ? "enclave " + s.enclave +
                                " given without a keystore (--keystore or HARC_SECURITY_KEYSTORE)"
                          : "keystore " + s.keystore +
                                " given without an enclave (--enclave or HARC_SECURITY_ENCLAVE)");
  }
  return s;
}

std::string host_name() {
  if (const char* env = std::getenv("HARC_HOST"); env != nullptr && *env != '\0') return env;
  char buf[256] = {0};
  if (gethostname(buf, sizeof(buf) - 1) != 0) return "unknown";
  return buf;
}

namespace {

constexpr size_t kDefaultShmSegmentBytes = 8u << 20;

/// Applies `bytes` to the SHM transports of `pq` (a profile's, or harc's own).
void set_shm_segment(fdds::DomainParticipantQos& pq, size_t bytes) {
  for (auto& t : pq.transport().user_transports) {
    if (auto shm =
            std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(t)) {
      shm->segment_size(static_cast<uint32_t>(bytes));
    }
  }
}

}  // namespace

fdds::DomainParticipant* create_participant(const ParticipantOptions& options) {
  return create_participant(options, nullptr, fdds::StatusMask::all());
}

fdds::DomainParticipant* create_participant(const ParticipantOptions& options,
                                            fdds::DomainParticipantListener* listener,
                                            const fdds::StatusMask& mask) {
  if (options.domain_id < 0 || options.domain_id > 232) {
    throw ConfigError("domain id " + std::to_string(options.domain_id) + " out of range [0, 232]");
  }
  // Every harc TypeObject is bound before the participant exists: Fast DDS 2.9 resolves the
  // type information of discovered endpoints on its own threads from the first announcement
  // (and crashes building a DynamicType whose nested type is not in the local factory).
  harc::msg::TypeRegistry::instance().register_all_type_objects();
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos pq;
  if (!options.profile_file.empty()) {
    if (factory->load_XML_profiles_file(options.profile_file) != ReturnCode_t::RETCODE_OK) {
      throw ConfigError(options.profile_file + ": cannot load Fast DDS XML profiles");
    }
    if (!options.participant_profile.empty() &&
        factory->get_participant_qos_from_profile(options.participant_profile, pq) !=
            ReturnCode_t::RETCODE_OK) {
      throw ConfigError(options.profile_file + ": no participant profile '" +
                        options.participant_profile + "'");
    }
    if (options.participant_profile.empty()) factory->get_default_participant_qos(pq);
  } else {
    factory->get_default_participant_qos(pq);
    pq.transport().user_transports.push_back(
        std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
    pq.transport().user_transports.push_back(
        std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
    pq.transport().use_builtin_transports = false;
    set_shm_segment(pq, kDefaultShmSegmentBytes);
  }
  if (const auto bytes = resolve_shm_segment_bytes(options.shm_segment_bytes))
    set_shm_segment(pq, *bytes);
  pq.name(options.name);
  pq.wire_protocol().builtin.typelookup_config.use_server = options.type_lookup.server;
  pq.wire_protocol().builtin.typelookup_config.use_client = options.type_lookup.client;
  // A peer that vanishes without saying goodbye is forgotten after this lease.
  pq.wire_protocol().builtin.discovery_config.leaseDuration = to_dds(options.discovery.lease);
  pq.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod =
      to_dds(options.discovery.announcement_period);
  auto& props = pq.properties().properties();
  for (const auto& [name, value] : options.properties) props.emplace_back(name, value, true);
  const SecurityOptions security = resolve_security(options.security);
  if (security.enabled()) {
    // Checked here so that every way the material can be wrong is one line naming the file
    // (Fast DDS would log a dozen lines and return no participant).
    const auto files = security::enclave_files(security.keystore, security.enclave);
    security::check_enclave(files, std::chrono::system_clock::now());
    for (const auto& [name, value] : security::security_properties(files))
      props.emplace_back(name, value, false);  // local: never sent in discovery
  }
  const std::string enclave =
      "enclave=" + (security.enabled() ? security.enclave : std::string("/")) + ";";
  pq.user_data().data_vec(
      std::vector<eprosima::fastrtps::rtps::octet>(enclave.begin(), enclave.end()));

  fdds::DomainParticipant* participant =
      factory->create_participant(options.domain_id, pq, listener, mask);
  if (participant == nullptr) {
    if (security.enabled()) {
      throw ConfigError("Fast DDS refused the secured participant on domain " +
                        std::to_string(options.domain_id) + " with enclave " + security.enclave +
                        " of " + security.keystore + " (its log above says why)");
    }
    throw DdsError("cannot create the DDS participant on domain " +
                   std::to_string(options.domain_id));
  }
  return participant;
}

}  // namespace harc
