// Controller plugins (docs/controllers.md): the example plugin examples/controllers/vimfc_example
// (built by this folder's CMakeLists into bin/../lib/hdrive/controllers, where the loader looks
// by default) runs the closed loop sample for sample as the built-in vimfc does with the same
// gains; the controller loader's refusals each name the file and what to do.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "hdrive/controller_loader/controller_loader.h"
#include "hdrive/control/controller_plugin.h"
#include "hdrive/sim/closed_loop.h"
#include "sample_bits.h"

namespace hdrive::sim {
namespace {

/// HDRIVE_CONTROLLER_PATH set (or unset) for one scope.
class ControllerPath {
 public:
  explicit ControllerPath(const char* value) {
    if (const char* old = std::getenv("HDRIVE_CONTROLLER_PATH")) old_ = old;
    if (value) {
      setenv("HDRIVE_CONTROLLER_PATH", value, 1);
    } else {
      unsetenv("HDRIVE_CONTROLLER_PATH");
    }
  }
  ControllerPath(const ControllerPath&) = delete;
  ControllerPath& operator=(const ControllerPath&) = delete;
  ~ControllerPath() {
    if (old_) {
      setenv("HDRIVE_CONTROLLER_PATH", old_->c_str(), 1);
    } else {
      unsetenv("HDRIVE_CONTROLLER_PATH");
    }
  }

