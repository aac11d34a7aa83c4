// Checkpoint files: the writer, the validating reader and the file names (docs/checkpoints.md).
#include "casmf/sph/checkpoint.hpp"

#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "casmf/io/input_error.hpp"

namespace fs = std::filesystem;

namespace casmf::sph {

namespace {

constexpr bool kLittleEndianHost = std::endian::native == std::endian::little;
constexpr std::size_t kChecksumBytes = 8;

std::size_t element_size(CheckpointType t) {
  switch (t) {
    case CheckpointType::f64:
    case CheckpointType::i64:
    case CheckpointType::scalar_f64:
    case CheckpointType::scalar_i64:
      return 8;
    case CheckpointType::i32:
      return 4;
    case CheckpointType::u8:
    case CheckpointType::string:
      return 1;
  }
  return 0;  // not a known tag
}

bool known_type(std::uint8_t tag) {
  return tag >= static_cast<std::uint8_t>(CheckpointType::f64) &&
         tag <= static_cast<std::uint8_t>(CheckpointType::string);
}

const char* element_name(CheckpointType t) {
  switch (t) {
    case CheckpointType::f64:
    case CheckpointType::scalar_f64:
      return "double";
    case CheckpointType::u8:
      return "uint8";
    case CheckpointType::i32:
      return "int32";
    case CheckpointType::i64:
    case CheckpointType::scalar_i64:
      return "int64";
    case CheckpointType::string:
      return "char";
  }
  return "?";
}

bool is_array(CheckpointType t) {
  return t == CheckpointType::f64 || t == CheckpointType::u8 || t == CheckpointType::i32 ||
         t == CheckpointType::i64;
}

// What a record holds, for messages: "12 values of uint8", "a double scalar", "a string of 5
// bytes".
std::string describe(CheckpointType t, std::uint64_t count) {
  if (is_array(t)) {
    return std::to_string(count) + (count == 1 ? " value of " : " values of ") + element_name(t);
  }
  if (t == CheckpointType::string) return "a string of " + std::to_string(count) + " bytes";
  return t == CheckpointType::scalar_i64 ? "an int64 scalar" : "a double scalar";
}

// What get() asked for: "1000 values of double", "an array of double", "an int64 scalar".
std::string describe_expected(CheckpointType t, std::size_t expected) {
  if (is_array(t)) {
    if (expected == CheckpointReader::kAnyCount)
      return std::string("an array of ") + element_name(t);
    return describe(t, expected);
  }
  if (t == CheckpointType::string) return "a string";
  return describe(t, 1);
}

// The format is little-endian; write() and the reader refuse on other hosts, so the native
// representation is the file's.
void put_u32(std::string& s, std::uint32_t v) {
  char b[4];
  std::memcpy(b, &v, 4);
  s.append(b, 4);
}

void put_u64(std::string& s, std::uint64_t v) {
  char b[8];
  std::memcpy(b, &v, 8);
  s.append(b, 8);
}

template <class T>
T load(const std::string& bytes, std::size_t pos) {
  T v;
  std::memcpy(&v, bytes.data() + pos, sizeof(T));
  return v;
}

template <class T>
void copy_out(const std::string& bytes, std::size_t offset, std::uint64_t count,
              std::vector<T>& out) {
  out.resize(static_cast<std::size_t>(count));
  if (count > 0) std::memcpy(out.data(), bytes.data() + offset, out.size() * sizeof(T));
}

}  // namespace

std::uint64_t fnv1a64(const void* data, std::size_t n, std::uint64_t h) {
  constexpr std::uint64_t kPrime = 1099511628211ull;
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= kPrime;
  }
  return h;
}

// ---------------------------------------------------------------------------------------------
// Writer

void CheckpointWriter::append_record(std::string name, CheckpointType type, std::uint64_t count,
                                     const void* data, std::size_t bytes) {
  if (name.empty()) throw std::invalid_argument("checkpoint record names must not be empty");
  if (name.size() > 0xffffffffu) throw std::invalid_argument("checkpoint record name too long");
  if (names_.count(name) != 0) {
    throw std::invalid_argument("checkpoint record '" + name + "' added twice");
  }
  put_u32(records_, static_cast<std::uint32_t>(name.size()));
  records_ += name;
  records_.push_back(static_cast<char>(type));
  put_u64(records_, count);
  if (bytes > 0) records_.append(static_cast<const char*>(data), bytes);
  const std::size_t index = names_.size();
  names_.emplace(std::move(name), index);
}

void CheckpointWriter::add(std::string name, const std::vector<double>& values) {
  append_record(std::move(name), CheckpointType::f64, values.size(), values.data(),
                values.size() * sizeof(double));
}

