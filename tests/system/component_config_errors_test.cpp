// Every component (loaded as `harc run` loads it, from its plugin), every declared parameter: a
// configuration mistake is a ConfigError that names the component and the parameter, and `harc run`
// turns it into one line on stderr and exit status 2. This is the container's rule
// (components/runtime container.cpp, parameters.cpp), so a component added later is covered without
// a line here.
#include <harc/runtime/container.hpp>
#include <harc/runtime/testing.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "child_process.hpp"

namespace harc {
namespace {

using ::testing::HasSubstr;

std::vector<std::string> component_types() {
  std::vector<std::string> out;
  for (const auto& n : ComponentRegistry::instance().names()) out.push_back(n);
  return out;
}

std::vector<ParameterDescriptor> declared(Context& ctx, const std::string& type) {
  ComponentContext cc{ctx, type, type, {}, true};
  return (*ComponentRegistry::instance().find(type))(cc)->parameters().descriptors();
}

/// Builds `type` in listing mode with one override; returns the ConfigError's text, or
/// "(no ConfigError)".
std::string listing_error(Context& ctx, const std::string& type, const std::string& param,
                          const std::string& yaml) {
  ComponentContext cc{ctx,
                      type,
                      type,
                      {{param, ParameterOverride{yaml, "-p " + type + "." + param + ":=" + yaml}}},
                      true};
  try {
    (*ComponentRegistry::instance().find(type))(cc);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no ConfigError)";
}

std::string wrong_type_value(ParameterType t) {
  switch (t) {
    case ParameterType::kString: return "[1, 2]";
    case ParameterType::kBool: return "maybe";
    case ParameterType::kInteger: return "1.5";
    case ParameterType::kDouble: return "fast";
    case ParameterType::kDoubleArray:
    case ParameterType::kIntegerArray:
    case ParameterType::kStringArray: return "{a: 1}";
  }
  return "?";
}

std::string format(double v, ParameterType t) {
  if (t == ParameterType::kInteger || t == ParameterType::kIntegerArray) {
    return std::to_string(static_cast<long long>(v));
  }
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

/// Values outside the declared range or choices; empty when the parameter has neither.
std::vector<std::string> out_of_range_values(const ParameterDescriptor& d) {
  std::vector<std::string> out;
  const bool array =
      d.type == ParameterType::kDoubleArray || d.type == ParameterType::kIntegerArray;
  auto wrap = [&](const std::string& v) { return array ? "[" + v + "]" : v; };
  if (d.options.min) out.push_back(wrap(format(std::floor(*d.options.min) - 1.0, d.type)));
  if (d.options.max) out.push_back(wrap(format(std::ceil(*d.options.max) + 1.0, d.type)));
  if (!d.options.choices.empty()) out.push_back("not_one_of_the_choices");
  return out;
}

class ComponentConfigErrors : public ::testing::Test {
 protected:
  Context ctx_{testing::test_context_options()};
};

TEST_F(ComponentConfigErrors, EveryParameterRejectsAWrongTypeNamingComponentAndParameter) {
  const auto types = component_types();
  ASSERT_GE(types.size(), 8u);
  int checked = 0;
  for (const auto& type : types) {
    for (const auto& d : declared(ctx_, type)) {
      const std::string what = listing_error(ctx_, type, d.name, wrong_type_value(d.type));
      EXPECT_THAT(what, HasSubstr("component '" + type + "'")) << type << "." << d.name;
      EXPECT_THAT(what, HasSubstr("parameter '" + d.name + "'")) << type << "." << d.name;
      ++checked;
    }
  }
  EXPECT_GE(checked, 40);
}

TEST_F(ComponentConfigErrors, EveryRangedParameterRejectsValuesOutOfRange) {
  int checked = 0;
  for (const auto& type : component_types()) {
    for (const auto& d : declared(ctx_, type)) {
      for (const auto& bad : out_of_range_values(d)) {
        const std::string what = listing_error(ctx_, type, d.name, bad);
        EXPECT_THAT(what, HasSubstr("component '" + type + "'"))
            << type << "." << d.name << " = " << bad;
        EXPECT_THAT(what, HasSubstr("parameter '" + d.name + "'"))
            << type << "." << d.name << " = " << bad;
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 30);
}

TEST_F(ComponentConfigErrors, EveryComponentRejectsAnUnknownParameterName) {
  for (const auto& type : component_types()) {
    Container container(ctx_,
                        {{type,
                          {{"no_such_parameter",
                            ParameterOverride{"1", "-p " + type + ".no_such_parameter:=1"}}}}});
    try {
      container.add(type);
      ADD_FAILURE() << type << " accepted an unknown parameter";
    } catch (const ConfigError& e) {
      EXPECT_THAT(e.what(), HasSubstr("component '" + type + "'")) << type;
      EXPECT_THAT(e.what(), HasSubstr("unknown parameter 'no_such_parameter'")) << type;
    }
  }
}

TEST_F(ComponentConfigErrors, EveryFileParameterRejectsAMissingFile) {
  int checked = 0;
  for (const auto& type : component_types()) {
    for (const auto& d : declared(ctx_, type)) {
      if (!d.options.file) continue;
      const std::string missing = "/nonexistent/harc/" + d.name + ".file";
      Container container(ctx_,
                          {{type, {{d.name, ParameterOverride{"\"" + missing + "\"", "test"}}}}});
      try {
        container.add(type);
        ADD_FAILURE() << type << "." << d.name << " accepted a missing file";
      } catch (const ConfigError& e) {
        EXPECT_THAT(e.what(), HasSubstr("component '" + type + "'"));
        EXPECT_THAT(e.what(), HasSubstr("parameter '" + d.name + "'"));
        EXPECT_THAT(e.what(), HasSubstr(missing));
      }
      ++checked;
    }
  }
  // can_bridge.device_file, skeleton_forecaster.model_file, skeleton_player.file at least.
  EXPECT_GE(checked, 3);
}

// Through the executable: one line, exit status 2, for each component.
TEST(ComponentConfigErrorsCli, HarcRunExitsTwoWithOneLineNamingComponentAndParameter) {
  Context ctx(testing::test_context_options());
  for (const auto& type : component_types()) {
    const auto params = declared(ctx, type);
    if (params.empty()) continue;
    const ParameterDescriptor& d = params.front();
    harc::test::ChildProcess p({HARC_BINARY, "run", type, "-p",
                                type + "." + d.name + ":=" + wrong_type_value(d.type), "--domain",
                                std::to_string(testing::unique_domain_id())});
    EXPECT_EQ(p.wait_exit(std::chrono::seconds(20)), 2) << type << ": " << p.output();
    const std::string out = p.output();
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
    EXPECT_THAT(out, HasSubstr("component '" + type + "'"));
    EXPECT_THAT(out, HasSubstr("parameter '" + d.name + "'"));
  }
}

TEST(ComponentConfigErrorsCli, ACoreRejectingItsFileIsAConfigurationErrorOfTheComponent) {
  const std::string bad = "/tmp/harc_bad_device_" + std::to_string(getpid()) + ".yaml";
  {
    std::ofstream out(bad);
    out << "bus:\n  transport: udp-bus:127.0.0.1:20000/8\n  bitrate: many\n";
  }
  harc::test::ChildProcess p({HARC_BINARY, "run", "can_bridge", "-p",
                              "can_bridge.device_file:=" + bad, "--domain",
                              std::to_string(testing::unique_domain_id())});
  EXPECT_EQ(p.wait_exit(std::chrono::seconds(20)), 2) << p.output();
  EXPECT_THAT(p.output(), HasSubstr("component 'can_bridge'"));
  EXPECT_THAT(p.output(), HasSubstr(bad + ":3:"));
  std::remove(bad.c_str());
}

TEST(ComponentConfigErrorsCli, UnknownMethodOfTheForecasterNamesTheChoices) {
  harc::test::ChildProcess p({HARC_BINARY, "run", "skeleton_forecaster", "-p",
                              "skeleton_forecaster.method:=gmmm", "--domain",
                              std::to_string(testing::unique_domain_id())});
  EXPECT_EQ(p.wait_exit(std::chrono::seconds(20)), 2) << p.output();
  EXPECT_THAT(p.output(), HasSubstr("parameter 'method': 'gmmm' is not one of:"));
}

}  // namespace
}  // namespace harc
