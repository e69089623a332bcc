// Scene files (unknown keys refused, the file named in the error) and downloads written whole
// or not at all.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "artifact_file.h"
#include "scene_input.h"

namespace kerf::client {
namespace {

namespace fs = std::filesystem;

class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("kerf_client_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename());
    return names;
  }
  static std::string read(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
  }
  fs::path dir_;
};

TEST(SceneInput, ParsesProtobufJson) {
  const kerf::v1::Scene scene =
      parse_scene_json(R"({"seed": 3, "grains": {"count": 40, "grit": "F500"},
                           "wire": {"speed_m_per_s": 10, "pressure_pa": 1.0e5}})",
                       "s.json");
  EXPECT_EQ(scene.seed(), 3u);
  EXPECT_EQ(scene.grains().grit(), "F500");
  EXPECT_EQ(scene.wire().pressure_pa(), 1.0e5);
}

TEST(SceneInput, UnknownKeyNamesTheFileAndProtobufsMessage) {
  try {
    parse_scene_json(R"({"grains": {"cont": 3}})", "my_scene.json");
    FAIL();
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_EQ(message.rfind("my_scene.json: not a valid scene: ", 0), 0u) << message;
    EXPECT_NE(message.find("cont"), std::string::npos) << message;
  }
  EXPECT_THROW(parse_scene_json("{not json", "x.json"), InputError);
}

// A choice is read by its names alone, as kerf-sim reads it: not by the enum's number.
TEST(SceneInput, ChoicesByNameOnlyAndABadOneListsTheNames) {
  EXPECT_EQ(parse_scene_json(R"({"numerics": {"integrator": "gear5"}})", "s.json").numerics().integrator(),
            kerf::v1::Numerics::Integrator::gear5);
  for (const char* value : {"\"euler\"", "1"}) {
    try {
      parse_scene_json(std::string(R"({"numerics": {"integrator": )") + value + "}}", "my_scene.json");
      FAIL() << value;
    } catch (const InputError& error) {
      EXPECT_EQ(std::string(error.what()),
                std::string("my_scene.json: numerics.integrator = ") + (value[0] == '"' ? "'euler'" : "1") +
                    " is not known; allowed: velocity_verlet, gear5");
    }
  }
}

TEST_F(TempDir, SceneFileIsReadAndAMissingOneNamed) {
  const fs::path path = dir_ / "scene.json";
  std::ofstream(path) << R"({"run": {"sim_time_s": 1e-5}})";
  EXPECT_EQ(read_scene_file(path).run().sim_time_s(), 1e-5);
  try {
    read_scene_file((dir_ / "absent.json").string());
    FAIL();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("absent.json"), std::string::npos);
  }
}

kerf::v1::ArtifactChunk chunk(std::string data, std::int64_t offset, std::int64_t total) {
  kerf::v1::ArtifactChunk c;
  c.set_data(std::move(data));
  c.set_offset(offset);
  c.set_total_bytes(total);
  return c;
}

TEST(ChunkSequence, InOrderAndComplete) {
  ChunkSequence s;
  EXPECT_FALSE(s.add(chunk("abc", 0, 5)));
  EXPECT_FALSE(s.add(chunk("de", 3, 5)));
  EXPECT_FALSE(s.end());
  EXPECT_EQ(s.received(), 5);
}

TEST(ChunkSequence, RefusesGapsChangedTotalsOverrunsAndShortStreams) {
  ChunkSequence gap;
  gap.add(chunk("abc", 0, 9));
  EXPECT_EQ(gap.add(chunk("xyz", 4, 9)).value(), "chunk at offset 4 where 3 was expected");
  ChunkSequence total;
  total.add(chunk("abc", 0, 9));
  EXPECT_EQ(total.add(chunk("d", 3, 10)).value(), "total_bytes changed from 9 to 10");
  ChunkSequence over;
  EXPECT_EQ(over.add(chunk("abcd", 0, 3)).value(), "received 4 bytes, more than total_bytes 3");
  ChunkSequence short_stream;
  short_stream.add(chunk("ab", 0, 3));
  EXPECT_EQ(short_stream.end().value(), "the stream ended after 2 of 3 bytes");
  EXPECT_EQ(ChunkSequence().end().value(), "the server sent no data");
}

TEST_F(TempDir, CommittedFileAppearsWhole) {
  const fs::path target = dir_ / "run.h5";
  {
    AtomicFile file(target.string());
    EXPECT_EQ(fs::path(file.temp_path()).parent_path(), dir_);
    file.write("hello ");
    file.write("world");
    EXPECT_FALSE(fs::exists(target));
    file.commit();
  }
  EXPECT_EQ(read(target), "hello world");
  EXPECT_EQ(entries(), std::vector<std::string>{"run.h5"});
}

TEST_F(TempDir, UncommittedFileLeavesNothingAndKeepsTheOldTarget) {
  const fs::path target = dir_ / "run.h5";
  std::ofstream(target) << "old";
  {
    AtomicFile file(target.string());
    file.write("partial");
  }
  EXPECT_EQ(read(target), "old");
  EXPECT_EQ(entries(), std::vector<std::string>{"run.h5"});
}

TEST_F(TempDir, UnwritableDirectoryIsAFileError) {
  EXPECT_THROW(AtomicFile((dir_ / "no" / "such" / "dir.h5").string()), FileError);
}

}  // namespace
}  // namespace kerf::client
