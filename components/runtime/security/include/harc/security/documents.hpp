#pragma once
// The XML documents of DDS-Security's builtin access control (OMG DDS Security 1.1,
// §9.4.1.2 governance and §9.4.1.3 permissions), as text. Pure functions: values in, text
// out; signing them is keystore.hpp's job.
//
// Governance (one per keystore, every domain 0..232, as SROS2 writes it): unauthenticated
// participants refused, join access control on, discovery and liveliness encrypted, RTPS
// messages signed, and for every topic read and write access control on, metadata and data
// encrypted.
// Permissions (one per enclave): one grant for the enclave's subject "CN=<enclave>", valid
// from/to the enclave certificate's dates, allowing exactly the listed DDS topics (ROS 2
// names: "rt/walker/odom", "rq/<service>Request", "rr/<service>Reply"; "*" matches any
// topic as fnmatch does), default DENY.
#include <chrono>
#include <string>
#include <vector>

namespace harc::security {

using TimePoint = std::chrono::system_clock::time_point;

/// What one enclave may do: DDS topic names (or fnmatch patterns) it may publish and
/// subscribe. Empty lists allow nothing in that direction.
struct TopicGrant {
  std::vector<std::string> publish;
  std::vector<std::string> subscribe;
  /// Every topic both ways ("*"), what `harc security create-enclave` grants until a policy
  /// narrows it (as SROS2's create_enclave does).
  static TopicGrant everything() { return {{"*"}, {"*"}}; }
};

struct Validity {
  TimePoint not_before;
  TimePoint not_after;
};

/// The certificate subject (and permissions subject_name) of an enclave: "CN=/walker".
std::string enclave_subject(const std::string& enclave);

/// Checks an enclave name as SROS2 spells them: absolute ("/walker", "/friwalk/nuc"),
/// tokens of [A-Za-z0-9_], no empty token, at most 200 characters.
/// @throws ConfigError naming the enclave and what is wrong with it.
void check_enclave_name(const std::string& enclave);

std::string governance_xml();
/// @pre subject from enclave_subject(); grant topics are DDS names or patterns.
std::string permissions_xml(const std::string& subject, const Validity& validity,
                            const TopicGrant& grant);

/// One grant of a permissions document, as read back for the start-up check.
struct Grant {
  std::string subject_name;
  TimePoint not_before;
  TimePoint not_after;
};
/// The grants of a permissions document. @throws ConfigError naming `file` when it is not
/// XML or has no <dds><permissions><grant> with a subject and validity.
std::vector<Grant> parse_grants(const std::string& xml, const std::string& file);

/// A subject name in one spelling for comparisons: spaces around '=' and ',' dropped.
std::string normalize_subject(const std::string& subject);

/// "2026-12-22T05:00:00" (UTC, xs:dateTime without zone, as the permissions schema uses).
std::string to_xml_time(TimePoint t);

}  // namespace harc::security
