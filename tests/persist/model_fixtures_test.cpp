// Models saved by earlier builds load forever. tests/data/models/ holds model files of every
// format version, of both learners and several shapes, each written by the build that introduced
// that version (tests/persist/make_model_fixtures.cpp), with what that learner said when it was
// saved. Every fixture must load, report the same stats, give the same greedy actions, and go on
// learning: a pending action is rewarded, new rewards are taken, and the model saves and loads.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <ostream>
#include <set>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "fido/control_system.h"
#include "fido/discrete_q_learner.h"
#include "fido/kernel_q_learner.h"
#include "fido/errors.h"
#include "fido/learner.h"
#include "fido/rng.h"
#include "persist/learner_io.h"
#include "persist/model_format.h"
#include "scalar_tolerance.h"

namespace {

namespace fs = std::filesystem;

const fs::path kFixtures = fs::path(FIDO_TEST_DATA_DIR) / "models";

struct Probe {
  std::vector<double> state, greedy;
};

// One <learner>_v<version>_<shape>.fido and what its .expected file says.
struct Fixture {
  std::string name;  // the file's stem
  std::string kind;  // "control_system", "discrete_q_learner", ...
  std::uint32_t version = 0;
  fs::path model;
  std::map<std::string, std::string> fields;
  std::vector<Probe> probes;

  std::uint64_t number(const std::string& key) const {
    const auto it = fields.find(key);
    if (it == fields.end()) throw std::runtime_error(name + ".expected has no " + key);
    return std::stoull(it->second);
  }
  double real(const std::string& key) const {
    const auto it = fields.find(key);
    if (it == fields.end()) throw std::runtime_error(name + ".expected has no " + key);
    return std::strtod(it->second.c_str(), nullptr);
  }
};

void PrintTo(const Fixture& f, std::ostream* os) { *os << f.name; }

std::vector<double> parse_doubles(const std::string& text) {
  std::istringstream in(text);
  std::vector<double> values;
  for (std::string word; in >> word;) values.push_back(std::strtod(word.c_str(), nullptr));
  return values;
}

Fixture read_fixture(const fs::path& model) {
  Fixture f;
  f.model = model;
  f.name = model.stem().string();
  const std::size_t v = f.name.find("_v");
  if (v == std::string::npos) throw std::runtime_error(f.name + ": no _v<version> in the name");
  f.kind = f.name.substr(0, v);
  f.version = static_cast<std::uint32_t>(std::stoul(f.name.substr(v + 2)));
  std::ifstream in(fs::path(model).replace_extension(".expected"));
  if (!in) throw std::runtime_error(f.name + ": no .expected file beside it");
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    const std::size_t space = line.find(' ');
    const std::string key = line.substr(0, space), value = line.substr(space + 1);
    if (key == "probe") {
      const std::size_t arrow = value.find("->");
      f.probes.push_back({parse_doubles(value.substr(0, arrow)), parse_doubles(value.substr(arrow + 2))});
    } else {
      f.fields[key] = value;
    }
  }
  return f;
}

std::vector<Fixture> all_fixtures() {
  std::vector<Fixture> out;
  for (const auto& entry : fs::directory_iterator(kFixtures)) {
    if (entry.path().extension() == ".fido") out.push_back(read_fixture(entry.path()));
  }
  std::sort(out.begin(), out.end(), [](const Fixture& a, const Fixture& b) { return a.name < b.name; });
  return out;
}

// The greedy action a build gives for a fixture's probe. In a double build the same arithmetic
// gives the same bits; a CPU whose libm or SIMD rounds differently (README, "The benchmark") may
// move the last bits, so the bound is 1e-9 relative. A float build computes with the weights
// rounded to float: 2e-3 relative.
void expect_same_action(const std::vector<double>& got, const std::vector<double>& expected,
                        const std::string& where) {
  ASSERT_EQ(got.size(), expected.size()) << where;
  const double tolerance = fido::testing::by_scalar(1e-9, 2e-3);
  for (std::size_t d = 0; d < got.size(); ++d) {
    EXPECT_NEAR(got[d], expected[d], tolerance * std::max(1.0, std::abs(expected[d])))
        << where << ", action[" << d << "]";
  }
}

std::vector<double> random_state(fido::Rng& rng, std::size_t dims) {
  std::vector<double> s(dims);
  for (double& v : s) v = rng.uniform(-1.0, 1.0);
  return s;
}

std::vector<std::uint8_t> file_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