void CheckpointWriter::add(std::string name, const std::vector<std::uint8_t>& values) {
  append_record(std::move(name), CheckpointType::u8, values.size(), values.data(), values.size());
}

void CheckpointWriter::add(std::string name, const std::vector<std::int32_t>& values) {
  append_record(std::move(name), CheckpointType::i32, values.size(), values.data(),
                values.size() * sizeof(std::int32_t));
}

void CheckpointWriter::add(std::string name, const std::vector<std::int64_t>& values) {
  append_record(std::move(name), CheckpointType::i64, values.size(), values.data(),
                values.size() * sizeof(std::int64_t));
}

void CheckpointWriter::add(std::string name, double value) {
  append_record(std::move(name), CheckpointType::scalar_f64, 1, &value, sizeof(double));
}

void CheckpointWriter::add(std::string name, std::int64_t value) {
  append_record(std::move(name), CheckpointType::scalar_i64, 1, &value, sizeof(std::int64_t));
}

void CheckpointWriter::add(std::string name, std::string value) {
  append_record(std::move(name), CheckpointType::string, value.size(), value.data(), value.size());
}

void CheckpointWriter::write(const std::string& path) const {
  if constexpr (!kLittleEndianHost) {
    throw std::runtime_error(path +
                             ": cannot write a checkpoint on a big-endian host (the format is "
                             "little-endian and this build does not byte-swap)");
  }
  // Everything that can throw before the file is touched: the header's JSON text.
  std::string head(kCheckpointMagic, sizeof(kCheckpointMagic));
  put_u32(head, kCheckpointFormatVersion);
  const std::string header_text = header_.dump();
  put_u64(head, header_text.size());
  head += header_text;
  put_u64(head, names_.size());
  std::string tail;
  put_u64(tail, fnv1a64(records_.data(), records_.size(), fnv1a64(head.data(), head.size())));

  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) {
      throw std::runtime_error(path + ": cannot create the temporary checkpoint file " + tmp);
    }
    f.write(head.data(), static_cast<std::streamsize>(head.size()));
    f.write(records_.data(), static_cast<std::streamsize>(records_.size()));
    f.write(tail.data(), static_cast<std::streamsize>(tail.size()));
    f.close();
    if (!f) {
      std::error_code ignored;
      fs::remove(tmp, ignored);
      throw std::runtime_error(path + ": writing the checkpoint failed (temporary file " + tmp +
                               " removed)");
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw std::runtime_error(path + ": cannot rename the temporary checkpoint " + tmp +
                             " to it: " + ec.message());
  }
}

// ---------------------------------------------------------------------------------------------
// Reader

namespace {

std::string read_whole_file(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(path, "", "is a directory, not a checkpoint");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path, "", "cannot open the checkpoint");
  f.seekg(0, std::ios::end);
  const std::streamoff size = f.tellg();
  if (size < 0) throw InputError(path, "", "cannot read the checkpoint");
  f.seekg(0, std::ios::beg);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  if (size > 0) f.read(bytes.data(), size);
  if (!f) throw InputError(path, "", "reading the checkpoint failed");
  return bytes;
}

// Magic and version first: a file that is not a checkpoint, or of another format version,
// says so rather than failing the checksum.
void check_magic(const std::string& path, const std::string& bytes) {
  constexpr std::size_t kMagic = sizeof(kCheckpointMagic);
  const std::size_t size = bytes.size();
  if (size < kMagic) {
    if (size > 0 && std::memcmp(bytes.data(), kCheckpointMagic, size) == 0) {
      throw InputError(path, "",
                       "truncated in the magic (the file has " + std::to_string(size) + " bytes)");
    }
    if (size == 0) throw InputError(path, "", "empty file (truncated?), not a casmf checkpoint");
    throw InputError(path, "", "not a casmf checkpoint (bad magic)");
  }
  if (std::memcmp(bytes.data(), kCheckpointMagic, kMagic) != 0) {
    throw InputError(path, "", "not a casmf checkpoint (bad magic)");
  }
}

