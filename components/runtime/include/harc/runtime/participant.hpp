#pragma once
// The one way harc creates a DomainParticipant. The process Context and the command-line
// tools' introspection Session both call create_participant(), so they use the same
// transports, environment variables, XML-profile handling, discovery timing and errors:
//   - no profile file: UDPv4 + shared memory (builtin transports off), the SHM segment
//     sized shm_segment_bytes, else $HARC_SHM_SEGMENT_KIB, else 8 MiB;
//   - a profile file: its participant profile (or its default one) decides; an explicit
//     size or $HARC_SHM_SEGMENT_KIB still overrides the segment of its SHM transports;
//   - always: the participant name, the discovery lease and announcement period, TypeLookup
//     as configured, `properties` propagated in discovery and ROS 2's `enclave=<E>;` user
//     data (E = the enclave, "/" when unsecured);
//   - security (a keystore and an enclave, explicit or $HARC_SECURITY_KEYSTORE and
//     $HARC_SECURITY_ENCLAVE): the enclave is checked first (harc/security/enclave.hpp: one
//     ConfigError line naming the file at fault), then the builtin PKI-DH, Access-Permissions
//     and AES-GCM-GMAC plugins are turned on with its files.
// Every harc TypeObject is registered before the participant exists (Fast DDS 2.9 resolves
// the type information of discovered endpoints on its own threads from the first
// announcement).

#include <harc/base/time.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace eprosima::fastdds::dds {
class DomainParticipant;
class DomainParticipantListener;
class StatusMask;
}  // namespace eprosima::fastdds::dds

namespace harc {

/// How quickly peers notice that this participant vanished without saying goodbye.
struct DiscoveryTiming {
  Duration lease = 10s;               ///< a silent peer is dropped after this
  Duration announcement_period = 2s;  ///< participant announcements; must be < lease
};

/// The builtin TypeLookup service (no XML for it before Fast DDS 2.11).
struct TypeLookupSettings {
  bool server = true;   ///< answer get_types for our types (generic tools resolve them)
  bool client = false;  ///< ask others for theirs (introspection's resolve_remote_type)
};

/// DDS-Security: both set or both empty (off).
struct SecurityOptions {
  std::string keystore;  ///< keystore root (SROS2 layout, harc/security/keystore.hpp)
  std::string enclave;   ///< "/walker"
  bool enabled() const { return !keystore.empty() || !enclave.empty(); }
};

/// Explicit values, else $HARC_SECURITY_KEYSTORE / $HARC_SECURITY_ENCLAVE (each one
/// separately). @throws ConfigError when only one of the two is given.
SecurityOptions resolve_security(const SecurityOptions& explicit_options);

struct ParticipantOptions {
  /// DDS domain. @pre 0..232 (resolve_domain_id()).
  int domain_id = 0;
  /// Participant name shown in discovery (the process or tool name).
  std::string name;
  /// Fast DDS XML profile file and the participant profile to use from it (empty: the
  /// file's default participant profile). Empty file: harc's own transports.
  std::string profile_file;
  std::string participant_profile;
  /// Shared-memory segment; resolved with resolve_shm_segment_bytes() (explicit, else
  /// $HARC_SHM_SEGMENT_KIB, else 8 MiB / what the profile says).
  std::optional<std::size_t> shm_segment_bytes;
  /// Participant properties, propagated in discovery (harc.host, harc.process, ...).
  std::vector<std::pair<std::string, std::string>> properties;
  DiscoveryTiming discovery;
  TypeLookupSettings type_lookup;
  /// Resolved with resolve_security() (so the environment turns security on too).
  SecurityOptions security;
};

/// Creates the participant described by `options`, without a listener.
/// @return never null; the caller owns it (delete_contained_entities(), then
/// DomainParticipantFactory::delete_participant()).
/// @throws ConfigError bad domain id, profile file that does not load, unknown participant
/// profile, bad $HARC_SHM_SEGMENT_KIB, a keystore or enclave that fails its check; DdsError
/// when Fast DDS refuses the participant.
eprosima::fastdds::dds::DomainParticipant* create_participant(const ParticipantOptions& options);
/// As above, with `listener` (not null, outliving the participant) for the statuses in
/// `mask`; discovery callbacks reach it whatever the mask.
eprosima::fastdds::dds::DomainParticipant* create_participant(
    const ParticipantOptions& options, eprosima::fastdds::dds::DomainParticipantListener* listener,
    const eprosima::fastdds::dds::StatusMask& mask);

/// Resolves the domain id: explicit value, else $HARC_DOMAIN_ID, else 0. Throws ConfigError.
int resolve_domain_id(std::optional<int> explicit_id);

/// The shared-memory segment size: explicit value, else $HARC_SHM_SEGMENT_KIB (KiB), else
/// nullopt (8 MiB, or what an XML profile says). Throws ConfigError outside 64 KiB .. 1 GiB.
std::optional<std::size_t> resolve_shm_segment_bytes(std::optional<std::size_t> explicit_bytes);

/// The host name advertised as harc.host: $HARC_HOST (set by `harc launch`: network
/// namespaces on one machine share the kernel's host name), else gethostname().
std::string host_name();

}  // namespace harc
