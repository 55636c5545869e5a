#pragma once
// One JSON database per sweep: {"schema": "grainflow.db/1", "records": {key: record}}, a record
// per run keyed by its full parameter set and seed. Every update takes an exclusive lock
// (flock on "<db>.lock"), re-reads the file, adds the record and writes it atomically
// (temporary file, fsync, rename): a crash at any moment leaves a valid database, and two
// processes writing the same database do not lose each other's records.
#include <nlohmann/json.hpp>
#include <string>

namespace grainflow {

inline constexpr const char* kDatabaseSchema = "grainflow.db/1";

class ResultsDatabase {
 public:
  explicit ResultsDatabase(std::string path);

  const std::string& path() const { return path_; }
  // the whole database as on disk now (an empty one if the file does not exist); a file that
  // is not a valid database is refused with a message saying how to recover, never overwritten
  nlohmann::json read() const;
  // add or replace the record under `key`, atomically and under the lock
  void put(const std::string& key, const nlohmann::json& record);
  // fold every record of `other` into this database; a completed record here is kept, so
  // merging twice or merging overlapping databases duplicates nothing. Returns records taken.
  std::size_t merge_from(const nlohmann::json& other);

 private:
  std::string path_;
};

// a database read without taking its lock or needing write access (writers replace the file
// atomically, so a reader sees one whole version); an empty one if the file does not exist
nlohmann::json read_database(const std::string& path);

// a database that must be there, for the commands that only read one (db list|show|merge's
// sources|export-csv|compare, fit): an InputError naming `field` and the path for a path that
// does not exist, a directory, an empty file, or a file that is not a grainflow.db/1 database.
// Read without its lock, so nothing is created beside it.
nlohmann::json read_existing_database(const std::string& path, const std::string& field);

// a record counts as done when its status is "completed"
bool is_completed(const nlohmann::json& record);
// whether a database's "records" hold a completed record under `key`
bool holds_completed(const nlohmann::json& records, const std::string& key);

}  // namespace grainflow
