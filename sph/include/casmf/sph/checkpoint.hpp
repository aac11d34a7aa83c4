// Checkpoint files for long SPH runs (docs/checkpoints.md): named records of raw little-endian
// IEEE doubles and integers behind a JSON header, closed by an FNV-1a 64 checksum. The file
// stores the bits of every value, so a restart from it can reproduce the uninterrupted run bit
// for bit; making the time loop deterministic at a given thread count is the loop's job.
//
// Writing:
//   CheckpointWriter w(nlohmann::json{{"scene", name}, {"step", step}});
//   w.add("t", t);            // double scalar: the exact time, not the header's JSON copy
//   w.add("T", particles.T);  // std::vector<double>
//   w.write(dir + "/" + checkpoint_name(t));
// Reading:
//   CheckpointReader r(path);  // throws casmf::InputError on a bad, truncated or corrupt file
//   r.get("T", T, n_particles);
#pragma once
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

#include <nlohmann/json.hpp>

namespace casmf::sph {

// The first 8 bytes of every checkpoint, and the format version this build writes and reads.
inline constexpr char kCheckpointMagic[8] = {'C', 'A', 'S', 'M', 'F', 'C', 'K', 'P'};
inline constexpr std::uint32_t kCheckpointFormatVersion = 1;

// The type tag stored with each record (one byte in the file; the values are part of the format).
enum class CheckpointType : std::uint8_t {
  f64 = 1,         // std::vector<double>
  u8 = 2,          // std::vector<std::uint8_t>
  i32 = 3,         // std::vector<std::int32_t>
  i64 = 4,         // std::vector<std::int64_t>
  scalar_f64 = 5,  // double
  scalar_i64 = 6,  // std::int64_t
  string = 7,      // std::string (raw bytes; the count is the byte length)
};

// Collects named records and writes them in one go. Record names are unique and kept in the
// order they were added. add() copies the values into the writer's buffer, so the caller may
// change its vectors afterwards. Integer scalars go through add(name, std::int64_t{n}): a plain
// int or std::size_t is ambiguous on purpose, so that no value silently changes type.
class CheckpointWriter {
 public:
  CheckpointWriter() = default;
  explicit CheckpointWriter(nlohmann::json header) : header_(std::move(header)) {}

  // The header: scene name, scene file sha256, thread count, simulated time, step count... It
  // describes the run; values needed bit-exactly on restart belong in records.
  nlohmann::json& header() { return header_; }
  const nlohmann::json& header() const { return header_; }

  // Each add() throws std::invalid_argument if `name` was already added or is empty.
  void add(std::string name, const std::vector<double>& values);
  void add(std::string name, const std::vector<std::uint8_t>& values);
  void add(std::string name, const std::vector<std::int32_t>& values);
  void add(std::string name, const std::vector<std::int64_t>& values);
  void add(std::string name, double value);
  void add(std::string name, std::int64_t value);
  void add(std::string name, std::string value);
  void add(std::string name, const char* value) { add(std::move(name), std::string(value)); }

  bool has(const std::string& name) const { return names_.count(name) != 0; }
  std::size_t size() const { return names_.size(); }

  // Writes the file atomically: to `path + ".tmp"`, then renamed over `path`, so `path` is
  // either the previous file or the complete new one. Throws std::runtime_error naming the path
  // when the temporary cannot be created or written, or the rename fails (the temporary is then
  // removed); throws on a big-endian host. The writer keeps its records and may write again.
  void write(const std::string& path) const;

 private:
  void append_record(std::string name, CheckpointType type, std::uint64_t count, const void* data,
                     std::size_t bytes);

  nlohmann::json header_ = nlohmann::json::object();
  std::string records_;  // the encoded records, in order
  std::unordered_map<std::string, std::size_t> names_;
};

// Reads a whole checkpoint and validates it on construction: magic, format version, record
// structure (truncation), and the checksum. Every failure is a casmf::InputError whose message
// names the file and what is wrong. The reader keeps the file's bytes; get() copies out of them.
class CheckpointReader {
 public:
  static constexpr std::size_t kAnyCount = std::numeric_limits<std::size_t>::max();

  explicit CheckpointReader(std::string path);

  const std::string& path() const { return path_; }
  const nlohmann::json& header() const { return header_; }
  std::uint32_t format_version() const { return version_; }

  bool has(const std::string& name) const { return index_.count(name) != 0; }
  std::vector<std::string> names() const;  // in file order
  // The record's element count (bytes for a string, 1 for a scalar); InputError if missing.
  std::size_t count(const std::string& name) const;
  CheckpointType type(const std::string& name) const;

  // Copy a record out. InputError (key = the record name) when the record is missing, has
  // another type, or, with `expected` given, another element count, e.g.
  // "run.ckpt: T: expected 1000 values of double, found 999 of double".
  void get(const std::string& name, std::vector<double>& out,
           std::size_t expected = kAnyCount) const;
  void get(const std::string& name, std::vector<std::uint8_t>& out,
           std::size_t expected = kAnyCount) const;
  void get(const std::string& name, std::vector<std::int32_t>& out,
           std::size_t expected = kAnyCount) const;
  void get(const std::string& name, std::vector<std::int64_t>& out,
           std::size_t expected = kAnyCount) const;
  void get(const std::string& name, double& out) const;
  void get(const std::string& name, std::int64_t& out) const;
  void get(const std::string& name, std::string& out) const;

 private:
  struct Record {
    std::string name;
    CheckpointType type;
    std::uint64_t count;
    std::size_t offset;  // of the raw values in bytes_
  };
  const Record& find(const std::string& name) const;
  const Record& expect(const std::string& name, CheckpointType type, std::size_t expected) const;

  std::string path_;
  std::string bytes_;
  std::uint32_t version_ = 0;
  nlohmann::json header_;
  std::vector<Record> records_;
  std::unordered_map<std::string, std::size_t> index_;
};

// The file name of the checkpoint at simulated time t_s: "checkpoint_" + the time in seconds,
// zero-padded to 10 integer digits with 6 decimals (microseconds), + "s.ckpt", e.g.
// checkpoint_0000000123.400000s.ckpt for t = 123.4 s. The fixed width makes the names of one run
// sort by time as plain strings (ls, std::sort). std::invalid_argument unless
// 0 <= t_s < 1e10 s (about 317 years) and finite.
std::string checkpoint_name(double t_s);

// FNV-1a 64 of `n` bytes, continuing from `h` (start with the offset basis, the default).
std::uint64_t fnv1a64(const void* data, std::size_t n, std::uint64_t h = 14695981039346656037ull);

}  // namespace casmf::sph
