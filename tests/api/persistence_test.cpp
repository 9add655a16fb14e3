// Saving and loading both learners through the public API: round trips that continue bit for
// bit, and every kind of bad model data (truncated, corrupted, newer, foreign, missing) rejected
// with fido::ModelError and a message that names the source and the problem.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <span>
#include <stdexcept>
#include <string>
#include <system_error>
#include <type_traits>
#include <vector>

#include "fido/control_system.h"
#include "fido/discrete_q_learner.h"
#include "fido/errors.h"
#include "fido/learner.h"
#include "fido/rng.h"
#include "persist/model_format.h"

#include "support/drive.h"
#include "support/learners.h"
#include "support/run_isolated.h"
#include "support/temp_dir.h"

namespace {
#if defined(FIDO_TEST_CAN_FORK)
using fido::testing::run_isolated;
#endif
using fido::testing::drive;
using fido::testing::expect_same_trace;
using fido::testing::kStateDims;
using fido::testing::LearnerTraits;
using fido::testing::TempDir;
using fido::testing::Trace;

namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;

// ------------------------------------------------------------------------------------------------
// Helpers

// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320), written out here so that the test does
// not trust the implementation it checks.
constexpr std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[i] = c;
  }
  return table;
}
constexpr std::array<std::uint32_t, 256> kCrcTable = make_crc_table();

std::uint32_t crc32_ieee(std::span<const std::uint8_t> data) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::uint8_t byte : data) c = kCrcTable[(c ^ byte) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

TEST(Crc32, MatchesTheStandardCheckValue) {
  const std::string check = "123456789";  // the catalogue's check input for CRC-32/ISO-HDLC
  EXPECT_EQ(crc32_ieee(std::span<const std::uint8_t>(
                reinterpret_cast<const std::uint8_t*>(check.data()), check.size())),
            0xCBF43926u);
}

std::uint32_t read_u32(const Bytes& b, std::size_t at) {
  return static_cast<std::uint32_t>(b[at]) | static_cast<std::uint32_t>(b[at + 1]) << 8 |
         static_cast<std::uint32_t>(b[at + 2]) << 16 | static_cast<std::uint32_t>(b[at + 3]) << 24;
}

void write_u32(Bytes& b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i)
    b[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
}

// Recomputes the CRC-32 trailer (model_format.h: the last 4 bytes cover every byte before them).
void fix_checksum(Bytes& b) {
  write_u32(b, b.size() - 4, crc32_ieee(std::span<const std::uint8_t>(b.data(), b.size() - 4)));
}

Bytes with_version(Bytes b, std::uint32_t version) {
  write_u32(b, 8, version);  // model_format.h: u32 format version at offset 8
  fix_checksum(b);
  return b;
}

void write_file(const fs::path& file, const Bytes& bytes) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  ASSERT_TRUE(out.good()) << "cannot write " << file;
}

Bytes read_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void expect_same_stats(const fido::LearnerStats& a, const fido::LearnerStats& b) {
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a.uncertainty),
            std::bit_cast<std::uint64_t>(b.uncertainty));
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a.temperature),
            std::bit_cast<std::uint64_t>(b.temperature));
  EXPECT_EQ(a.hidden_neurons, b.hidden_neurons);
  EXPECT_EQ(a.wires, b.wires);
  EXPECT_EQ(a.actions, b.actions);
  EXPECT_EQ(a.replay_size, b.replay_size);
  EXPECT_EQ(a.rewards, b.rewards);
  EXPECT_EQ(a.architecture_changes, b.architecture_changes);
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Runs `load`, which must throw fido::ModelError (nothing else, and not succeed). Returns the
// message, or "" after recording a failure.
template <class F>
std::string model_error_of(F load, const std::string& what) {
  try {
    load();
    ADD_FAILURE() << what << ": loaded without an error";
  } catch (const fido::ModelError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << what << ": threw something other than fido::ModelError: " << e.what();
  } catch (...) {
    ADD_FAILURE() << what << ": threw something that is not a std::exception";
  }
  return "";
}

bool names_a_problem(const std::string& message) {
  for (const char* hint :
       {"truncated", "corrupted", "checksum", "magic", "version", "unexpected bytes"}) {
    if (contains(message, hint)) return true;
  }
  return false;
}

// ------------------------------------------------------------------------------------------------
// The two learners, for the typed tests

// What the persistence tests need on top of support/learners.h: a config whose learner, after
// 120 rewards, has wrapped its replay ring (and, for the ControlSystem, taken two architecture
// steps), and the other learner, whose model each must refuse.
template <class L>
struct Kind;

