// Checkpoint files (docs/checkpoints.md): bit-exact round trips of every record type, the
// header, and the reader's diagnoses of truncated, corrupt, foreign and mismatched files; the
// atomic write; the sortable file names.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "casmf/io/input_error.hpp"
#include "casmf/sph/checkpoint.hpp"

using namespace casmf::sph;
namespace fs = std::filesystem;

namespace {

std::string read_bytes(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

void write_bytes(const fs::path& p, const std::string& s) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f.write(s.data(), static_cast<std::streamsize>(s.size()));
}

std::vector<std::uint64_t> bits(const std::vector<double>& v) {
  std::vector<std::uint64_t> out(v.size());
  std::transform(v.begin(), v.end(), out.begin(),
                 [](double x) { return std::bit_cast<std::uint64_t>(x); });
  return out;
}

// The message of the InputError that reading `path` throws ("" if it does not throw).
std::string read_error(const fs::path& path) {
  try {
    CheckpointReader r(path.string());
  } catch (const casmf::InputError& e) {
    return e.what();
  }
  return "";
}

// The InputError message of `f` ("" if it does not throw).
template <class F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const casmf::InputError& e) {
    return e.what();
  }
  return "";
}

class CheckpointFile : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("casmf_ckpt_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add, ec);
    for (const auto& e : fs::directory_iterator(dir_, ec)) {
      fs::permissions(e.path(), fs::perms::owner_all, fs::perm_options::add, ec);
    }
    fs::remove_all(dir_, ec);
  }

  // A small checkpoint of a few records of each kind; returns its path.
  fs::path small_checkpoint(const std::string& name = "small.ckpt") {
    CheckpointWriter w(nlohmann::json{{"scene", "column"}, {"step", 42}});
    w.add("T", std::vector<double>{273.15, 272.0, -0.0, 1e-310});
    w.add("phase", std::vector<std::uint8_t>{0, 1, 2});
    w.add("cell", std::vector<std::int32_t>{-7, 7});
    w.add("id", std::vector<std::int64_t>{1, 2, 3});
    w.add("t", 12.5);
    w.add("step", std::int64_t{42});
    w.add("note", "frozen");
    const fs::path p = dir_ / name;
    w.write(p.string());
    return p;
  }

  fs::path dir_;
};

}  // namespace

