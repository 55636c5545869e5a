#include "grainflow/sweep/results_database.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "grainflow/core/input_error.hpp"
#include "grainflow/sim/state_io.hpp"

namespace grainflow {

namespace {

// an exclusive advisory lock held for the life of the object
class FileLock {
 public:
  explicit FileLock(const std::string& path) {
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT, 0644);
    if (fd_ < 0) throw InputError("--db", "cannot create lock " + path + ": " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX) != 0) {
      ::close(fd_);
      throw InputError("--db", "cannot lock " + path + ": " + std::strerror(errno));
    }
  }
  ~FileLock() {
    ::flock(fd_, LOCK_UN);
    ::close(fd_);
  }
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

 private:
  int fd_ = -1;
};

nlohmann::json empty_database() { return {{"schema", kDatabaseSchema}, {"records", nlohmann::json::object()}}; }

nlohmann::json read_unlocked(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    if (errno == ENOENT) return empty_database();
    throw InputError("--db", "cannot read " + path + ": " + std::strerror(errno));
  }
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  if (text.empty()) return empty_database();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError("--db", path + " is not a valid database (" + e.what() +
                                 "); it was left untouched: move it aside to start a new one, or repair it and "
                                 "merge it back with `grainflow db merge`");
  }
  if (!j.is_object() || j.value("schema", "") != kDatabaseSchema || !j.contains("records") || !j["records"].is_object())
    throw InputError("--db", path + " is not a " + std::string(kDatabaseSchema) +
                                 " database; it was left untouched: give another --db path");
  return j;
}

}  // namespace

nlohmann::json read_database(const std::string& path) { return read_unlocked(path); }

nlohmann::json read_existing_database(const std::string& path, const std::string& field) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) throw InputError(field, path + " does not exist (no database there)");
  if (fs::is_directory(st)) throw InputError(field, path + " is a directory, not a database file");
  std::ifstream in(path);
  if (!in) throw InputError(field, "cannot read " + path + ": " + std::strerror(errno));
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw InputError(field, path + " is empty, not a " + std::string(kDatabaseSchema) + " database");
  nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded())
    throw InputError(field, path + " is not a " + std::string(kDatabaseSchema) + " database (not valid JSON)");
  const bool is_db = j.is_object() && j.contains("schema") && j["schema"] == kDatabaseSchema && j.contains("records") &&
                     j["records"].is_object();
  if (!is_db)
    throw InputError(field, path + " is not a " + std::string(kDatabaseSchema) + " database (no \"schema\": \"" +
                                kDatabaseSchema + "\" with \"records\")");
  return j;
}

bool is_completed(const nlohmann::json& record) {
  return record.is_object() && record.value("status", "") == "completed";
}

bool holds_completed(const nlohmann::json& records, const std::string& key) {
  return records.contains(key) && is_completed(records[key]);
}

ResultsDatabase::ResultsDatabase(std::string path) : path_(std::move(path)) {
  const std::filesystem::path dir = std::filesystem::path(path_).parent_path();
  if (!dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
  }
  require_writable(path_, "--db");
  read();  // refuse a corrupt file before any work is done
}

nlohmann::json ResultsDatabase::read() const {
  FileLock lock(path_ + ".lock");
  return read_unlocked(path_);
}

void ResultsDatabase::put(const std::string& key, const nlohmann::json& record) {
  FileLock lock(path_ + ".lock");
  nlohmann::json db = read_unlocked(path_);
  db["records"][key] = record;
  write_file_atomically(path_, db.dump(1) + "\n", "--db");
}

std::size_t ResultsDatabase::merge_from(const nlohmann::json& other) {
  if (!other.is_object() || !other.contains("records") || !other["records"].is_object())
    throw InputError("db merge", "the source is not a grainflow database");
  FileLock lock(path_ + ".lock");
  nlohmann::json db = read_unlocked(path_);
  std::size_t taken = 0;
  for (auto it = other["records"].begin(); it != other["records"].end(); ++it) {
    auto& mine = db["records"];
    // a completed record is never replaced: a key is one run, whichever copy arrived first
    if (mine.contains(it.key()) && (is_completed(mine[it.key()]) || mine[it.key()] == it.value())) continue;
    mine[it.key()] = it.value();
    ++taken;
  }
  write_file_atomically(path_, db.dump(1) + "\n", "--db");
  return taken;
}

}  // namespace grainflow