template <>
struct Kind<fido::ControlSystem> {
  using Other = fido::DiscreteQLearner;
  static fido::ControlSystemConfig config(std::uint64_t seed) {
    fido::ControlSystemConfig c = LearnerTraits<fido::ControlSystem>::config(seed);
    c.replay_capacity = 100;       // smaller than the training run, so the ring buffer has wrapped
    c.architecture_interval = 50;  // two architecture-search steps in the 120 training rewards
    return c;
  }
};

template <>
struct Kind<fido::DiscreteQLearner> {
  using Other = fido::ControlSystem;
  static fido::DiscreteQLearnerConfig config(std::uint64_t seed) {
    fido::DiscreteQLearnerConfig c = LearnerTraits<fido::DiscreteQLearner>::config(seed);
    c.replay_capacity = 100;
    return c;
  }
};

template <>
struct Kind<fido::KernelQLearner> {
  using Other = fido::ControlSystem;
  static fido::KernelQLearnerConfig config(std::uint64_t seed) {
    fido::KernelQLearnerConfig c = LearnerTraits<fido::KernelQLearner>::config(seed);
    c.memory_capacity = 100;  // smaller than the training run: points have left the factor
    c.change_window = 0;      // the random rewards of drive() would trip the change detector
    return c;
  }
};

template <class L>
L make(std::uint64_t seed = 5) {
  return L(Kind<L>::config(seed));
}

// 120 rewards: past two architecture-search steps and a wrapped replay ring. The kernel learner's
// last 24 are 6 late rewards over credit groups of 4 (learn_credited), so that its file holds
// noise scales, weights and groups the E-step has moved.
template <class L>
L trained(std::uint64_t seed = 5) {
  L learner = make<L>(seed);
  constexpr bool kernel = std::is_same_v<L, fido::KernelQLearner>;
  drive(learner, kStateDims, 1000 + seed, kernel ? 96 : 120);
  if constexpr (kernel) {
    fido::Rng world(2000 + seed);
    const auto draw = [&] {
      std::vector<double> v(kStateDims);
      for (double& x : v) x = world.uniform(-1.0, 1.0);
      return v;
    };
    const std::vector<double> lo = learner.config().action_min, hi = learner.config().action_max;
    for (int g = 0; g < 6; ++g) {
      std::vector<std::vector<double>> states, actions, nexts;
      for (int j = 0; j < 4; ++j) {
        states.push_back(draw());
        std::vector<double> a(lo.size());
        for (std::size_t d = 0; d < a.size(); ++d) a[d] = world.uniform(lo[d], hi[d]);
        actions.push_back(a);
        nexts.push_back(draw());
      }
      std::vector<fido::CreditedTransition> group;
      for (int j = 0; j < 4; ++j) group.push_back({states[j], actions[j], nexts[j], j == 0 ? 0.1 : 0.3});
      learner.learn_credited(group, world.uniform(-1.0, 1.0));
    }
  }
  return learner;
}

template <class L>
class Persistence : public ::testing::Test {};

TYPED_TEST_SUITE(Persistence, fido::testing::AllLearners, fido::testing::LearnerNames);

// ------------------------------------------------------------------------------------------------
// Round trips

TYPED_TEST(Persistence, TrainingReallyHappenedBeforeSaving) {
  // Guards the round-trip tests below: they are only meaningful on a learner with history.
  const TypeParam l = trained<TypeParam>();
  EXPECT_EQ(l.stats().rewards, 120u);
  EXPECT_EQ(l.stats().replay_size, 100u);
  EXPECT_NE(l.to_bytes(), make<TypeParam>().to_bytes());
}

TYPED_TEST(Persistence, BytesRoundTripContinuesBitIdentically) {
  TypeParam original = trained<TypeParam>();
  const Bytes bytes = original.to_bytes();
  TypeParam loaded = TypeParam::from_bytes(bytes);
  EXPECT_EQ(loaded.to_bytes(), bytes);
  expect_same_stats(loaded.stats(), original.stats());
  expect_same_trace(drive(original, kStateDims, 77, 100), drive(loaded, kStateDims, 77, 100));
  EXPECT_EQ(loaded.to_bytes(), original.to_bytes());
}

