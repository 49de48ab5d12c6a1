#include <harc/base/check.hpp>
#include <harc/runtime/names.hpp>

#include <cctype>

namespace harc::names {
namespace {

void validate(const std::string& full, const std::string& original) {
  auto fail = [&](const std::string& why) {
    throw InvalidArgument("invalid name '" + original + "': " + why);
  };
  if (full.size() < 2 || full[0] != '/') fail("must not be empty");
  if (full.size() > kMaxNameLength) {
    throw InvalidArgument("invalid name '" + original.substr(0, 64) +
                          "...': " + std::to_string(full.size()) +
                          " characters, more than the limit of " + std::to_string(kMaxNameLength));
  }
  if (full.back() == '/') fail("must not end with '/'");
  bool token_start = true;
  for (size_t i = 1; i < full.size(); ++i) {
    const char c = full[i];
    if (c == '/') {
      if (token_start) fail("empty token ('//')");
      token_start = true;
      continue;
    }
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_'))
      fail(std::string("character '") + c + "' not allowed");
    if (token_start && std::isdigit(static_cast<unsigned char>(c)))
      fail("a token must not start with a digit");
    token_start = false;
  }
}

}  // namespace

std::string resolve(const std::string& name, const std::string& component) {
  std::string full;
  if (name.rfind("~/", 0) == 0) {
    full = "/" + component + name.substr(1);
  } else if (name == "~") {
    full = "/" + component;
  } else if (!name.empty() && name[0] == '/') {
    full = name;
  } else {
    full = "/" + name;
  }
  validate(full, name);
  return full;
}

std::string topic_to_dds(const std::string& name) { return "rt" + name; }

std::optional<std::string> topic_from_dds(const std::string& dds_name) {
  if (dds_name.rfind("rt/", 0) == 0) return dds_name.substr(2);
  return std::nullopt;
}

std::string service_request_topic(const std::string& name) { return "rq" + name + "Request"; }
std::string service_reply_topic(const std::string& name) { return "rr" + name + "Reply"; }

std::string type_to_ros(const std::string& wire_type) {
  // <pkg>::<kind>::dds_::<Name>_
  const std::string marker = "::dds_::";
  const auto m = wire_type.find(marker);
  if (m == std::string::npos || wire_type.back() != '_') return wire_type;
  const std::string head = wire_type.substr(0, m);  // pkg::kind
  const auto sep = head.find("::");
  if (sep == std::string::npos) return wire_type;
  const std::string name =
      wire_type.substr(m + marker.size(), wire_type.size() - m - marker.size() - 1);
  return head.substr(0, sep) + "/" + head.substr(sep + 2) + "/" + name;
}

std::string type_from_ros(const std::string& ros_type) {
  if (ros_type.find("::") != std::string::npos) return ros_type;
  const auto first = ros_type.find('/');
  const auto last = ros_type.rfind('/');
  if (first == std::string::npos) return ros_type;
  const std::string pkg = ros_type.substr(0, first);
  const std::string kind = first == last ? "msg" : ros_type.substr(first + 1, last - first - 1);
  const std::string name = ros_type.substr(last + 1);
  return pkg + "::" + kind + "::dds_::" + name + "_";
}

}  // namespace harc::names
