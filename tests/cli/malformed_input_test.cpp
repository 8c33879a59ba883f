// Bad input through the program (issue 9 item 7): every case must exit 2,
// print one line "snakesim: error: FILE[:LINE]: KEY: what" naming where the
// problem is, and write nothing (the --out folder is never created).
// Duplicate keys and quoted numbers are tried in every section; encodings,
// tags, sizes and the --set / --grid values too.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "cli/cli_util.hpp"

namespace {

namespace fs = std::filesystem;


using namespace snakesim::clitest;  // runCli, slurp, quote, ... (cli_util.hpp)

struct Case {
  const char* label;
  std::string yaml;               // the scenario file
  std::vector<std::string> args;  // extra arguments (each quoted when run)
  std::string where;              // expected start after "snakesim: error: ", with FILE for the file
  std::string says;               // part of the explanation
  const char* command = "run";
};

// Sections that accept each kind of key, with the header that opens them.
const std::string kSea = "robot:\n  links: 4\n  actuators:\n    type: series_elastic\n";
const std::string kTerrain =
    "robot: {links: 4, plane: vertical}\nenvironment:\n  ground: {model: none}\n  terrain:\n";
const std::string kWater = "environment:\n  ground: {model: none}\n  water:\n";
const std::string kPedal =
    "robot: {links: 4, plane: vertical, actuators: {type: series_elastic}}\nenvironment: {ground: {model: none}, "
    "terrain: {}}\ngait:\n  type: pedal_wave\n";
const std::string kAdaptive =
    "robot: {links: 4, plane: vertical, actuators: {type: series_elastic}}\nenvironment: {ground: {model: none}, "
    "terrain: {}}\ngait: {type: pedal_wave}\ncontroller:\n  type: adaptive_pedal\n";
const std::string kCo =
    "model: control_oriented\nenvironment:\n  ground: {model: none}\n  water:\n";

std::vector<Case> cases() {
  std::vector<Case> c;
  // ---- the same key twice, in every section ---------------------------------------
  auto dup = [&](const char* label, const std::string& head, const std::string& key, const std::string& v1,
                 const std::string& v2, const std::string& path, const std::string& indent) {
    const int line = 1 + static_cast<int>(std::count(head.begin(), head.end(), '\n')) + 1;
    c.push_back({label, head + indent + key + ": " + v1 + "\n" + indent + key + ": " + v2 + "\n", {},
                 fmt::format("FILE:{}: {}: ", line, path), "duplicate key (first given on line"});
  };
  dup("dup top", "", "name", "a", "b", "name", "");
  dup("dup robot", "robot:\n", "links", "4", "5", "robot.links", "  ");
  dup("dup actuators", kSea, "gear", "100", "-5", "robot.actuators.gear", "    ");
  dup("dup environment", "environment:\n", "gravity", "9.8", "1", "environment.gravity", "  ");
  dup("dup ground", "environment:\n  ground:\n", "mu_t", "0.1", "0.2", "environment.ground.mu_t", "    ");
  dup("dup terrain", kTerrain, "ground_height", "0", "1", "environment.terrain.ground_height", "    ");
  dup("dup contact", kTerrain + "    contact:\n", "k", "1000", "-5", "environment.terrain.contact.k", "      ");
  dup("dup stair", kTerrain + "    stair:\n", "x0", "0.4", "0.5", "environment.terrain.stair.x0", "      ");
  dup("dup water", kWater, "c_t", "0.2", "0.3", "environment.water.c_t", "    ");
  dup("dup water geometry", kWater + "    geometry:\n", "a", "0.03", "0.04", "environment.water.geometry.a", "      ");
  dup("dup control-oriented water", kCo, "gait_scale", "0.07", "1", "environment.water.gait_scale", "    ");
  dup("dup gait", "gait:\n", "alpha", "0.4", "0.5", "gait.alpha", "  ");
  dup("dup pedal gait", kPedal, "A_p", "0.7", "0.8", "gait.A_p", "  ");
  dup("dup controller", "controller:\n", "kp", "10", "20", "controller.kp", "  ");
  dup("dup adaptive controller", kAdaptive, "k_c", "1", "2", "controller.k_c", "  ");
  dup("dup integrator", "integrator:\n", "dt", "1.0e-4", "1.0e-3", "integrator.dt", "  ");
  dup("dup initial", "initial:\n", "joints", "reference", "straight", "initial.joints", "  ");
  dup("dup run", "run:\n", "duration", "1", "2", "run.duration", "  ");
  dup("dup output", "output:\n", "rate", "10", "20", "output.rate", "  ");

  // ---- a quoted number, in every section ------------------------------------------
  auto quoted = [&](const char* label, const std::string& head, const std::string& body, const std::string& path) {
    const int line = 1 + static_cast<int>(std::count(head.begin(), head.end(), '\n'));
    c.push_back({label, head + body, {}, fmt::format("FILE:{}: {}: ", line, path), "the quoted text"});
  };
  quoted("quoted links", "robot:\n", "  links: \"6\"\n", "robot.links");
  quoted("quoted mass", "robot:\n", "  link_mass: '0.1'\n", "robot.link_mass");
  quoted("quoted gear", kSea, "    gear: \"100\"\n", "robot.actuators.gear");
  quoted("quoted gravity", "environment:\n", "  gravity: \"9.81\"\n", "environment.gravity");
  quoted("quoted mu_t", "environment:\n  ground:\n", "    mu_t: \"0.1\"\n", "environment.ground.mu_t");
  quoted("quoted isotropic", "environment:\n  ground:\n", "    isotropic: \"0.3\"\n", "environment.ground.isotropic");
  quoted("quoted contact k", kTerrain + "    contact:\n", "      k: \"350\"\n", "environment.terrain.contact.k");
  quoted("quoted contact mu", kTerrain + "    contact:\n", "      mu: \"0.4\"\n", "environment.terrain.contact.mu");
  quoted("quoted stair height", kTerrain + "    stair:\n", "      height: \"0.06\"\n",
         "environment.terrain.stair.height");
  quoted("quoted water c_n", kWater, "    c_n: \"4.2\"\n", "environment.water.c_n");
  quoted("quoted gait_scale", kCo, "    gait_scale: \"1\"\n", "environment.water.gait_scale");
  quoted("quoted alpha", "gait:\n", "  alpha: \"0.5\"\n", "gait.alpha");
  quoted("quoted pedal omega", kPedal, "  omega: \"3.14\"\n", "gait.omega");
  quoted("quoted kp", "controller:\n", "  kp: \"20\"\n", "controller.kp");
  quoted("quoted k_c", kAdaptive, "  k_c: \"10.1\"\n", "controller.k_c");
  quoted("quoted dt", "integrator:\n", "  dt: \"1e-4\"\n", "integrator.dt");
  quoted("quoted duration", "run:\n", "  duration: \"1\"\n", "run.duration");
  quoted("quoted rate", "output:\n", "  rate: \"10\"\n", "output.rate");
  c.push_back({"quoted current entry", kWater + "    current: [\"0.1\", 0]\n", {},
               "FILE:4: environment.water.current[0]: ", "the quoted text"});
  c.push_back({"quoted pose entry", "initial:\n  pose: [0, \"1\", 0]\n", {}, "FILE:2: initial.pose[1]: ",
               "the quoted text"});
  c.push_back({"quoted list entry", "robot:\n  links: 3\n  link_mass: [0.1, \"0.2\", 0.1]\n", {},
               "FILE:3: robot.link_mass[1]: ", "the quoted text"});
  c.push_back({"quoted bool", kWater + "    added_mass_current_term: \"true\"\n", {},
               "FILE:4: environment.water.added_mass_current_term: ", "expected true or false"});

  // ---- tags -----------------------------------------------------------------------
  c.push_back({"str tag on a number", "robot:\n  links: !!str 20\n", {}, "FILE:2: robot.links: ", "with the tag"});
  c.push_back({"custom tag on a number", "gait:\n  alpha: !meters 0.5\n", {}, "FILE:2: gait.alpha: ", "with the tag"});
  c.push_back({"custom tag on a choice", "gait:\n  type: !gait sinusoid\n", {}, "FILE:2: gait.type: ", "expected one of"});
  c.push_back({"tagged key", "robot:\n  !!str links: 4\n", {}, "FILE:2: robot: ", "plain names"});

  // ---- text and encodings -----------------------------------------------------------
  c.push_back({"invalid UTF-8 in the description", "name: x\ndescription: caf\xe9 noir\n", {}, "FILE:2: ",
               "not valid UTF-8"});
  c.push_back({"invalid UTF-8 in a comment", "# \xff\xfe\nname: x\n", {}, "FILE:1: ", "not valid UTF-8"});
  c.push_back({"cut-off UTF-8 at the end", "name: x\ndescription: \xc3", {}, "FILE:2: ", "not valid UTF-8"});
  c.push_back({"escape character in the description", "name: x\ndescription: \"red \\e[31m\"\n", {},
               "FILE:2: description: ", "control characters"});
  c.push_back({"escape character echoed in a message", "gait:\n  type: \"serp\\e[31m\"\n", {}, "FILE:2: gait.type: ",
               "serp\\x1b[31m"});
  c.push_back({"a line break echoed in a message", "gait:\n  type: \"a\\nb\"\n", {}, "FILE:2: gait.type: ",
               "unknown value 'a\\nb'"});
  c.push_back({"a 300-character name", "name: " + std::string(300, 'n') + "\n", {}, "FILE:1: name: ",
               "at most 100"});

  // yaml-cpp 0.7's LoadAll loops for ever on these (found by the fuzzer)
  c.push_back({"a lone comma", ",", {}, "FILE: ", "the scenario is empty"});
  c.push_back({"a comma line after a map", "name: x\n,\n", {}, "FILE:", "YAML"});
  c.push_back({"--set a lone comma", "name: x\n", {"--set", "gait.alpha=,"}, "--set: gait.alpha: ", "more than one YAML document"});

  // ---- sizes and ranges ---------------------------------------------------------------
  c.push_back({"too many links", "robot:\n  links: 100001\n", {}, "FILE:2: robot.links: ", "from 2 to 100000"});
  c.push_back({"per-joint list of the wrong length", kPedal + "  eta: [1, 2]\n", {}, "FILE:5: gait.eta: ",
               "expected 3 values"});
  c.push_back({"not finite", "run:\n  duration: .inf\n", {}, "FILE:2: run.duration: ", "expected a number"});
  c.push_back({"too large", "run:\n  duration: 1e400\n", {}, "FILE:2: run.duration: ", "finite"});
  c.push_back({"key of another actuator", kSea + "    gain: 3\n", {}, "FILE:5: robot.actuators.gain: ",
               "of actuators type 'series_elastic'"});
  c.push_back({"misspelt terrain key gets a hint", kTerrain + "    contact:\n      kk: 3\n", {},
               "FILE:6: environment.terrain.contact.kk: ", "did you mean 'k'?"});
  c.push_back({"misspelt water key gets a hint", kWater + "    c_tt: 3\n", {}, "FILE:4: environment.water.c_tt: ",
               "did you mean"});
  c.push_back({"unknown top-level model", "model: submarine\n", {}, "FILE:1: model: ", "unknown value 'submarine'"});

  // ---- joint limits (robot.joint_limit: a number, [lo, hi] or one pair per joint) -------------
  const std::string kLimits = "robot:\n  links: 4\n";
  c.push_back({"joint limit lo not below hi", kLimits + "  joint_limit: [0.5, -0.5]\n", {}, "FILE:3: robot.joint_limit: ",
               "lo must be below hi"});
  c.push_back({"joint limit pair of one joint reversed",
               kLimits + "  joint_limit:\n    - [-0.5, 0.5]\n    - [0.2, 0.2]\n    - [-1, 1]\n", {},
               "FILE:5: robot.joint_limit[1]: ", "lo must be below hi"});
  c.push_back({"joint limit list of the wrong length", kLimits + "  joint_limit: [[-0.5, 0.5], [-1, 1]]\n", {},
               "FILE:3: robot.joint_limit: ", "expected a pair [lo, hi] or 3 pairs"});
  c.push_back({"joint limit entry not a pair", kLimits + "  joint_limit:\n    - [-0.5, 0.5]\n    - 0.3\n    - [-1, 1]\n",
               {}, "FILE:5: robot.joint_limit[1]: ", "expected a pair [lo, hi]"});
  c.push_back({"joint limit bound not a number", kLimits + "  joint_limit: [-0.5, abc]\n", {},
               "FILE:3: robot.joint_limit[1]: ", "expected a number"});
  c.push_back({"joint limit negative", kLimits + "  joint_limit: -0.5\n", {}, "FILE:3: robot.joint_limit: ", "> 0"});
  c.push_back({"joint limit text", kLimits + "  joint_limit: wide\n", {}, "FILE:3: robot.joint_limit: ",
               "expected 'none', a number > 0"});
  c.push_back({"joint limit on the control-oriented model", kCo + "    gait_scale: 0.07\ngait: {type: sinusoid}\nrobot:\n  joint_limit: 0.5\n", {},
               "FILE:8: robot.joint_limit: ", "no joint end stops"});
  c.push_back({"--set joint limit reversed", "name: x\n", {"--set", "robot.joint_limit=[1, 0]"},
               "--set: robot.joint_limit: ", "lo must be below hi"});

  // ---- --set and --grid values ----------------------------------------------------------
  c.push_back({"--set with two documents", "name: x\n", {"--set", "gait.alpha=1\n---\n2"}, "--set: gait.alpha: ",
               "more than one YAML document"});
  c.push_back({"--set invalid UTF-8", "name: x\n", {"--set", "description=\xff"}, "--set: description: ",
               "not valid UTF-8"});
  c.push_back({"--set a bad key", "name: x\n", {"--set", "gait..alpha=1"}, "--set: gait..alpha: ",
               "dot-separated names"});
  c.push_back({"--set quoted number", "name: x\n", {"--set", "gait.alpha=\"0.5\""}, "--set: gait.alpha: ",
               "the quoted text"});
  c.push_back({"--set duplicate inside a map value", "name: x\n", {"--set", "gait={alpha: 1, alpha: 2}"},
               "--set: gait.alpha: ", "duplicate key"});
  c.push_back({"--set escape in a value", "name: x\n", {"--set", "integrator.method=rk\x1b"},
               "--set: integrator.method: ", "rk\\x1b"});
  c.push_back({"--grid value of the wrong type", "name: x\n", {"--grid", "gait.alpha=[0.1, abc]", "--out", "OUT"},
               "--grid: gait.alpha: ", "expected a number", "sweep"});
  c.push_back({"--grid bad range", "name: x\n", {"--grid", "gait.alpha=1:0:0", "--out", "OUT"}, "--grid: gait.alpha: ",
               "step", "sweep"});
  c.push_back({"--grid unknown key", "name: x\n", {"--grid", "gait.alfa=[1, 2]", "--out", "OUT"},
               "--grid: gait.alfa: ", "unknown key", "sweep"});
  return c;
}

TEST(MalformedInput, EveryCaseExits2WithOneLineNamingFileLineKeyAndWritesNothing) {
  const fs::path root = fs::path(SNAKESIM_TEST_TMP) / "malformed_input";
  fs::remove_all(root);
  fs::create_directories(root);
  const std::vector<Case> all = cases();
  EXPECT_GE(all.size(), 60u);
  int k = 0;
  for (const Case& c : all) {
    const fs::path dir = root / fmt::format("case_{:03d}", k++);
    fs::create_directories(dir);
    const fs::path file = dir / "bad.yaml";
    std::ofstream(file, std::ios::binary) << c.yaml;
    const fs::path out = dir / "out";
    std::string args = fmt::format("{} {}", c.command, quote(file.string()));
    bool has_out = false;
    for (const auto& a : c.args) {
      if (a == "OUT") {
        args += " " + quote(out.string());
        has_out = true;
      } else {
        args += " " + quote(a);
      }
    }
    if (!has_out && std::string(c.command) == "run") args += " --out " + quote(out.string());
    const std::string cmd = fmt::format("{} {} > {} 2> {} < /dev/null", quote(SNAKESIM_BINARY), args,
                                        quote((dir / "stdout").string()), quote((dir / "stderr").string()));
    const int status = std::system(cmd.c_str());
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    const std::string err = slurp(dir / "stderr");
    std::string where = c.where;
    if (where.rfind("FILE", 0) == 0) where = file.string() + where.substr(4);
    EXPECT_EQ(code, kExitBadInput) << c.label << ": " << err;
    EXPECT_EQ(err.rfind("snakesim: error: " + where, 0), 0u) << c.label << ": expected '" << where << "', got " << err;
    EXPECT_NE(err.find(c.says), std::string::npos) << c.label << ": " << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << c.label << ": one line: " << err;
    EXPECT_EQ(err.find('\x1b'), std::string::npos) << c.label << ": raw escape character";
    EXPECT_FALSE(fs::exists(out)) << c.label << ": wrote " << out;
  }
}

}  // namespace