TEST(CheckpointChecksum, Fnv1a64MatchesThePublishedTestVectors) {
  EXPECT_EQ(fnv1a64("", 0), 0xcbf29ce484222325ull);
  EXPECT_EQ(fnv1a64("a", 1), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(fnv1a64("foobar", 6), 0x85944171f73967e8ull);
  // Continuing from a partial hash equals hashing the concatenation.
  EXPECT_EQ(fnv1a64("bar", 3, fnv1a64("foo", 3)), fnv1a64("foobar", 6));
}

TEST_F(CheckpointFile, RoundTripsEveryTypeBitExact) {
  using L = std::numeric_limits<double>;
  const std::vector<double> special = {
      0.0,
      -0.0,
      L::denorm_min(),
      -1e-310,
      L::min(),
      L::max(),
      L::lowest(),
      L::infinity(),
      -L::infinity(),
      std::bit_cast<double>(std::uint64_t{0x7ff8000000000123}),  // quiet NaN with a payload
      std::bit_cast<double>(std::uint64_t{0x7ff0000000000001}),  // signalling NaN
      std::bit_cast<double>(std::uint64_t{0xfff8deadbeef0001}),  // negative NaN with a payload
      0.1,
      1.0 / 3.0,
  };
  // A million doubles of arbitrary bit patterns (an LCG), NaNs and denormals included.
  std::vector<double> big(1000000);
  std::uint64_t s = 0x9e3779b97f4a7c15ull;
  for (double& x : big) {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    x = std::bit_cast<double>(s);
  }
  std::vector<std::uint8_t> u8(256);
  for (int i = 0; i < 256; ++i) u8[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(i);
  const std::vector<std::int32_t> i32 = {std::numeric_limits<std::int32_t>::min(), -1, 0, 1,
                                         std::numeric_limits<std::int32_t>::max()};
  const std::vector<std::int64_t> i64 = {std::numeric_limits<std::int64_t>::min(), -1, 0,
                                         std::numeric_limits<std::int64_t>::max()};
  const double nan_scalar = std::bit_cast<double>(std::uint64_t{0x7ff80000000abcde});
  const std::string text("a\0b \xc3\xa9\n", 7);  // an embedded NUL and UTF-8

  CheckpointWriter w;
  w.add("special", special);
  w.add("big", big);
  w.add("u8", u8);
  w.add("i32", i32);
  w.add("i64", i64);
  w.add("empty_f64", std::vector<double>{});
  w.add("empty_u8", std::vector<std::uint8_t>{});
  w.add("empty_i32", std::vector<std::int32_t>{});
  w.add("empty_i64", std::vector<std::int64_t>{});
  w.add("nan", nan_scalar);
  w.add("minus_zero", -0.0);
  w.add("denormal", L::denorm_min());
  w.add("i64_min", std::numeric_limits<std::int64_t>::min());
  w.add("text", text);
  w.add("empty_text", std::string());
  const fs::path p = dir_ / "all.ckpt";
  w.write(p.string());

  const CheckpointReader r(p.string());
  EXPECT_EQ(r.names(),
            (std::vector<std::string>{"special", "big", "u8", "i32", "i64", "empty_f64", "empty_u8",
                                      "empty_i32", "empty_i64", "nan", "minus_zero", "denormal",
                                      "i64_min", "text", "empty_text"}));
  std::vector<double> d;
  r.get("special", d, special.size());
  EXPECT_EQ(bits(d), bits(special));
  r.get("big", d);
  ASSERT_EQ(d.size(), big.size());
  EXPECT_EQ(std::memcmp(d.data(), big.data(), big.size() * sizeof(double)), 0);
  EXPECT_EQ(r.count("big"), 1000000u);

  std::vector<std::uint8_t> u8r{9};
  r.get("u8", u8r);
  EXPECT_EQ(u8r, u8);
  std::vector<std::int32_t> i32r;
  r.get("i32", i32r, 5);
  EXPECT_EQ(i32r, i32);
  std::vector<std::int64_t> i64r;
  r.get("i64", i64r);
  EXPECT_EQ(i64r, i64);

  // Empty records clear whatever the output held.
  d = {1.0};
  r.get("empty_f64", d, 0);
  EXPECT_TRUE(d.empty());
  u8r = {1};
  r.get("empty_u8", u8r);
  EXPECT_TRUE(u8r.empty());
  i32r = {1};
  r.get("empty_i32", i32r);
  EXPECT_TRUE(i32r.empty());
  i64r = {1};
  r.get("empty_i64", i64r);
  EXPECT_TRUE(i64r.empty());

  double x = 0.0;
  r.get("nan", x);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(x), std::bit_cast<std::uint64_t>(nan_scalar));
  r.get("minus_zero", x);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(x), std::bit_cast<std::uint64_t>(-0.0));
  r.get("denormal", x);
  EXPECT_EQ(x, L::denorm_min());
  std::int64_t n = 0;
  r.get("i64_min", n);
  EXPECT_EQ(n, std::numeric_limits<std::int64_t>::min());
  std::string t = "old";
  r.get("text", t);
  EXPECT_EQ(t, text);
  r.get("empty_text", t);
  EXPECT_EQ(t, "");
  EXPECT_EQ(r.type("text"), CheckpointType::string);
  EXPECT_EQ(r.count("text"), 7u);
}

TEST_F(CheckpointFile, LayoutIsMagicVersionHeaderRecordsChecksum) {
  CheckpointWriter w(nlohmann::json::object());
  w.add("x", 1.5);
  const fs::path p = dir_ / "layout.ckpt";
  w.write(p.string());
  const std::string b = read_bytes(p);
  std::string expected("CASMFCKP", 8);
  expected += std::string("\x01\x00\x00\x00", 4);                  // version 1
  expected += std::string("\x02\x00\x00\x00\x00\x00\x00\x00", 8);  // header length
  expected += "{}";
  expected += std::string("\x01\x00\x00\x00\x00\x00\x00\x00", 8);  // one record
  expected += std::string("\x01\x00\x00\x00", 4);                  // name length
  expected += "x";
  expected += std::string("\x05", 1);                              // scalar_f64
  expected += std::string("\x01\x00\x00\x00\x00\x00\x00\x00", 8);  // count
  expected += std::string("\x00\x00\x00\x00\x00\x00\xf8\x3f", 8);  // 1.5, little-endian
  ASSERT_EQ(b.size(), expected.size() + 8);
  EXPECT_EQ(b.substr(0, expected.size()), expected);
  std::uint64_t sum = 0;
  std::memcpy(&sum, b.data() + expected.size(), 8);
  EXPECT_EQ(sum, fnv1a64(expected.data(), expected.size()));
}