TYPED_TEST(Persistence, FileRoundTripContinuesBitIdentically) {
  TempDir dir;
  TypeParam original = trained<TypeParam>();
  const fs::path file = dir / "model.fido";
  original.save(file);
  EXPECT_EQ(read_file(file), original.to_bytes()) << "the file holds exactly to_bytes()";
  TypeParam loaded = TypeParam::load(file);
  expect_same_stats(loaded.stats(), original.stats());
  expect_same_trace(drive(original, kStateDims, 78, 100), drive(loaded, kStateDims, 78, 100));
}

TYPED_TEST(Persistence, RoundTripWithAnActionPending) {
  TempDir dir;
  TypeParam original = trained<TypeParam>();
  const std::vector<double> chosen = original.choose_action({0.25, -0.5});
  const fs::path file = dir / "pending.fido";
  original.save(file);
  TypeParam from_file = TypeParam::load(file);
  TypeParam from_bytes = TypeParam::from_bytes(original.to_bytes());
  // The loaded copies remember the pending action: reward() is accepted and does the same.
  original.reward(0.75, {0.1, 0.2});
  from_file.reward(0.75, {0.1, 0.2});
  from_bytes.reward(0.75, {0.1, 0.2});
  EXPECT_EQ(from_file.to_bytes(), original.to_bytes());
  EXPECT_EQ(from_bytes.to_bytes(), original.to_bytes());
  EXPECT_EQ(from_file.stats().rewards, 121u);
  const Trace expected = drive(original, kStateDims, 79, 100);
  expect_same_trace(drive(from_file, kStateDims, 79, 100), expected);
  expect_same_trace(drive(from_bytes, kStateDims, 79, 100), expected);
  EXPECT_FALSE(chosen.empty());
}

TYPED_TEST(Persistence, RoundTripWithNoActionPendingStillRejectsReward) {
  TypeParam original = trained<TypeParam>();
  TypeParam loaded = TypeParam::from_bytes(original.to_bytes());
  EXPECT_THROW(loaded.reward(0.5, {0.0, 0.0}), std::invalid_argument);
}

TYPED_TEST(Persistence, FreshLearnerRoundTrips) {
  TypeParam original = make<TypeParam>(9);
  TypeParam loaded = TypeParam::from_bytes(original.to_bytes());
  EXPECT_EQ(loaded.to_bytes(), original.to_bytes());
  EXPECT_THROW(loaded.reward(0.5, {0.0, 0.0}), std::invalid_argument);
  expect_same_trace(drive(original, kStateDims, 80, 60), drive(loaded, kStateDims, 80, 60));
}

TYPED_TEST(Persistence, LoadedLearnerResetsLikeTheOriginal) {
  TypeParam original = trained<TypeParam>();
  TypeParam loaded = TypeParam::from_bytes(original.to_bytes());
  original.reset();
  loaded.reset();
  EXPECT_EQ(loaded.to_bytes(), original.to_bytes());
  EXPECT_EQ(loaded.to_bytes(), make<TypeParam>().to_bytes());
}

// ------------------------------------------------------------------------------------------------
// Truncated data

TYPED_TEST(Persistence, TruncatedBytesAreRejected) {
  const Bytes bytes = trained<TypeParam>().to_bytes();
  const std::size_t n = bytes.size();
  ASSERT_GT(n, 1000u);
  for (std::size_t cut :
       {std::size_t{0}, std::size_t{1}, std::size_t{7}, std::size_t{8}, std::size_t{12},
        std::size_t{16}, std::size_t{23}, std::size_t{24}, std::size_t{27}, std::size_t{28},
        std::size_t{29}, std::size_t{100}, n / 3, n / 2, n - 100, n - 5, n - 4, n - 3, n - 1}) {
    const std::span<const std::uint8_t> prefix(bytes.data(), cut);
    const std::string m =
        model_error_of([&] { TypeParam::from_bytes(prefix); }, "cut at " + std::to_string(cut));
    EXPECT_TRUE(m.starts_with("<memory>")) << "cut at " << cut << ": " << m;
    EXPECT_TRUE(contains(m, "truncated")) << "cut at " << cut << ": " << m;
  }
}

TYPED_TEST(Persistence, TruncatedFileIsRejected) {
  TempDir dir;
  const Bytes bytes = trained<TypeParam>().to_bytes();
  const fs::path file = dir / "cut.fido";
  for (std::size_t cut : {std::size_t{0}, std::size_t{24}, bytes.size() / 2, bytes.size() - 1}) {
    write_file(file, Bytes(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(cut)));
    const std::string m =
        model_error_of([&] { TypeParam::load(file); }, "file cut at " + std::to_string(cut));
    EXPECT_TRUE(contains(m, "cut.fido")) << m;
    EXPECT_TRUE(m.starts_with(file.string())) << m;
    EXPECT_TRUE(contains(m, "truncated")) << "cut at " << cut << ": " << m;
  }
}

