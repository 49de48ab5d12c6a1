#include <harc/security/documents.hpp>

#include <harc/base/error.hpp>

#include <tinyxml2.h>

#include <cctype>
#include <cstdio>
#include <ctime>
#include <sstream>

namespace harc::security {

namespace {

constexpr std::size_t kMaxEnclaveLength = 200;

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

constexpr const char* kHeader =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
    "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/";

void topics(std::ostringstream& out, const char* what, const std::vector<std::string>& names) {
  if (names.empty()) return;
  out << "        <" << what << ">\n          <topics>\n";
  for (const auto& n : names) out << "            <topic>" << xml_escape(n) << "</topic>\n";
  out << "          </topics>\n        </" << what << ">\n";
}

// "YYYY-MM-DDTHH:MM:SS" with an optional trailing "Z" or fraction, as UTC.
bool parse_xml_time(const char* text, TimePoint* out) {
  if (text == nullptr) return false;
  std::tm tm{};
  int consumed = 0;
  if (std::sscanf(text, "%4d-%2d-%2dT%2d:%2d:%2d%n", &tm.tm_year, &tm.tm_mon, &tm.tm_mday,
                  &tm.tm_hour, &tm.tm_min, &tm.tm_sec, &consumed) != 6) {
    return false;
  }
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  *out = std::chrono::system_clock::from_time_t(timegm(&tm));
  return true;
}

const char* child_text(const tinyxml2::XMLElement* e, const char* name) {
  const auto* c = e ? e->FirstChildElement(name) : nullptr;
  return c ? c->GetText() : nullptr;
}

}  // namespace

std::string enclave_subject(const std::string& enclave) { return "CN=" + enclave; }

void check_enclave_name(const std::string& enclave) {
  auto bad = [&](const std::string& why) {
    throw ConfigError("enclave '" + enclave.substr(0, 64) + "': " + why);
  };
  if (enclave.empty() || enclave[0] != '/') bad("must be absolute, e.g. /walker");
  if (enclave.size() > kMaxEnclaveLength) {
    bad("longer than " + std::to_string(kMaxEnclaveLength) + " characters");
  }
  if (enclave.size() == 1) bad("'/' is the keystore itself, not an enclave");
  bool token_start = true;
  for (std::size_t i = 1; i < enclave.size(); ++i) {
    const char c = enclave[i];
    if (c == '/') {
      if (token_start) bad("empty name between slashes");
      token_start = true;
    } else if (std::isalnum(static_cast<unsigned char>(c)) || c == '_') {
      token_start = false;
    } else {
      bad(std::string("character '") + c + "' (names are [A-Za-z0-9_] separated by '/')");
    }
  }
  if (token_start) bad("ends with '/'");
}

std::string to_xml_time(TimePoint t) {
  const std::time_t tt = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&tt, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

std::string governance_xml() {
  std::ostringstream out;
  out << kHeader << "omg_shared_ca_governance.xsd\">\n"
      << "  <domain_access_rules>\n"
         "    <domain_rule>\n"
         "      <domains>\n"
         "        <id_range><min>0</min><max>232</max></id_range>\n"
         "      </domains>\n"
         "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
         "      <enable_join_access_control>true</enable_join_access_control>\n"
         "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
         "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
         "      <rtps_protection_kind>SIGN</rtps_protection_kind>\n"
         "      <topic_access_rules>\n"
         "        <topic_rule>\n"
         "          <topic_expression>*</topic_expression>\n"
         "          <enable_discovery_protection>true</enable_discovery_protection>\n"
         "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
         "          <enable_read_access_control>true</enable_read_access_control>\n"
         "          <enable_write_access_control>true</enable_write_access_control>\n"
         "          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
         "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
         "        </topic_rule>\n"
         "      </topic_access_rules>\n"
         "    </domain_rule>\n"
         "  </domain_access_rules>\n"
         "</dds>\n";
  return out.str();
}

std::string permissions_xml(const std::string& subject, const Validity& validity,
                            const TopicGrant& grant) {
  std::ostringstream out;
  out << kHeader << "omg_shared_ca_permissions.xsd\">\n"
      << "  <permissions>\n"
      << "    <grant name=\"" << xml_escape(subject) << "\">\n"
      << "      <subject_name>" << xml_escape(subject) << "</subject_name>\n"
      << "      <validity>\n"
      << "        <not_before>" << to_xml_time(validity.not_before) << "</not_before>\n"
      << "        <not_after>" << to_xml_time(validity.not_after) << "</not_after>\n"
      << "      </validity>\n"
      << "      <allow_rule>\n"
      << "        <domains>\n"
      << "          <id_range><min>0</min><max>232</max></id_range>\n"
      << "        </domains>\n";
  topics(out, "publish", grant.publish);
  topics(out, "subscribe", grant.subscribe);
  out << "      </allow_rule>\n"
      << "      <default>DENY</default>\n"
      << "    </grant>\n"
      << "  </permissions>\n"
      << "</dds>\n";
  return out.str();
}

std::vector<Grant> parse_grants(const std::string& xml, const std::string& file) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS) {
    throw ConfigError(file + ": not a permissions document (XML error: " +
                      (doc.ErrorStr() ? doc.ErrorStr() : "?") + ")");
  }
  const auto* root = doc.FirstChildElement("dds");
  const auto* perms = root ? root->FirstChildElement("permissions") : nullptr;
  if (perms == nullptr) throw ConfigError(file + ": no <dds><permissions> element");
  std::vector<Grant> out;
  for (const auto* g = perms->FirstChildElement("grant"); g; g = g->NextSiblingElement("grant")) {
    Grant grant;
    const char* subject = child_text(g, "subject_name");
    const auto* validity = g->FirstChildElement("validity");
    if (subject == nullptr ||
        !parse_xml_time(child_text(validity, "not_before"), &grant.not_before) ||
        !parse_xml_time(child_text(validity, "not_after"), &grant.not_after)) {
      throw ConfigError(file + ": grant at line " + std::to_string(g->GetLineNum()) +
                        " lacks a subject_name or a validity with not_before/not_after");
    }
    grant.subject_name = subject;
    out.push_back(std::move(grant));
  }
  if (out.empty()) throw ConfigError(file + ": the permissions document has no grant");
  return out;
}

std::string normalize_subject(const std::string& subject) {
  std::string out;
  for (std::size_t i = 0; i < subject.size(); ++i) {
    const char c = subject[i];
    if (c == ' ') {
      const bool next_sep =
          i + 1 < subject.size() &&
          (subject[i + 1] == '=' || subject[i + 1] == ',' || subject[i + 1] == ' ');
      const bool prev_sep = !out.empty() && (out.back() == '=' || out.back() == ',');
      if (next_sep || prev_sep || out.empty()) continue;
    }
    out += c;
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

}  // namespace harc::security