TEST_F(CheckpointFile, HeaderRoundTrips) {
  const nlohmann::json h = {
      {"scene", "slope_thaw"},
      {"scene_sha256", "9f86d081884c7d659a2feaa0c55ad015a3bf4f1b2b0b822cd15d6c15b0f00a08"},
      {"threads", 2},
      {"t_s", 0.1},
      {"steps", 123456789012},
      {"nested", {{"list", {1, 2, 3}}, {"flag", true}}},
  };
  CheckpointWriter w(h);
  w.header()["extra"] = "added later";
  w.add("T", std::vector<double>{1.0});
  const fs::path p = dir_ / "header.ckpt";
  w.write(p.string());
  const CheckpointReader r(p.string());
  nlohmann::json expected = h;
  expected["extra"] = "added later";
  EXPECT_EQ(r.header(), expected);
  EXPECT_EQ(r.header().at("t_s").get<double>(), 0.1);
  EXPECT_EQ(r.format_version(), kCheckpointFormatVersion);
}

TEST_F(CheckpointFile, EveryTruncationIsDetected) {
  const fs::path p = small_checkpoint();
  const std::string full = read_bytes(p);
  for (std::size_t n = 0; n < full.size(); ++n) {
    // A new file each time: rewriting one in place makes ext4 flush it on close, which is slow.
    const fs::path cut = dir_ / ("cut_" + std::to_string(n) + ".ckpt");
    write_bytes(cut, full.substr(0, n));
    const std::string msg = read_error(cut);
    ASSERT_FALSE(msg.empty()) << "a file cut to " << n << " of " << full.size() << " bytes read";
    EXPECT_TRUE(msg.find("truncated") != std::string::npos ||
                msg.find("checksum") != std::string::npos)
        << n << ": " << msg;
    EXPECT_EQ(msg.rfind(cut.string() + ": ", 0), 0u) << msg;
  }
  // Cut inside the values of a record: the record is named.
  const std::size_t at = full.find("phase");
  ASSERT_NE(at, std::string::npos);
  const fs::path cut = dir_ / "cut.ckpt";
  write_bytes(cut, full.substr(0, at + 5 + 1 + 8 + 1));  // name, tag, count, 1 of 3 bytes
  EXPECT_NE(read_error(cut).find("truncated at record 'phase'"), std::string::npos)
      << read_error(cut);
  // Only the checksum missing.
  const fs::path cut2 = dir_ / "cut2.ckpt";
  write_bytes(cut2, full.substr(0, full.size() - 8));
  EXPECT_NE(read_error(cut2).find("truncated in the trailing checksum"), std::string::npos)
      << read_error(cut2);
}

TEST_F(CheckpointFile, EveryFlippedByteIsDetected) {
  const fs::path p = small_checkpoint();
  const std::string full = read_bytes(p);
  const std::size_t record_t =
      full.find(std::string("\x01\x00\x00\x00"
                            "T\x01",
                            6));
  ASSERT_NE(record_t, std::string::npos);
  const std::size_t values = record_t + 4 + 1 + 1 + 8;  // the first value of record T
  for (std::size_t i = 0; i < full.size(); ++i) {
    std::string b = full;
    b[i] = static_cast<char>(b[i] ^ 0x10);
    const fs::path bad = dir_ / ("flipped_" + std::to_string(i) + ".ckpt");
    write_bytes(bad, b);
    const std::string msg = read_error(bad);
    ASSERT_FALSE(msg.empty()) << "a file with byte " << i << " flipped read";
    if (i < 8) {
      EXPECT_NE(msg.find("bad magic"), std::string::npos) << i << ": " << msg;
    } else if (i < 12) {
      EXPECT_NE(msg.find("format version"), std::string::npos) << i << ": " << msg;
    }
  }
  // A flip in the values or in the header's text: the structure holds, the checksum does not.
  for (const std::size_t i : {values, values + 31, std::size_t{20}, full.size() - 1}) {
    std::string b = full;
    b[i] = static_cast<char>(b[i] ^ 0x01);
    const fs::path bad = dir_ / ("flipped_1_" + std::to_string(i) + ".ckpt");
    write_bytes(bad, b);
    EXPECT_NE(read_error(bad).find(": checksum mismatch, the file is corrupt"), std::string::npos)
        << i << ": " << read_error(bad);
  }
  // Bytes appended after the checksum.
  const fs::path bad = dir_ / "appended.ckpt";
  write_bytes(bad, full + "junk");
  EXPECT_NE(read_error(bad).find("checksum mismatch"), std::string::npos) << read_error(bad);
}