TYPED_TEST(Persistence, TrailingGarbageIsRejected) {
  Bytes bytes = trained<TypeParam>().to_bytes();
  bytes.push_back(0);
  const std::string m = model_error_of([&] { TypeParam::from_bytes(bytes); }, "one extra byte");
  EXPECT_TRUE(m.starts_with("<memory>")) << m;
}

// ------------------------------------------------------------------------------------------------
// Corrupted data

// Every position with every bit flipped, and single bits at a spread of positions.
TYPED_TEST(Persistence, AnySingleFlippedByteIsRejected) {
  Bytes bytes = trained<TypeParam>().to_bytes();
  int failures = 0;
  const auto check = [&](std::size_t i, std::uint8_t mask) {
    bytes[i] ^= mask;
    const std::string where = "byte " + std::to_string(i) + " of " + std::to_string(bytes.size()) +
                              " ^ " + std::to_string(mask);
    const std::string m = model_error_of([&] { TypeParam::from_bytes(bytes); }, where);
    bytes[i] ^= mask;
    if (m.rfind("<memory>", 0) != 0 || !names_a_problem(m)) {
      ++failures;
      ADD_FAILURE() << where << ": message \"" << m << "\" lacks the source or the problem";
    }
  };
  for (std::size_t i = 0; i < bytes.size() && failures < 5; ++i) check(i, 0xFF);
  for (std::size_t i = 0; i < bytes.size() && failures < 5; i += 5) {
    check(i, static_cast<std::uint8_t>(1u << (i % 8)));
  }
  for (std::size_t i = 0; i < 32; ++i) check(i, 0x01);  // the whole header, and then some
  for (std::size_t i = bytes.size() - 4; i < bytes.size(); ++i) check(i, 0x80);  // the trailer
}

TYPED_TEST(Persistence, FlippedByteInAFileIsRejectedNamingTheFile) {
  TempDir dir;
  const Bytes good = trained<TypeParam>().to_bytes();
  const fs::path file = dir / "flipped.fido";
  for (std::size_t i : {std::size_t{0}, std::size_t{9}, std::size_t{13}, std::size_t{17},
                        std::size_t{30}, good.size() / 2, good.size() - 10, good.size() - 1}) {
    Bytes bad = good;
    bad[i] ^= 0x5A;
    write_file(file, bad);
    const std::string m =
        model_error_of([&] { TypeParam::load(file); }, "flipped byte " + std::to_string(i));
    EXPECT_TRUE(m.starts_with(file.string())) << m;
    EXPECT_TRUE(names_a_problem(m)) << m;
  }
  // A payload byte flipped is caught by the checksum in particular.
  Bytes bad = good;
  bad[good.size() / 2] ^= 0x01;
  write_file(file, bad);
  const std::string m = model_error_of([&] { TypeParam::load(file); }, "payload byte");
  EXPECT_TRUE(contains(m, "checksum") || contains(m, "corrupted")) << m;
}

TYPED_TEST(Persistence, OurChecksumAgreesWithTheTrailer) {
  // Guards the tests that rewrite the trailer: they must produce a valid checksum.
  Bytes bytes = trained<TypeParam>().to_bytes();
  const std::uint32_t stored = read_u32(bytes, bytes.size() - 4);
  EXPECT_EQ(crc32_ieee(std::span<const std::uint8_t>(bytes.data(), bytes.size() - 4)), stored);
  EXPECT_EQ(read_u32(bytes, 8), fido::persist::kFormatVersion) << "format version";
  const Bytes same = with_version(bytes, fido::persist::kFormatVersion);
  EXPECT_EQ(same, bytes);
  EXPECT_NO_THROW(TypeParam::from_bytes(same));
}