// A read position in the file's bytes with the two ways a structure can fail.
struct ByteCursor {
  const std::string& path;
  const std::string& bytes;
  std::size_t pos = sizeof(kCheckpointMagic);
  std::size_t size() const { return bytes.size(); }
  // Truncation: the structure asks for more bytes than the file has.
  void need(std::uint64_t n, const std::string& where) const {
    if (n > size() - pos) {
      throw InputError(path, "",
                       "truncated " + where + " (the file has " + std::to_string(size()) +
                           " bytes, " + std::to_string(size() - pos) + " left at offset " +
                           std::to_string(pos) + ", " + std::to_string(n) + " needed)");
    }
  }
  // A structure that is inconsistent without running out of bytes: corruption unless the
  // checksum over the whole file holds (then the writer is at fault, and the message says what).
  [[noreturn]] void inconsistent(const std::string& what) const {
    const std::size_t n = size();
    const bool sum_ok =
        n >= sizeof(kCheckpointMagic) + kChecksumBytes &&
        fnv1a64(bytes.data(), n - kChecksumBytes) == load<std::uint64_t>(bytes, n - 8);
    if (!sum_ok) throw InputError(path, "", "checksum mismatch, the file is corrupt");
    throw InputError(path, "", what);
  }
  template <class T>
  T take(std::uint64_t n_bytes, const std::string& where) {
    need(n_bytes, where);
    const T v = load<T>(bytes, pos);
    pos += sizeof(T);
    return v;
  }
};

struct RawRecord {
  std::string name;
  CheckpointType type;
  std::uint64_t count;
  std::size_t offset;
};

// Record i of n: its name, type and count, checked; the cursor moves past its values.
RawRecord read_record(ByteCursor& c, std::uint64_t i, std::uint64_t n_records) {
  const std::string ordinal = "#" + std::to_string(i + 1) + " of " + std::to_string(n_records);
  const std::uint32_t name_bytes =
      c.take<std::uint32_t>(4, "at record " + ordinal + ", in its name length");
  c.need(name_bytes, "at record " + ordinal + ", in its name");
  RawRecord r;
  r.name.assign(c.bytes.data() + c.pos, name_bytes);
  c.pos += name_bytes;
  const std::string quoted = "'" + r.name + "'";
  c.need(1 + 8, "at record " + quoted + ", in its type and count");
  const auto tag = static_cast<std::uint8_t>(c.bytes[c.pos]);
  c.pos += 1;
  r.count = c.take<std::uint64_t>(8, "at record " + quoted + ", in its type and count");
  if (r.name.empty()) c.inconsistent("record " + ordinal + " has an empty name");
  if (!known_type(tag)) {
    c.inconsistent("record " + quoted + " has an unknown type tag " + std::to_string(tag));
  }
  r.type = static_cast<CheckpointType>(tag);
  if ((r.type == CheckpointType::scalar_f64 || r.type == CheckpointType::scalar_i64) &&
      r.count != 1) {
    c.inconsistent("scalar record " + quoted + " has " + std::to_string(r.count) + " values");
  }
  const std::size_t esize = element_size(r.type), size = c.size(), pos = c.pos;
  if (r.count > (size - pos) / esize) {  // checked before r.count * esize can overflow
    throw InputError(c.path, "",
                     "truncated at record " + quoted + " (" + describe(r.type, r.count) +
                         "; only " + std::to_string(size - pos) + " bytes left at offset " +
                         std::to_string(pos) + " of " + std::to_string(size) + ")");
  }
  r.offset = pos;
  c.pos += static_cast<std::size_t>(r.count * esize);
  return r;
}

}  // namespace

CheckpointReader::CheckpointReader(std::string path) : path_(std::move(path)) {
  if constexpr (!kLittleEndianHost) {
    throw InputError(path_, "",
                     "cannot read a checkpoint on a big-endian host (the format is little-endian "
                     "and this build does not byte-swap)");
  }
  bytes_ = read_whole_file(path_);
  check_magic(path_, bytes_);
  ByteCursor c{path_, bytes_};
  version_ = c.take<std::uint32_t>(4, "in the format version");
  if (version_ != kCheckpointFormatVersion) {
    throw InputError(path_, "",
                     "checkpoint format version " + std::to_string(version_) +
                         ", this build reads version " + std::to_string(kCheckpointFormatVersion));
  }
  const std::uint64_t header_bytes = c.take<std::uint64_t>(8, "in the header length");
  c.need(header_bytes, "in the header");
  const std::size_t header_pos = c.pos;
  c.pos += static_cast<std::size_t>(header_bytes);

  const std::uint64_t n_records = c.take<std::uint64_t>(8, "in the record count");
  // Each record takes at least 13 bytes, so a count beyond that is not worth reserving for.
  if (n_records <= (c.size() - c.pos) / 13) records_.reserve(static_cast<std::size_t>(n_records));
  for (std::uint64_t i = 0; i < n_records; ++i) {
    RawRecord r = read_record(c, i, n_records);
    if (index_.count(r.name) != 0) c.inconsistent("record '" + r.name + "' appears twice");
    index_.emplace(r.name, records_.size());
    records_.push_back(Record{std::move(r.name), r.type, r.count, r.offset});
  }

  c.need(kChecksumBytes, "in the trailing checksum");
  const std::uint64_t stored = load<std::uint64_t>(bytes_, c.pos);
  const std::uint64_t computed = fnv1a64(bytes_.data(), c.pos);
  if (c.size() - c.pos != kChecksumBytes) {
    c.inconsistent(std::to_string(c.size() - c.pos - kChecksumBytes) +
                   " unexpected bytes after the checksum");
  }
  if (stored != computed) throw InputError(path_, "", "checksum mismatch, the file is corrupt");

  try {
    header_ = nlohmann::json::parse(bytes_.begin() + static_cast<std::ptrdiff_t>(header_pos),
                                    bytes_.begin() + static_cast<std::ptrdiff_t>(header_pos) +
                                        static_cast<std::ptrdiff_t>(header_bytes));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path_, "", std::string("the header is not valid JSON: ") + e.what());
  }
}