template <class L>
void check_fixture(const Fixture& f) {
  L l = L::load(f.model);
  // A fixture of today's version comes back byte for byte: a change to what is written must come
  // with a new version (archive.h). (A float build rounds the weights it loads, so it writes other
  // bytes.)
  if (f.version == fido::persist::kFormatVersion && !fido::testing::kFloatScalar) {
    EXPECT_EQ(l.to_bytes(), file_bytes(f.model))
        << f.name << ": today's build writes this model differently; raise kFormatVersion";
  }
  // An older fixture saves again as today's fixture of the same shape (the generator keeps every
  // shape and trains it alike in every version): nothing was lost or misread, and the fields added
  // since took their defaults.
  const fs::path today = kFixtures / (f.kind + "_v" + std::to_string(fido::persist::kFormatVersion) +
                                      f.name.substr(f.name.find('_', f.kind.size() + 2)) + ".fido");
  if (f.version < fido::persist::kFormatVersion) {
    ASSERT_TRUE(fs::exists(today)) << f.name << ": no fixture of today's version of this shape";
    if (!fido::testing::kFloatScalar) {
      EXPECT_EQ(l.to_bytes(), file_bytes(today)) << f.name << " saved again is not " << today.filename();
    }
  }
  const fido::LearnerStats s = l.stats();
  EXPECT_EQ(s.rewards, f.number("rewards"));
  EXPECT_EQ(s.replay_size, f.number("replay_size"));
  EXPECT_EQ(s.hidden_neurons, f.number("hidden_neurons"));
  EXPECT_EQ(s.wires, f.number("wires"));
  EXPECT_EQ(s.actions, f.number("actions"));
  EXPECT_EQ(s.architecture_changes, f.number("architecture_changes"));
  EXPECT_EQ(s.temperature, f.real("temperature"));
  ASSERT_FALSE(f.probes.empty());
  for (std::size_t i = 0; i < f.probes.size(); ++i) {
    expect_same_action(l.best_action(f.probes[i].state), f.probes[i].greedy,
                       f.name + ", probe " + std::to_string(i));
  }

  // It goes on learning: the pending action (if the file holds one) takes its reward, and new
  // rounds follow.
  const std::size_t dims = f.number("state_dims");
  const std::vector<double> next(dims, 0.25);
  if (f.number("pending") == 1) {
    EXPECT_NO_THROW(l.reward(0.5, next)) << f.name << ": the pending action was lost";
  } else {
    EXPECT_THROW(l.reward(0.5, next), std::invalid_argument) << f.name << ": a pending action appeared";
  }
  fido::Rng world(99);
  for (int i = 0; i < 30; ++i) {
    l.choose_action(random_state(world, dims));
    l.reward(world.uniform(-1.0, 1.0), random_state(world, dims));
  }
  EXPECT_EQ(l.stats().rewards, f.number("rewards") + f.number("pending") + 30);
  for (const Probe& p : f.probes) {
    for (double a : l.best_action(p.state)) EXPECT_TRUE(std::isfinite(a)) << f.name;
  }
  // What it saves now is in today's format, and loads again into the same learner.
  const std::vector<std::uint8_t> bytes = l.to_bytes();
  EXPECT_EQ(L::from_bytes(bytes).to_bytes(), bytes) << f.name;
}

class ModelFixture : public ::testing::TestWithParam<Fixture> {};

TEST_P(ModelFixture, LoadsActsAsSavedAndGoesOnLearning) {
  const Fixture& f = GetParam();
  ASSERT_GE(f.version, 1u);
  ASSERT_LE(f.version, fido::persist::kFormatVersion) << "a fixture from a newer format";
  EXPECT_EQ(f.number("format_version"), f.version);
  if (f.kind == "control_system") {
    check_fixture<fido::ControlSystem>(f);
  } else if (f.kind == "discrete_q_learner") {
    check_fixture<fido::DiscreteQLearner>(f);
  } else if (f.kind == "kernel_q_learner") {
    check_fixture<fido::KernelQLearner>(f);
  } else {
    FAIL() << f.name << ": no loader for the kind '" << f.kind << "'";
  }
}

INSTANTIATE_TEST_SUITE_P(TestsData, ModelFixture, ::testing::ValuesIn(all_fixtures()),
                         [](const ::testing::TestParamInfo<Fixture>& p) { return p.param.name; });