 private:
  std::optional<std::string> old_;
};

nodes::SimulationConfig periodic(nodes::ControllerKind kind, const std::string& plugin = "", const std::string& config = "") {
  nodes::SimulationConfig c;
  c.experiment = "periodic";
  c.duration = 1.0;  // 2000 samples: the start's saturated transient and the approach to the circle
  c.controller = kind;
  c.controller_plugin = plugin;
  c.controller_config = config;
  return c;
}

/// Runs a and b side by side; the number of samples whose records differ in any bit (0: identical).
std::size_t differing_samples(const nodes::SimulationConfig& a, const nodes::SimulationConfig& b, bool expect_identical) {
  ClosedLoop la(a), lb(b);
  SampleRecord ra, rb;
  std::size_t k = 0, differ = 0;
  while (true) {
    const bool more_a = la.step(ra), more_b = lb.step(rb);
    EXPECT_EQ(more_a, more_b);
    if (!more_a || !more_b) break;
    if (expect_identical) {
      expect_same_bits(ra, rb, k);
      if (::testing::Test::HasFatalFailure()) return 1;
    } else {
      if (test::message_bits(ra.setpoint) != test::message_bits(rb.setpoint)) ++differ;
    }
    EXPECT_EQ(ra.supervisor.state, signals::SupervisorState::running) << "sample " << k;
    ++k;
  }
  EXPECT_EQ(k, 2000u);
  return differ;
}

std::string load_error(const std::string& name, const std::string& config = "") {
  try {
    (void)load_controller(name, ControllerContext{}, config);
  } catch (const ControllerLoadError& e) {
    return e.what();
  }
  ADD_FAILURE() << "plugin " << name << " loaded";
  return "";
}

TEST(ControllerPlugin, ExampleRunsSampleForSampleAsTheBuiltinVimfc) {
  const ControllerPath none(nullptr);  // found next to the executable: bin/../lib/hdrive/controllers
  differing_samples(periodic(nodes::ControllerKind::vimfc), periodic(nodes::ControllerKind::plugin, "vimfc_example"), true);
}

// The plugin's gains from its configuration act as the built-in's supervisor.k0, k1 set before
// the first sample; and they matter: the default gains give other set-points.
TEST(ControllerPlugin, ExampleGainsFromItsConfigurationActAsTheSupervisorGains) {
  const ControllerPath none(nullptr);
  nodes::SimulationConfig builtin = periodic(nodes::ControllerKind::vimfc);
  builtin.schedule = {tuning::parse_scheduled_set("0:supervisor.k0=60"), tuning::parse_scheduled_set("0:supervisor.k1=900")};
  const nodes::SimulationConfig plugin = periodic(nodes::ControllerKind::plugin, "vimfc_example", "{k0: 60, k1: 900}");
  differing_samples(builtin, plugin, true);
  EXPECT_GT(differing_samples(periodic(nodes::ControllerKind::vimfc), plugin, false), 1900u);
}

/// The index of the first sample at which a and b's set-points differ (nullopt: none).
std::optional<std::size_t> first_difference(const nodes::SimulationConfig& a, const nodes::SimulationConfig& b) {
  ClosedLoop la(a), lb(b);
  SampleRecord ra, rb;
  for (std::size_t k = 0; la.step(ra) && lb.step(rb); ++k) {
    if (test::message_bits(ra.setpoint) != test::message_bits(rb.setpoint)) return k;
  }
  return std::nullopt;
}

// Live tuning of a plugin's tunables (docs/controllers.md): --set-at K:supervisor.controller.k0=V
// acts as the built-in's supervisor.k0 at the same sample, sample for sample; before K nothing
// changed, and the set-point computed from sample K (for K+1, lead 1) is the first to differ.
TEST(ControllerPlugin, SetAtOfItsTunablesActsAsTheSupervisorGainsOfTheBuiltin) {
  const ControllerPath none(nullptr);
  nodes::SimulationConfig builtin = periodic(nodes::ControllerKind::vimfc);
  builtin.schedule = {tuning::parse_scheduled_set("1000:supervisor.k0=60"), tuning::parse_scheduled_set("1000:supervisor.k1=900")};
  nodes::SimulationConfig plugin = periodic(nodes::ControllerKind::plugin, "vimfc_example");
  plugin.schedule = {tuning::parse_scheduled_set("1000:supervisor.controller.k0=60"),
                     tuning::parse_scheduled_set("1000:supervisor.controller.k1=900")};
  differing_samples(builtin, plugin, true);
  EXPECT_EQ(first_difference(plugin, periodic(nodes::ControllerKind::plugin, "vimfc_example")), 1000u);
  // One gain alone, also from a configured start: {k0: 80, k1: 1600} then k0 = 60 at 1500.
  nodes::SimulationConfig b2 = periodic(nodes::ControllerKind::vimfc);
  b2.schedule = {tuning::parse_scheduled_set("0:supervisor.k0=80"), tuning::parse_scheduled_set("0:supervisor.k1=1600"),
                 tuning::parse_scheduled_set("1500:supervisor.k0=60")};
  nodes::SimulationConfig p2 = periodic(nodes::ControllerKind::plugin, "vimfc_example", "{k0: 80, k1: 1600}");
  p2.schedule = {tuning::parse_scheduled_set("1500:supervisor.controller.k0=60")};
  differing_samples(b2, p2, true);
}

// The change is logged as the built-in's are (the parameter_change rows of `hdrive simulate`):
// at its sample, old value the plugin's configured one, who `schedule`.
TEST(ControllerPlugin, ItsTunablesAreSupervisorParametersLoggedWhenChanged) {
  const ControllerPath none(nullptr);
  nodes::SimulationConfig c = periodic(nodes::ControllerKind::plugin, "vimfc_example", "{k0: 80}");
  c.schedule = {tuning::parse_scheduled_set("700:supervisor.controller.k0=60")};
  ClosedLoop loop(c);
  const nodes::SupervisorParams& p = loop.supervisor().param_table();
  ASSERT_EQ(p.size(), tuning::supervisor_param::count + 2);
  const tuning::ParamDecl& k0 = p.table().params[p.first_tunable()];
  const tuning::ParamDecl& k1 = p.table().params[p.first_tunable() + 1];
  EXPECT_EQ(k0.name, "controller.k0");
  EXPECT_EQ(k0.unit, "1/s");
  EXPECT_EQ(k0.min, 1.0);
  EXPECT_EQ(k0.max, 1000.0);
  EXPECT_EQ(k0.default_value, 100.0);
  EXPECT_EQ(k1.name, "controller.k1");
  EXPECT_EQ(loop.supervisor().params()[p.first_tunable()], 80.0);    // configured
  EXPECT_EQ(loop.supervisor().params()[p.first_tunable() + 1], 2500.0);  // default
  SampleRecord r;
  std::size_t rows = 0;
  for (std::uint64_t k = 0; loop.step(r); ++k) {
    for (const signals::ParameterChange& ch : loop.changes()) {
      ++rows;
      EXPECT_EQ(k, 700u);
      EXPECT_EQ(ch.sample, 700u);
      EXPECT_EQ(ch.service.view(), "supervisor");
      EXPECT_EQ(ch.name.view(), "controller.k0");
      EXPECT_EQ(ch.old_value, 80.0);
      EXPECT_EQ(ch.new_value, 60.0);
      EXPECT_EQ(ch.who.view(), "schedule");
    }
  }
  EXPECT_EQ(rows, 1u);
  EXPECT_EQ(loop.supervisor().params()[p.first_tunable()], 60.0);
}

// Under a plugin the supervisor's own k0, k1 (the built-in law's) are refused, naming the rule and
// the plugin's tunables; a plugin's tunable outside its bounds by out_of_bounds, before the run.
TEST(ControllerPlugin, ScheduleRefusesK0UnderAPluginAndItsTunablesOutsideTheirBounds) {
  const ControllerPath none(nullptr);
  auto refusal = [](const std::string& set) {
    nodes::SimulationConfig c = periodic(nodes::ControllerKind::plugin, "vimfc_example");
    c.schedule = {tuning::parse_scheduled_set(set)};
    try {
      nodes::validate_schedule(c);  // the deployment file's check; ClosedLoop prepares the same
      const ClosedLoop loop(c);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  std::string e = refusal("10:supervisor.k0=60");
  EXPECT_NE(e.find("refused (not_in_use): k0"), std::string::npos) << e;
  EXPECT_NE(e.find("controller.k0, controller.k1"), std::string::npos) << e;
  e = refusal("10:supervisor.controller.k0=0.5");
  EXPECT_NE(e.find("refused (out_of_bounds): controller.k0"), std::string::npos) << e;
  e = refusal("10:supervisor.controller.k0=nan");
  EXPECT_NE(e.find("refused (not_finite): controller.k0"), std::string::npos) << e;
  e = refusal("10:supervisor.controller.kp=1");
  EXPECT_NE(e.find("refused (unknown_name): controller.kp"), std::string::npos) << e;
  // The built-in law has no controller.* parameters.
  nodes::SimulationConfig b = periodic(nodes::ControllerKind::vimfc);
  b.schedule = {tuning::parse_scheduled_set("10:supervisor.controller.k0=60")};
  EXPECT_THROW(nodes::validate_schedule(b), std::invalid_argument);
}

TEST(ControllerPlugin, DeclaresItsTunablesAndSetTakesOnlyValuesWithinThem) {
  const ControllerPath none(nullptr);
  auto configured = load_controller("vimfc_example", ControllerContext{}, "k0: 60");
  auto tuned = load_controller("vimfc_example", ControllerContext{});
  Controller& c = tuned->controller();
  ASSERT_EQ(c.tunables().size(), 2u);
  EXPECT_STREQ(c.tunables()[0].name, "k0");
  EXPECT_STREQ(c.tunables()[1].name, "k1");
  EXPECT_EQ(c.setpoint_lead(), 1u);
  EXPECT_FALSE(c.set("k0", 0.5));     // below its min
  EXPECT_FALSE(c.set("k0", 1001.0));  // above its max
  EXPECT_FALSE(c.set("k0", NAN));
  EXPECT_FALSE(c.set("kp", 60.0));
  EXPECT_EQ(c.get("k0"), 100.0);
  EXPECT_TRUE(c.set("k0", 60.0));
  EXPECT_EQ(c.get("k0"), 60.0);
  EXPECT_EQ(configured->controller().get("k0"), 60.0);
  EXPECT_EQ(c.get("k1"), 2500.0);
  EXPECT_TRUE(std::isnan(c.get("kp")));
  // From the start on, the tuned and the configured controller compute the same.
  ControllerInput in;
  in.measured << 0.01, -0.02, 0.1, 0.0, 0.0, 0.0;
  in.reference.position = Vec2{0.05, 0.0};
  EXPECT_EQ(configured->controller().start(in), c.start(in));
  for (int k = 1; k < 5; ++k) {
    in.sample = static_cast<std::uint64_t>(k);
    const ControllerOutput a = configured->controller().step(in), b = c.step(in);
    EXPECT_EQ(a.acceleration, b.acceleration);
    EXPECT_NE(a.acceleration, Vec2::Zero());
    EXPECT_EQ(a.feed_forward.i_x, b.feed_forward.i_x);
  }
  in.measured(0) = NAN;
  EXPECT_EQ(c.step(in).status, ControlStatus::invalid_input);
}

TEST(ControllerPlugin, ChosenByName) {
  EXPECT_EQ(nodes::controller_choice("vimfc")->kind, nodes::ControllerKind::vimfc);
  EXPECT_EQ(nodes::controller_choice("ideal")->kind, nodes::ControllerKind::ideal);
  const auto p = nodes::controller_choice("plugin:vimfc_example");
  ASSERT_TRUE(p);
  EXPECT_EQ(p->kind, nodes::ControllerKind::plugin);
  EXPECT_EQ(p->plugin, "vimfc_example");
  EXPECT_FALSE(nodes::controller_choice("plugin:"));
  EXPECT_FALSE(nodes::controller_choice("plugin"));
  EXPECT_FALSE(nodes::controller_choice("vimfc_example"));
  EXPECT_EQ(controller_library_name("x"), "libhdrive_controller_x.so");
}

TEST(ControllerLoader, SearchesTheEnvironmentsDirectoriesThenTheExecutables) {
  const ControllerPath path("/tmp/a::/tmp/b:");
  const auto dirs = controller_search_path();
  ASSERT_EQ(dirs.size(), 3u);
  EXPECT_EQ(dirs[0], "/tmp/a");
  EXPECT_EQ(dirs[1], "/tmp/b");
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe");
  EXPECT_EQ(dirs[2], (exe.parent_path().parent_path() / "lib" / "hdrive" / "controllers").string());
}

TEST(ControllerLoader, NotFoundListsThePathsSearched) {
  const ControllerPath path("/nonexistent-a:/nonexistent-b");
  const std::string e = load_error("no_such_controller");
  EXPECT_NE(e.find("libhdrive_controller_no_such_controller.so not found"), std::string::npos) << e;
  for (const auto& d : controller_search_path()) EXPECT_NE(e.find("\n  " + d), std::string::npos) << e;
  EXPECT_NE(e.find("HDRIVE_CONTROLLER_PATH"), std::string::npos) << e;
  EXPECT_NE(load_error("../vimfc_example").find("is not a name"), std::string::npos);
}

TEST(ControllerLoader, RefusesAnotherAbiVersion) {
  const ControllerPath path(HDRIVE_CONTROLLER_FIXTURES);
  const std::string e = load_error("wrong_abi");
  EXPECT_NE(e.find(std::string(HDRIVE_CONTROLLER_FIXTURES) + "/libhdrive_controller_wrong_abi.so"), std::string::npos) << e;
  EXPECT_NE(e.find("ABI version 999, this hdrive needs " + std::to_string(kControllerAbiVersion)), std::string::npos) << e;
  EXPECT_NE(e.find("rebuild the plugin"), std::string::npos) << e;
}

TEST(ControllerLoader, NamesAMissingSymbol) {
  const ControllerPath path(HDRIVE_CONTROLLER_FIXTURES);
  const std::string e = load_error("no_create");
  EXPECT_NE(e.find("libhdrive_controller_no_create.so does not export hdrive_controller_create"), std::string::npos) << e;
  EXPECT_NE(e.find("HDRIVE_CONTROLLER_PLUGIN"), std::string::npos) << e;
}

TEST(ControllerLoader, RefusesAFileThatIsNoLibrary) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "hdrive_controller_garbage";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "libhdrive_controller_garbage.so") << "not an ELF file\n";
  const ControllerPath path(dir.c_str());
  const std::string e = load_error("garbage");
  EXPECT_NE(e.find((dir / "libhdrive_controller_garbage.so").string() + " cannot be loaded"), std::string::npos) << e;
}

TEST(ControllerLoader, PassesThePluginsRefusalOfItsConfiguration) {
  const ControllerPath none(nullptr);
  std::string e = load_error("vimfc_example", "{k0: -1}");
  EXPECT_NE(e.find("libhdrive_controller_vimfc_example.so refused its configuration: vimfc_example: k0 = -1 outside"),
            std::string::npos) << e;
  e = load_error("vimfc_example", "{kp: 1}");
  EXPECT_NE(e.find("unknown key 'kp'"), std::string::npos) << e;
}

// A plugin runs as vimfc does (the servo of a graph takes lead 1 from the deployment): the
// supervisor refuses a lead-0 plugin when it is built.
TEST(ControllerLoader, SupervisorRefusesAPluginWithLeadZero) {
  const ControllerPath path(HDRIVE_CONTROLLER_FIXTURES);
  try {
    const ClosedLoop loop(periodic(nodes::ControllerKind::plugin, "ideal_lead0"));
    ADD_FAILURE() << "a lead-0 plugin ran";
  } catch (const ControllerLoadError& e) {
    EXPECT_NE(std::string(e.what()).find("has set-point lead 0"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hdrive::sim