std::vector<std::string> CheckpointReader::names() const {
  std::vector<std::string> out;
  out.reserve(records_.size());
  for (const auto& r : records_) out.push_back(r.name);
  return out;
}

const CheckpointReader::Record& CheckpointReader::find(const std::string& name) const {
  const auto it = index_.find(name);
  if (it == index_.end()) {
    std::string list;
    constexpr std::size_t kListed = 20;
    for (std::size_t i = 0; i < records_.size() && i < kListed; ++i) {
      list += (i ? ", " : "") + records_[i].name;
    }
    if (records_.size() > kListed) list += ", ...";
    throw InputError(path_, name,
                     "no such record in the checkpoint (it has " +
                         (records_.empty() ? std::string("no records") : list) + ")");
  }
  return records_[it->second];
}

const CheckpointReader::Record& CheckpointReader::expect(const std::string& name,
                                                         CheckpointType type,
                                                         std::size_t expected) const {
  const Record& r = find(name);
  if (r.type != type || (expected != kAnyCount && r.count != expected)) {
    throw InputError(
        path_, name,
        "expected " + describe_expected(type, expected) + ", found " + describe(r.type, r.count));
  }
  return r;
}

std::size_t CheckpointReader::count(const std::string& name) const {
  return static_cast<std::size_t>(find(name).count);
}

CheckpointType CheckpointReader::type(const std::string& name) const {
  return find(name).type;
}

void CheckpointReader::get(const std::string& name, std::vector<double>& out,
                           std::size_t expected) const {
  const Record& r = expect(name, CheckpointType::f64, expected);
  copy_out(bytes_, r.offset, r.count, out);
}

void CheckpointReader::get(const std::string& name, std::vector<std::uint8_t>& out,
                           std::size_t expected) const {
  const Record& r = expect(name, CheckpointType::u8, expected);
  copy_out(bytes_, r.offset, r.count, out);
}

void CheckpointReader::get(const std::string& name, std::vector<std::int32_t>& out,
                           std::size_t expected) const {
  const Record& r = expect(name, CheckpointType::i32, expected);
  copy_out(bytes_, r.offset, r.count, out);
}

void CheckpointReader::get(const std::string& name, std::vector<std::int64_t>& out,
                           std::size_t expected) const {
  const Record& r = expect(name, CheckpointType::i64, expected);
  copy_out(bytes_, r.offset, r.count, out);
}

void CheckpointReader::get(const std::string& name, double& out) const {
  out = load<double>(bytes_, expect(name, CheckpointType::scalar_f64, kAnyCount).offset);
}

void CheckpointReader::get(const std::string& name, std::int64_t& out) const {
  out = load<std::int64_t>(bytes_, expect(name, CheckpointType::scalar_i64, kAnyCount).offset);
}

void CheckpointReader::get(const std::string& name, std::string& out) const {
  const Record& r = expect(name, CheckpointType::string, kAnyCount);
  out.assign(bytes_.data() + r.offset, static_cast<std::size_t>(r.count));
}

// ---------------------------------------------------------------------------------------------
// File names

std::string checkpoint_name(double t_s) {
  if (!std::isfinite(t_s) || t_s < 0.0 || t_s >= 1e10) {
    throw std::invalid_argument("checkpoint_name: the time must be finite and in [0, 1e10) s");
  }
  if (t_s == 0.0) t_s = 0.0;  // -0.0 would print a minus sign
  char buf[64];
  const int n = std::snprintf(buf, sizeof(buf), "checkpoint_%017.6fs.ckpt", t_s);
  // 11 + 17 + 6 characters; a time just below 1e10 s can round up to 11 integer digits.
  if (n != 34) {
    throw std::invalid_argument("checkpoint_name: the time must be finite and in [0, 1e10) s");
  }
  return buf;
}

}  // namespace casmf::sph