// Each format version keeps fixtures of each learner, from the version that learner first saved
// in: a version without them could not be tested forever.
TEST(ModelFixtures, EveryVersionOfEveryLearnerHasFixtures) {
  std::map<std::string, std::set<std::uint32_t>> versions;
  for (const Fixture& f : all_fixtures()) versions[f.kind].insert(f.version);
  EXPECT_TRUE(versions.count("control_system"));
  EXPECT_TRUE(versions.count("discrete_q_learner"));
  for (const auto& [kind, found] : versions) {
    for (std::uint32_t v = *found.begin(); v <= fido::persist::kFormatVersion; ++v) {
      EXPECT_TRUE(found.count(v)) << kind << " has no fixture of format version " << v
                                  << " (tests/persist/make_model_fixtures.cpp makes them)";
    }
  }
  EXPECT_EQ(*versions["control_system"].begin(), 1u);
  EXPECT_EQ(*versions["discrete_q_learner"].begin(), 1u);
  EXPECT_TRUE(versions.count("kernel_q_learner"));
  EXPECT_EQ(*versions["kernel_q_learner"].begin(), 2u);  // it first saved in version 2
}

// Format version 2 added the writer's name at the start of every payload: older files load with
// none (the default), newer ones name the build that wrote them.
TEST(ModelFixtures, VersionTwoAddedTheWritersName) {
  for (const Fixture& f : all_fixtures()) {
    const std::string writer = fido::persist::read_provenance(file_bytes(f.model), f.name).writer;
    if (f.version < 2) {
      EXPECT_EQ(writer, "") << f.name;
    } else {
      EXPECT_EQ(writer.rfind("fido ", 0), 0u) << f.name << ": '" << writer << "'";
    }
  }
  const std::vector<std::uint8_t> today = fido::ControlSystem(fido::ControlSystemConfig{
      .state_dims = 1, .action_min = {0.0}, .action_max = {1.0}}).to_bytes();
  EXPECT_EQ(fido::persist::read_provenance(today, "today").writer, fido::persist::writer_name());
  EXPECT_EQ(fido::persist::writer_name().rfind("fido ", 0), 0u);
}

// The writer's name is checked like every other field: bytes that are not printable text, or too
// many of them, make a corrupted model even under a valid checksum.
TEST(ModelFixtures, ACorruptedWritersNameIsRejected) {
  const std::vector<std::uint8_t> good = fido::ControlSystem(fido::ControlSystemConfig{
      .state_dims = 1, .action_min = {0.0}, .action_max = {1.0}}).to_bytes();
  constexpr std::size_t kName = fido::persist::kFrameHeaderBytes + 8;  // after the name's length
  const auto reseal = [](std::vector<std::uint8_t>& b) {
    const std::uint32_t crc = fido::persist::crc32(std::span(b.data(), b.size() - 4));
    for (int i = 0; i < 4; ++i) b[b.size() - 4 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  };
  for (std::uint8_t bad : {std::uint8_t{0x00}, std::uint8_t{0x0A}, std::uint8_t{0x7F}, std::uint8_t{0xC3}}) {
    std::vector<std::uint8_t> b = good;
    b[kName + 1] = bad;
    reseal(b);
    try {
      fido::ControlSystem::from_bytes(b);
      ADD_FAILURE() << "loaded a writer's name holding byte " << int{bad};
    } catch (const fido::ModelError& e) {
      EXPECT_NE(std::string(e.what()).find("writer"), std::string::npos) << e.what();
    }
  }
  // A name of 65 bytes: the length says so and the bytes are there (taken from what follows).
  std::vector<std::uint8_t> b = good;
  b[fido::persist::kFrameHeaderBytes] = 65;
  for (std::size_t i = kName; i < kName + 65; ++i) b[i] = 'x';
  reseal(b);
  EXPECT_THROW(fido::ControlSystem::from_bytes(b), fido::ModelError);
}

// The fixtures are what they claim: the version in the header is the one in the name.
TEST(ModelFixtures, HeadersCarryTheVersionInTheName) {
  for (const Fixture& f : all_fixtures()) {
    std::ifstream in(f.model, std::ios::binary);
    unsigned char header[12] = {};
    in.read(reinterpret_cast<char*>(header), sizeof header);
    const std::uint32_t version = header[8] | header[9] << 8 | header[10] << 16 |
                                  static_cast<std::uint32_t>(header[11]) << 24;
    EXPECT_EQ(version, f.version) << f.name;
  }
}

}  // namespace