// Flips payload bytes and then repairs the checksum, as a buggy writer or a malicious file would:
// the reader must reject it with ModelError or load a learner that works, never crash or throw
// anything else. Every byte of the first KiB (config, RNG, network), then every 7th: coprime to
// the 8-byte fields, so every byte position within them is hit.
TYPED_TEST(Persistence, PayloadEditsWithAValidChecksumNeverCrash) {
  Bytes bytes = trained<TypeParam>().to_bytes();
  const std::vector<double> probe = {0.3, -0.6};
  std::size_t loaded = 0, rejected = 0;
  for (std::size_t i = 24; i + 4 < bytes.size(); i += i < 24 + 1024 ? 1 : 7) {
    const std::uint8_t original = bytes[i];
    bytes[i] ^= 0xFF;
    fix_checksum(bytes);
    try {
      const TypeParam l = TypeParam::from_bytes(bytes);
      ++loaded;
      const std::vector<double> a = l.best_action(probe);
      ASSERT_TRUE(LearnerTraits<TypeParam>::valid_action(l, a)) << "byte " << i << ": bad greedy action";
    } catch (const fido::ModelError& e) {
      ++rejected;
      ASSERT_EQ(std::string(e.what()).rfind("<memory>", 0), 0u) << e.what();
    } catch (const std::exception& e) {
      FAIL() << "byte " << i << ": threw something other than fido::ModelError: " << e.what();
    }
    bytes[i] = original;
  }
  fix_checksum(bytes);
  EXPECT_GT(rejected, 0u);
  EXPECT_GT(loaded, 0u);  // most of a model is weights and replay data: any value is a value
}

#if defined(FIDO_TEST_CAN_FORK)
// The same edits in the config at the front of the payload, and then the loaded learner is used.
// A config whose checksum is valid but that asks for absurd work per call (say 2^56 network steps,
// candidates or replays) must be rejected at load: what loads must answer promptly and without
// throwing (a few milliseconds here; the limit is 1 s). Each use runs in a child process, so that a
// hang fails the test instead of the run.
TYPED_TEST(Persistence, ConfigEditsWithAValidChecksumLoadAUsableLearnerOrNone) {
  Bytes bytes = trained<TypeParam>().to_bytes();
  const std::size_t end = std::min<std::size_t>(24 + 512, bytes.size() - 4);  // covers the config
  int problems = 0;
  for (std::size_t i = 24; i < end && problems < 3; ++i) {
    const std::uint8_t original = bytes[i];
    bytes[i] ^= 0xFF;
    fix_checksum(bytes);
    try {
      TypeParam l = TypeParam::from_bytes(bytes);
      const std::string problem = run_isolated(
          [&l]() -> std::string {
            l.choose_action({0.1, 0.2});
            (void)l.best_action({0.1, 0.2});
            l.reward(0.5, {0.2, 0.1});
            return "";
          },
          1);
      if (!problem.empty()) {
        ++problems;
        ADD_FAILURE() << "payload byte " << i - 24 << " (file byte " << i
                      << ") flipped: the model loads, then using it " << problem;
      }
    } catch (const fido::ModelError&) {
    }
    bytes[i] = original;
  }
}
#endif

// ------------------------------------------------------------------------------------------------
// Newer version, other kind, missing file, directory

TYPED_TEST(Persistence, NewerVersionIsRejected) {
  const Bytes good = trained<TypeParam>().to_bytes();
  const std::uint32_t next = fido::persist::kFormatVersion + 1;
  for (std::uint32_t v : {next, 17u, 0xFFFFFFFFu}) {
    const Bytes newer = with_version(good, v);
    const std::string m =
        model_error_of([&] { TypeParam::from_bytes(newer); }, "version " + std::to_string(v));
    EXPECT_TRUE(m.starts_with("<memory>")) << m;
    EXPECT_TRUE(contains(m, "newer")) << m;
    EXPECT_TRUE(contains(m, std::to_string(v))) << "the message gives the version: " << m;
  }
  TempDir dir;
  const fs::path file = dir / "from_the_future.fido";
  write_file(file, with_version(good, next));
  const std::string m = model_error_of([&] { TypeParam::load(file); }, "newer file");
  EXPECT_TRUE(m.starts_with(file.string())) << m;
  EXPECT_TRUE(contains(m, "newer")) << m;
}

TYPED_TEST(Persistence, VersionZeroIsRejected) {
  const Bytes zero = with_version(trained<TypeParam>().to_bytes(), 0);
  const std::string m = model_error_of([&] { TypeParam::from_bytes(zero); }, "version 0");
  EXPECT_TRUE(contains(m, "version")) << m;
}

TYPED_TEST(Persistence, TheOtherLearnersModelIsRejected) {
  using Other = typename Kind<TypeParam>::Other;
  const Bytes foreign = trained<Other>().to_bytes();
  const std::string m = model_error_of([&] { TypeParam::from_bytes(foreign); }, "other kind");
  EXPECT_TRUE(m.starts_with("<memory>")) << m;
  EXPECT_TRUE(contains(m, LearnerTraits<Other>::kName))
      << "the message says what the data holds: " << m;

  TempDir dir;
  const fs::path file = dir / "other.fido";
  trained<Other>().save(file);
  const std::string f = model_error_of([&] { TypeParam::load(file); }, "other kind file");
  EXPECT_TRUE(f.starts_with(file.string())) << f;
  EXPECT_TRUE(contains(f, LearnerTraits<Other>::kName)) << f;
}

