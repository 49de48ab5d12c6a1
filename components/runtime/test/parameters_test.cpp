#include <harc/runtime/names.hpp>
#include <harc/runtime/parameters.hpp>

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace harc {
namespace {

std::string write_temp(const std::string& text) {
  char name[] = "/tmp/harc_params_XXXXXX.yaml";
  const int fd = mkstemps(name, 5);
  EXPECT_GE(fd, 0);
  close(fd);
  std::ofstream(name) << text;
  return name;
}

template <class F>
std::string config_error(F f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a ConfigError";
  return "";
}

TEST(ParameterFile, ReadsInstancesWithLinesAndRosLevel) {
  const auto path = write_temp(
      "can_bridge:\n  watchdog_ms: 20\n  name: left\nother:\n  ros__parameters:\n    gains: [1, "
      "2.5]\n");
  const auto o = load_parameter_file(path);
  ASSERT_EQ(o.count("can_bridge"), 1u);
  EXPECT_EQ(o.at("can_bridge").at("watchdog_ms").yaml, "20");
  EXPECT_EQ(o.at("can_bridge").at("watchdog_ms").source, path + ":2");
  EXPECT_EQ(o.at("other").at("gains").source, path + ":6");
}

TEST(ParameterFile, MalformedYamlNamesFileAndLine) {
  const auto path = write_temp("a:\n  b: [1, 2\n  c: 3\n");
  const std::string e = config_error([&] { load_parameter_file(path); });
  EXPECT_NE(e.find(path + ":"), std::string::npos) << e;
  EXPECT_NE(e.find("malformed YAML"), std::string::npos) << e;
}

TEST(ParameterFile, WrongShapeAndMissingFile) {
  EXPECT_NE(
      config_error([&] { load_parameter_file(write_temp("- a\n- b\n")); }).find("expected a map"),
      std::string::npos);
  EXPECT_NE(
      config_error([&] { load_parameter_file(write_temp("comp: 3\n")); }).find("component 'comp'"),
      std::string::npos);
  EXPECT_NE(config_error([&] { load_parameter_file("/nonexistent/p.yaml"); }).find("cannot read"),
            std::string::npos);
}

TEST(ParameterOverride, NamesAreBounded) {
  ParameterOverrides o;
  const std::string longest(names::kMaxNameLength, 'p');
  EXPECT_NO_THROW(add_parameter_override("c." + longest + ":=1", o));
  EXPECT_THROW(add_parameter_override("c." + longest + "p:=1", o), ConfigError);
  EXPECT_THROW(add_parameter_override(longest + "c.x:=1", o), ConfigError);
  try {
    add_parameter_override("c." + std::string(20'000'000, 'p') + ":=1", o);
    ADD_FAILURE() << "a 20 MB parameter name was accepted";
  } catch (const ConfigError& e) {
    EXPECT_LT(std::string(e.what()).size(), 300u);
  }
}

TEST(ParameterOverride, ParsesAndRejectsBadSyntax) {
  ParameterOverrides o;
  add_parameter_override("can_bridge.watchdog_ms:=25", o);
  EXPECT_EQ(o["can_bridge"]["watchdog_ms"].yaml, "25");
  EXPECT_NE(config_error([&] {
              add_parameter_override("watchdog_ms:=25", o);
            }).find("component.parameter:=value"),
            std::string::npos);
  EXPECT_THROW(add_parameter_override("a.b=3", o), ConfigError);
}

ParameterStore store_with(const std::string& name, const std::string& yaml) {
  return ParameterStore("comp", {{name, ParameterOverride{yaml, "f.yaml:7"}}});
}

TEST(ParameterStore, DefaultsAndOverrides) {
  ParameterStore s = store_with("rate", "25.5");
  EXPECT_EQ(std::get<double>(s.declare({"rate", ParameterType::kDouble, "", {}}, 10.0)), 25.5);
  EXPECT_EQ(std::get<int64_t>(s.declare({"n", ParameterType::kInteger, "", {}}, int64_t{3})), 3);
  s.check_all_overrides_used();
}

TEST(ParameterStore, IntegerAcceptedForDoubleButNotTheReverse) {
  ParameterStore a = store_with("x", "3");
  EXPECT_EQ(std::get<double>(a.declare({"x", ParameterType::kDouble, "", {}}, 1.0)), 3.0);
  ParameterStore b = store_with("x", "3.5");
  const std::string e = config_error([&] {
    b.declare({"x", ParameterType::kInteger, "", {}}, int64_t{1});
  });
  EXPECT_EQ(e, "f.yaml:7: component 'comp': parameter 'x': expected integer, got '3.5'");
}

TEST(ParameterStore, WrongTypesAreErrorsNamingEverything) {
  ParameterStore a = store_with("flag", "yes please");
  EXPECT_EQ(config_error([&] {
              a.declare({"flag", ParameterType::kBool, "", {}}, false);
            }),
            "f.yaml:7: component 'comp': parameter 'flag': expected bool, got 'yes please'");
  ParameterStore b = store_with("gains", "3");
  EXPECT_NE(config_error([&] {
              b.declare({"gains", ParameterType::kDoubleArray, "", {}}, std::vector<double>{});
            }).find("expected a list of numbers"),
            std::string::npos);
  ParameterStore c = store_with("gains", "[1, x]");
  EXPECT_NE(config_error([&] {
              c.declare({"gains", ParameterType::kDoubleArray, "", {}}, std::vector<double>{});
            }).find("element 1"),
            std::string::npos);
  ParameterStore d = store_with("name", "[a, b]");
  EXPECT_NE(config_error([&] {
              d.declare({"name", ParameterType::kString, "", {}}, std::string());
            }).find("a list"),
            std::string::npos);
}

TEST(ParameterStore, OutOfRangeAndNanRejected) {
  ParameterStore a = store_with("w", "2000");
  EXPECT_EQ(config_error([&] {
              a.declare({"w", ParameterType::kDouble, "", range(5, 1000)}, 50.0);
            }),
            "f.yaml:7: component 'comp': parameter 'w': value 2000.0 out of range [5.0, 1000.0]");
  ParameterStore b = store_with("w", ".nan");
  EXPECT_NE(config_error([&] {
              b.declare({"w", ParameterType::kDouble, "", {}}, 50.0);
            }).find("NaN"),
            std::string::npos);
  ParameterStore c("comp", {});
  EXPECT_NE(config_error([&] {
              c.declare({"w", ParameterType::kDouble, "", range(5, 10)}, 50.0);
            }).find("default value"),
            std::string::npos);
}

TEST(ParameterStore, UnknownParameterIsAnError) {
  ParameterStore s = store_with("watchdog_msec", "20");
  s.declare({"watchdog_ms", ParameterType::kDouble, "", {}}, 50.0);
  const std::string e = config_error([&] { s.check_all_overrides_used(); });
  EXPECT_EQ(
      e, "f.yaml:7: component 'comp': unknown parameter 'watchdog_msec' (declared: watchdog_ms)");
}

TEST(ParameterStore, RunTimeSetHonoursReadOnlyRangeAndValidator) {
  ParameterStore s("comp", {});
  s.declare({"fixed", ParameterType::kInteger, "", {}}, int64_t{1});
  s.declare({"gain", ParameterType::kDouble, "", range(0, 10).dynamic()}, 1.0);
  EXPECT_NE(s.set("fixed", "2")->find("read-only"), std::string::npos);
  EXPECT_NE(s.set("missing", "2")->find("no parameter 'missing'"), std::string::npos);
  EXPECT_NE(s.set("gain", "11")->find("out of range"), std::string::npos);
  double seen = 0;
  s.on_change("gain", [&](const ParameterValue& v) { seen = std::get<double>(v); });
  s.set_validator("gain", [](const ParameterValue& v) -> std::optional<std::string> {
    if (std::get<double>(v) == 3.0) return std::string("three is unlucky");
    return std::nullopt;
  });
  EXPECT_NE(s.set("gain", "3")->find("three is unlucky"), std::string::npos);
  EXPECT_FALSE(s.set("gain", "4").has_value());
  EXPECT_EQ(seen, 4.0);
  EXPECT_EQ(std::get<double>(*s.get("gain")), 4.0);
}

// A relative file parameter that the current directory lacks resolves under the data root
// (harc::resolve_data_file), at declaration and at run time; a missing one stays an error.
TEST(ParameterStore, RelativeFileParameterFallsBackToTheDataRoot) {
  const std::string root = "/tmp/harc_params_data_root_" + std::to_string(::getpid());
  std::filesystem::create_directories(root + "/deploy");
  std::ofstream(root + "/deploy/a.yaml") << "a: 1\n";
  std::ofstream(root + "/deploy/b.yaml") << "b: 1\n";
  ::setenv("HARC_DATA_DIR", root.c_str(), 1);
  ParameterStore s = store_with("device_file", "deploy/a.yaml");
  EXPECT_EQ(std::get<std::string>(s.declare(
                {"device_file", ParameterType::kString, "", file_path().dynamic()}, std::string())),
            root + "/deploy/a.yaml");
  EXPECT_FALSE(s.set("device_file", "deploy/b.yaml").has_value());
  EXPECT_EQ(std::get<std::string>(*s.get("device_file")), root + "/deploy/b.yaml");
  EXPECT_NE(s.set("device_file", "deploy/none.yaml")->find("file 'deploy/none.yaml'"),
            std::string::npos);
  ::unsetenv("HARC_DATA_DIR");
  std::filesystem::remove_all(root);
}

TEST(ParameterValue, LeadingZerosAreDecimalAsInYaml12) {
  const ParameterOptions none{};
  EXPECT_EQ(std::get<int64_t>(parse_parameter("010", ParameterType::kInteger, none, "c")), 10);
  EXPECT_EQ(std::get<double>(parse_parameter("010", ParameterType::kDouble, none, "c")), 10.0);
  EXPECT_EQ(std::get<int64_t>(parse_parameter("0o10", ParameterType::kInteger, none, "c")), 8);
  EXPECT_EQ(std::get<std::vector<int64_t>>(
                parse_parameter("[010, 0x10]", ParameterType::kIntegerArray, none, "c")),
            (std::vector<int64_t>{10, 16}));
}

TEST(ParameterValue, YamlRoundTrip) {
  for (const ParameterValue& v : std::vector<ParameterValue>{
           true, int64_t{-4}, 2.5, std::string("a: b"), std::vector<double>{1.0, 2.5},
           std::vector<int64_t>{3, 4}, std::vector<std::string>{"x", "y z"}}) {
    const ParameterValue back = parse_parameter(to_yaml(v), type_of(v), {}, "ctx");
    EXPECT_EQ(back, v) << to_yaml(v);
  }
  EXPECT_EQ(to_yaml(2.0), "2.0");  // stays a double when read back
}

}  // namespace
}  // namespace harc