TEST_F(CheckpointFile, ForeignFilesAndOtherVersionsAreNamed) {
  const fs::path p = dir_ / "scene.json";
  write_bytes(p, "{\"scene\": \"not a checkpoint\"}\n");
  EXPECT_EQ(read_error(p), p.string() + ": not a casmf checkpoint (bad magic)");
  write_bytes(p, "CAS");  // shorter than the magic, but its start
  EXPECT_NE(read_error(p).find("truncated in the magic"), std::string::npos) << read_error(p);
  write_bytes(p, "PK");
  EXPECT_NE(read_error(p).find("bad magic"), std::string::npos) << read_error(p);
  write_bytes(p, "");
  EXPECT_NE(read_error(p).find("empty file"), std::string::npos) << read_error(p);
  EXPECT_NE(read_error(dir_ / "missing.ckpt").find("cannot open"), std::string::npos);
  EXPECT_NE(read_error(dir_).find("is a directory"), std::string::npos);

  // Version 2 with a valid checksum: the version is the complaint.
  std::string b = read_bytes(small_checkpoint());
  b[8] = 2;
  const std::uint64_t sum = fnv1a64(b.data(), b.size() - 8);
  std::memcpy(b.data() + b.size() - 8, &sum, 8);
  write_bytes(p, b);
  EXPECT_EQ(read_error(p),
            p.string() + ": checkpoint format version 2, this build reads version 1");
}

TEST_F(CheckpointFile, MissingRecordIsNamed) {
  const CheckpointReader r(small_checkpoint().string());
  EXPECT_TRUE(r.has("T"));
  EXPECT_FALSE(r.has("pl"));
  std::vector<double> v;
  try {
    r.get("pl", v);
    FAIL() << "no throw";
  } catch (const casmf::InputError& e) {
    EXPECT_EQ(e.key(), "pl");
    EXPECT_EQ(e.file(), r.path());
    const std::string msg = e.what();
    EXPECT_NE(msg.find(": pl: no such record"), std::string::npos) << msg;
    EXPECT_NE(msg.find("T, phase, cell, id, t, step, note"), std::string::npos) << msg;
  }
  EXPECT_NE(input_error([&] { r.count("pl"); }).find("pl"), std::string::npos);
}

TEST_F(CheckpointFile, TypeAndSizeMismatchesAreNamed) {
  const CheckpointReader r(small_checkpoint().string());
  const std::string f = r.path() + ": ";
  std::vector<double> d;
  std::vector<std::uint8_t> u8;
  std::vector<std::int64_t> i64;
  double x = 0.0;
  std::int64_t n = 0;
  std::string s;
  EXPECT_EQ(input_error([&] { r.get("phase", d, 5); }),
            f + "phase: expected 5 values of double, found 3 values of uint8");
  EXPECT_EQ(input_error([&] { r.get("T", d, 5); }),
            f + "T: expected 5 values of double, found 4 values of double");
  EXPECT_EQ(input_error([&] { r.get("T", u8); }),
            f + "T: expected an array of uint8, found 4 values of double");
  EXPECT_EQ(input_error([&] { r.get("cell", i64); }),
            f + "cell: expected an array of int64, found 2 values of int32");
  EXPECT_EQ(input_error([&] { r.get("step", x); }),
            f + "step: expected a double scalar, found an int64 scalar");
  EXPECT_EQ(input_error([&] { r.get("t", n); }),
            f + "t: expected an int64 scalar, found a double scalar");
  EXPECT_EQ(input_error([&] { r.get("t", d); }),
            f + "t: expected an array of double, found a double scalar");
  EXPECT_EQ(input_error([&] { r.get("T", s); }),
            f + "T: expected a string, found 4 values of double");
  // The matching reads go through, and a failed one leaves the output alone.
  d = {7.0};
  EXPECT_FALSE(input_error([&] { r.get("phase", d); }).empty());
  EXPECT_EQ(d, std::vector<double>{7.0});
  r.get("t", x);
  EXPECT_EQ(x, 12.5);
  r.get("step", n);
  EXPECT_EQ(n, 42);
  r.get("note", s);
  EXPECT_EQ(s, "frozen");
}