TYPED_TEST(Persistence, NotAModelIsRejected) {
  TempDir dir;
  const fs::path file = dir / "notes.txt";
  std::string text = "These are not the weights you are looking for.\n";
  for (int i = 0; i < 5; ++i) text += text;
  write_file(file, Bytes(text.begin(), text.end()));
  const std::string m = model_error_of([&] { TypeParam::load(file); }, "text file");
  EXPECT_TRUE(m.starts_with(file.string())) << m;
  EXPECT_TRUE(contains(m, "magic") || contains(m, "not a Fido model")) << m;
}

TYPED_TEST(Persistence, MissingFileIsRejected) {
  TempDir dir;
  const fs::path file = dir / "no_such_model.fido";
  const std::string m = model_error_of([&] { TypeParam::load(file); }, "missing file");
  EXPECT_TRUE(m.starts_with(file.string())) << m;
  EXPECT_TRUE(contains(m, "open") || contains(m, "No such file")) << "says what failed: " << m;
}

TYPED_TEST(Persistence, DirectoryIsRejected) {
  TempDir dir;
  const fs::path sub = dir / "a_folder.fido";
  fs::create_directory(sub);
  const std::string m = model_error_of([&] { TypeParam::load(sub); }, "directory");
  EXPECT_TRUE(m.starts_with(sub.string())) << m;
  EXPECT_GT(m.size(), sub.string().size() + 2) << "says what failed: " << m;
  const std::string top = model_error_of([&] { TypeParam::load(dir.path()); }, "temp directory");
  EXPECT_TRUE(top.starts_with(dir.path().string())) << top;
}

// ------------------------------------------------------------------------------------------------
// save()

TYPED_TEST(Persistence, SaveLeavesOnlyTheModelFile) {
  TempDir dir;
  const TypeParam l = trained<TypeParam>();  // save() works on a const learner
  l.save(dir / "model.fido");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"model.fido"});
  l.save(dir / "model.fido");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"model.fido"});
}

TYPED_TEST(Persistence, SaveReplacesAnExistingModel) {
  TempDir dir;
  const fs::path file = dir / "model.fido";
  const TypeParam first = trained<TypeParam>(5);
  const TypeParam second = trained<TypeParam>(6);
  ASSERT_NE(first.to_bytes(), second.to_bytes());
  first.save(file);
  second.save(file);
  EXPECT_EQ(read_file(file), second.to_bytes());
  EXPECT_EQ(TypeParam::load(file).to_bytes(), second.to_bytes());
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"model.fido"});

  // A longer old file is replaced, not overwritten in place (no stale tail).
  Bytes junk = first.to_bytes();
  junk.resize(junk.size() * 3, 0xAB);
  write_file(file, junk);
  second.save(file);
  EXPECT_EQ(read_file(file), second.to_bytes());
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"model.fido"});
}

TYPED_TEST(Persistence, SaveIntoAMissingDirectoryThrows) {
  TempDir dir;
  const fs::path file = dir / "no_such_folder" / "model.fido";
  const TypeParam l = make<TypeParam>();
  try {
    l.save(file);
    ADD_FAILURE() << "saved into a folder that does not exist";
  } catch (const fido::ModelError& e) {
    EXPECT_TRUE(contains(e.what(), "model.fido")) << e.what();
    EXPECT_TRUE(contains(e.what(), "no_such_folder")) << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw something other than fido::ModelError: " << e.what();
  }
  EXPECT_TRUE(dir.entries().empty());
  EXPECT_FALSE(fs::exists(dir / "no_such_folder"));
}

TYPED_TEST(Persistence, SaveOntoADirectoryThrowsAndKeepsIt) {
  TempDir dir;
  const fs::path target = dir / "taken";
  fs::create_directory(target);
  const TypeParam l = make<TypeParam>();
  const std::string m = model_error_of([&] { l.save(target); }, "save onto a directory");
  EXPECT_TRUE(contains(m, "taken")) << m;
  EXPECT_TRUE(fs::is_directory(target));
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"taken"}) << "a temp file was left behind";
}

}  // namespace
