#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "grainflow/core/input_error.hpp"
#include "grainflow/sweep/results_database.hpp"

using namespace grainflow;

namespace {
std::string temp_db(const char* name) {
  const std::string p = testing::TempDir() + "/" + name;
  std::remove(p.c_str());
  return p;
}
std::string slurp(const std::string& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

TEST(ResultsDatabase, ConcurrentWritersLoseNoRecord) {
  const std::string path = temp_db("concurrent.json");
  std::vector<std::thread> writers;
  for (int w = 0; w < 4; ++w)
    writers.emplace_back([&, w] {
      ResultsDatabase db(path);  // each writer opens the file on its own
      for (int k = 0; k < 15; ++k) {
        const std::string key = std::to_string(w * 100 + k);  // (GCC 12 misreads "w" + to_string: -Wrestrict)
        db.put(key, {{"status", "completed"}, {"k", k}});
      }
    });
  for (auto& t : writers) t.join();
  const nlohmann::json db = ResultsDatabase(path).read();
  EXPECT_EQ(db["records"].size(), 60u);
  EXPECT_EQ(db["schema"], kDatabaseSchema);
}

TEST(ResultsDatabase, CorruptFileIsRefusedAndLeftUntouched) {
  const std::string path = temp_db("corrupt.json");
  std::ofstream(path) << "{\"schema\": \"grainflow.db/1\", \"records\": {\"a\": ";  // truncated
  const std::string before = slurp(path);
  try {
    ResultsDatabase db(path);
    FAIL() << "a truncated database was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("left untouched"), std::string::npos) << e.what();
  }
  EXPECT_EQ(slurp(path), before);
}

TEST(ResultsDatabase, MergeKeepsCompletedRecordsAndDuplicatesNothing) {
  const std::string a = temp_db("merge_a.json"), b = temp_db("merge_b.json");
  ResultsDatabase da(a), dbb(b);
  da.put("x", {{"status", "completed"}, {"v", 1}});
  dbb.put("x", {{"status", "failed"}});
  dbb.put("y", {{"status", "completed"}, {"v", 2}});
  EXPECT_EQ(da.merge_from(dbb.read()), 1u);
  EXPECT_EQ(da.merge_from(dbb.read()), 0u);  // twice: nothing new
  const nlohmann::json m = da.read();
  EXPECT_EQ(m["records"].size(), 2u);
  EXPECT_EQ(m["records"]["x"]["v"], 1);
}

TEST(ResultsDatabase, MergeReplacesFailedByCompletedNeverTheReverse) {
  const std::string a = temp_db("merge_fc_a.json"), b = temp_db("merge_fc_b.json"), c = temp_db("merge_fc_c.json");
  ResultsDatabase dest(a), done(b), failed(c);
  dest.put("x", {{"status", "failed"}, {"error", "blew up"}});
  done.put("x", {{"status", "completed"}, {"v", 1}});
  failed.put("x", {{"status", "failed"}, {"error", "again"}});
  failed.put("z", {{"status", "failed"}, {"error", "z failed"}});
  EXPECT_EQ(dest.merge_from(done.read()), 1u);
  EXPECT_EQ(dest.merge_from(failed.read()), 1u);  // only z: a failure is recorded, x stays completed
  const nlohmann::json m = dest.read();
  EXPECT_EQ(m["records"]["x"]["status"], "completed");
  EXPECT_EQ(m["records"]["z"]["status"], "failed");
}

TEST(ResultsDatabase, ReadingNeedsNoWriteAccessAndAMissingFileIsEmpty) {
  const nlohmann::json none = read_database(testing::TempDir() + "/no-such-db.json");
  EXPECT_EQ(none["schema"], kDatabaseSchema);
  EXPECT_TRUE(none["records"].empty());
  const std::string path = temp_db("readonly.json");
  ResultsDatabase(path).put("k", {{"status", "completed"}});
  EXPECT_TRUE(holds_completed(read_database(path)["records"], "k"));
  EXPECT_FALSE(holds_completed(read_database(path)["records"], "other"));
}

TEST(ResultsDatabase, UnwritablePathIsRefusedUpFront) {
  EXPECT_THROW(ResultsDatabase("/proc/no-such-dir/db.json"), InputError);
}

TEST(ResultsDatabase, ReadExistingRefusesMissingDirectoryEmptyAndForeignFilesNamingPathAndReason) {
  const std::string dir = testing::TempDir() + "/read_existing";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir + "/sub");
  std::ofstream(dir + "/empty.json") << "  \n";
  std::ofstream(dir + "/other.json") << R"({"schema": "grainflow.run/1", "records": {}})";
  std::ofstream(dir + "/schema_number.json") << R"({"schema": 1, "records": {}})";
  std::ofstream(dir + "/text.json") << "hello";
  std::ofstream(dir + "/good.json") << R"({"schema": "grainflow.db/1", "records": {"k": {"status": "completed"}}})";
  auto error_of = [](const std::string& path) {
    try {
      read_existing_database(path, "DB");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error_of(dir + "/missing.json"), "DB: " + dir + "/missing.json does not exist (no database there)");
  EXPECT_EQ(error_of(dir + "/sub"), "DB: " + dir + "/sub is a directory, not a database file");
  EXPECT_EQ(error_of(dir + "/empty.json"), "DB: " + dir + "/empty.json is empty, not a grainflow.db/1 database");
  EXPECT_EQ(error_of("/dev/null"), "DB: /dev/null is empty, not a grainflow.db/1 database");
  for (const char* f : {"/other.json", "/schema_number.json", "/text.json"})
    EXPECT_NE(error_of(dir + f).find(dir + f + " is not a grainflow.db/1 database"), std::string::npos)
        << error_of(dir + f);
  EXPECT_EQ(read_existing_database(dir + "/good.json", "DB")["records"].size(), 1u);
  // nothing was made beside the files read (no lock, no directory)
  EXPECT_FALSE(std::filesystem::exists(dir + "/missing.json.lock"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/good.json.lock"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/missing.json"));
}