TEST_F(CheckpointFile, WriterRejectsDuplicateAndEmptyNames) {
  CheckpointWriter w;
  w.add("T", std::vector<double>{1.0});
  EXPECT_THROW(w.add("T", 2.0), std::invalid_argument);
  EXPECT_THROW(w.add("", 2.0), std::invalid_argument);
  EXPECT_EQ(w.size(), 1u);
  EXPECT_TRUE(w.has("T"));
}

TEST_F(CheckpointFile, AtomicWriteLeavesNoTemporaryAndReplacesTheOldFile) {
  const fs::path p = small_checkpoint("run.ckpt");
  EXPECT_TRUE(fs::exists(p));
  EXPECT_FALSE(fs::exists(p.string() + ".tmp"));
  // Writing again over it replaces it whole.
  CheckpointWriter w(nlohmann::json{{"step", 43}});
  w.add("T", std::vector<double>{5.0});
  w.write(p.string());
  EXPECT_FALSE(fs::exists(p.string() + ".tmp"));
  const CheckpointReader r(p.string());
  EXPECT_EQ(r.names(), std::vector<std::string>{"T"});
  EXPECT_EQ(r.header().at("step"), 43);
}

TEST_F(CheckpointFile, FailedWriteLeavesTheExistingFileUntouched) {
  const fs::path p = small_checkpoint("run.ckpt");
  const std::string before = read_bytes(p);
  CheckpointWriter w;
  w.add("T", std::vector<double>{5.0});

  // The temporary cannot be created (a directory is in its place; this holds even for root).
  fs::create_directory(p.string() + ".tmp");
  try {
    w.write(p.string());
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(p.string() + ": cannot create"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(read_bytes(p), before);
  EXPECT_TRUE(fs::is_directory(p.string() + ".tmp"));  // not ours: left alone
  fs::remove(p.string() + ".tmp");

  // A folder that does not exist.
  const fs::path nowhere = dir_ / "no_such_folder" / "run.ckpt";
  EXPECT_THROW(w.write(nowhere.string()), std::runtime_error);
  EXPECT_FALSE(fs::exists(nowhere.parent_path()));

  // A read-only folder (root writes there anyway, so only for other users).
  if (::geteuid() != 0) {
    const fs::path ro = dir_ / "ro";
    fs::create_directory(ro);
    const fs::path q = ro / "run.ckpt";
    write_bytes(q, before);
    fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
    EXPECT_THROW(w.write(q.string()), std::runtime_error);
    fs::permissions(ro, fs::perms::owner_all);
    EXPECT_EQ(read_bytes(q), before);
    EXPECT_FALSE(fs::exists(q.string() + ".tmp"));
  }
}

TEST(CheckpointName, IsFixedWidthAndSortsByTime) {
  EXPECT_EQ(checkpoint_name(123.4), "checkpoint_0000000123.400000s.ckpt");
  EXPECT_EQ(checkpoint_name(0.0), "checkpoint_0000000000.000000s.ckpt");
  EXPECT_EQ(checkpoint_name(-0.0), checkpoint_name(0.0));
  const std::vector<double> times = {0.0,
                                     1e-6,
                                     0.5,
                                     9.999999,
                                     10.0,
                                     99.5,
                                     123.4,
                                     1e5,
                                     86400.0 * 365,
                                     9.9e9,
                                     std::nextafter(1e10, 0.0)};
  std::vector<std::string> names;
  for (const double t : times) names.push_back(checkpoint_name(t));
  std::vector<std::string> sorted = names;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, names);
  for (const auto& n : names) EXPECT_EQ(n.size(), names.front().size()) << n;
  for (const double bad : {-1e-9, 1e10, std::nan(""), std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::denorm_min()}) {
    EXPECT_THROW(checkpoint_name(bad), std::invalid_argument) << bad;
  }
}
