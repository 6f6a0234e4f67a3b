// Collective (MPI-IO) particle files (io/collective_file.hpp). The test program runs as it is on
// 1 rank and under mpiexec -n 2, 3: every test builds one global particle set on every rank,
// gives each rank an uneven piece of it (rank 1 none at all), and checks the collective files
// against the serial writer and reader, which are the reference: the serial reader must read
// the collective file back bit for bit, and the two files must have the same layout (objects,
// types, shapes, storage, filters and attributes, compared through the HDF5 API).
#include "collective_test_support.hpp"
#include "sphworks/core/error.hpp"
#include "sphworks/io/checkpoint_file.hpp"
#include "sphworks/io/collective_file.hpp"
#include "sphworks/io/particle_file.hpp"

#include <gtest/gtest.h>
#include <mpi.h>

#include <optional>
#include <unistd.h>

namespace sphworks::io {
namespace {

using namespace collective_test;

// MPI for the whole program (io depends on no MPI session class), so gtest_main still works.
class MpiEnvironment : public testing::Environment {
 public:
  void SetUp() override {
    int up = 0;
    MPI_Initialized(&up);
    if (!up) {
      int provided = 0;
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    }
  }
  void TearDown() override {
    int down = 0;
    MPI_Finalized(&down);
    if (!down) MPI_Finalize();
  }
};
[[maybe_unused]] testing::Environment* const kMpiEnvironment =
    testing::AddGlobalTestEnvironment(new MpiEnvironment);

struct Case {
  std::size_t n;
  int compression;
  std::optional<std::vector<std::string>> fields;
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.n << " rows, compression " << c.compression
      << (c.fields ? ", a field selection" : ", every field");
}

class CollectiveWrite : public testing::TestWithParam<Case> {};

TEST_P(CollectiveWrite, SerialReaderGetsTheConcatenationAndTheLayoutIsTheSerialOne) {
  const Case c = GetParam();
  const fs::path dir = shared_scratch();
  const ParticleSet all = make_set(c.n);
  write_both(all, dir / "serial.h5", dir / "collective.h5", c.compression, c.fields);
  const ParticleFile got = read_particle_file(dir / "collective.h5");
  const ParticleFile want = read_particle_file(dir / "serial.h5");
  expect_same(want.particles, got.particles);
  expect_same_meta(make_meta(), got.meta);
  EXPECT_EQ(got.absent_fields, want.absent_fields);
  if (!c.fields) {
    expect_same(all, got.particles);
    EXPECT_TRUE(got.absent_fields.empty());
  } else {
    EXPECT_FALSE(got.absent_fields.empty());
  }
  expect_same_layout(dir / "serial.h5", dir / "collective.h5");
  // Nothing but the two files: no temporary left behind.
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 2u);
  barrier();
}

// 200,001 rows compressed: several chunks per dataset (about 1 MiB each), chunk boundaries
// falling inside the ranks' pieces.
INSTANTIATE_TEST_SUITE_P(
    Cases, CollectiveWrite,
    testing::Values(Case{1000, 0, std::nullopt}, Case{0, 0, std::nullopt},
                    Case{2, 0, std::nullopt},
                    Case{1000, 0, std::vector<std::string>{"pressure", "velocity"}},
                    Case{200001, 4, std::nullopt},
                    Case{5000, 4, std::vector<std::string>{"density", "id"}}),
    [](const testing::TestParamInfo<Case>& i) {
      return "n" + std::to_string(i.param.n) + "_gzip" + std::to_string(i.param.compression) +
             (i.param.fields ? "_selected" : "_all");
    });

void expect_slice_of(const ParticleSet& all, const ParticleFile& got, const RowSlice& s) {
  const RowSlice want = even_slice(all.size(), rank(), ranks());
  EXPECT_EQ(s.offset, want.offset);
  EXPECT_EQ(s.count, want.count);
  EXPECT_EQ(s.total, all.size());
  expect_same(rows_of(all, want.offset, want.count), got.particles);
  EXPECT_EQ(got.particles.owned(), want.count);
  expect_same_meta(make_meta(), got.meta);
}

TEST(CollectiveFile, EvenSliceCoversEveryRowOnce) {
  for (const std::uint64_t n : {0ull, 1ull, 2ull, 7ull, 1000ull, 1ull << 62}) {
    std::uint64_t at = 0;
    for (int r = 0; r < 5; ++r) {
      const RowSlice s = even_slice(n, r, 5);
      EXPECT_EQ(s.offset, at);
      EXPECT_EQ(s.total, n);
      EXPECT_LE(s.count, n / 5 + 1);
      at += s.count;
    }
    EXPECT_EQ(at, n);
  }
}

TEST(CollectiveFile, SliceReadOfSerialAndCollectiveFiles) {
  const fs::path dir = shared_scratch();
  for (const std::size_t n : {std::size_t{1001}, std::size_t{2}, std::size_t{0}}) {
    const ParticleSet all = make_set(n);
    write_both(all, dir / "serial.h5", dir / "collective.h5", 0, std::nullopt);
    for (const char* name : {"serial.h5", "collective.h5"}) {
      RowSlice s;
      const ParticleFile got = read_particle_file_slice(MPI_COMM_WORLD, dir / name, &s);
      expect_slice_of(all, got, s);
      EXPECT_TRUE(got.absent_fields.empty());
    }
    barrier();
  }
  // A file with a field selection: absent fields named, neutral values, as serially.
  const ParticleSet all = make_set(500);
  write_both(all, dir / "serial.h5", dir / "sel.h5", 6, std::vector<std::string>{"mass"});
  const ParticleFile got = read_particle_file_slice(MPI_COMM_WORLD, dir / "sel.h5");
  const ParticleFile whole = read_particle_file(dir / "sel.h5");
  const RowSlice want = even_slice(500, rank(), ranks());
  EXPECT_EQ(got.absent_fields, whole.absent_fields);
  expect_same(rows_of(whole.particles, want.offset, want.count), got.particles);

  // Written on one rank fewer (a sub-communicator), read back on all of them.
  if (MPI_Comm fewer = fewer_ranks(); fewer != MPI_COMM_NULL) {
    const RowSlice piece = even_slice(all.size(), rank_in(fewer), size_of(fewer));
    write_particle_file_collective(fewer, dir / "fewer.h5", rows_of(all, piece.offset, piece.count),
                                   make_meta());
    MPI_Comm_free(&fewer);
  }
  barrier();
  RowSlice s;
  expect_slice_of(all, read_particle_file_slice(MPI_COMM_WORLD, dir / "fewer.h5", &s), s);
  barrier();
}

TEST(CollectiveFile, DamagedFileGivesTheSameInputErrorOnEveryRank) {
  const fs::path dir = shared_scratch();
  const fs::path f = dir / "p.h5", chk = dir / "chk.h5", plain = dir / "plain.h5";
  if (rank() == 0) {
    write_particle_file(f, make_set(1000), make_meta());
    fs::resize_file(f, fs::file_size(f) / 2);
    write_checkpoint(chk, make_set(1000), make_meta(), {});
    fs::resize_file(chk, fs::file_size(chk) / 2);
    write_particle_file(plain, make_set(10), make_meta());
  }
  barrier();
  for (const fs::path& p : {f, chk}) {
    const std::string m = expect_same_error_everywhere<InputError>([&] {
      read_particle_file_slice(MPI_COMM_WORLD, p);
    });
    EXPECT_NE(m.find(p.string()), std::string::npos) << m;
    EXPECT_NE(m.find("truncated"), std::string::npos) << m;
    const std::string c = expect_same_error_everywhere<InputError>([&] {
      read_checkpoint_slice(MPI_COMM_WORLD, p, {}, nullptr);
    });
    EXPECT_NE(c.find("truncated"), std::string::npos) << c;
  }
  // The refusals are the serial reader's, word for word.
  std::string serial;
  try {
    read_checkpoint(plain);
  } catch (const InputError& e) {
    serial = e.what();
  }
  const std::string m = expect_same_error_everywhere<InputError>([&] {
    read_checkpoint_slice(MPI_COMM_WORLD, plain, {{"x", 1}}, nullptr);
  });
  EXPECT_EQ(m, serial);
  const std::string missing = expect_same_error_everywhere<InputError>([&] {
    read_particle_file_slice(MPI_COMM_WORLD, dir / "none.h5");
  });
  EXPECT_NE(missing.find("not found"), std::string::npos) << missing;
  barrier();
}

TEST(CollectiveFile, FailedWritesThrowOnEveryRankAndLeaveTheTargetAlone) {
  const fs::path dir = shared_scratch();
  const RowSlice mine = uneven_pieces(100)[static_cast<std::size_t>(rank())];
  const ParticleSet all = make_set(100);
  const ParticleSet p = rows_of(all, mine.offset, mine.count);

  // The directory cannot be created (a regular file is in the way).
  if (rank() == 0) test::write_text(dir / "file", "x");
  barrier();
  const fs::path bad = dir / "file" / "out" / "p.h5";
  const std::string m = expect_same_error_everywhere<InputError>([&] {
    write_particle_file_collective(MPI_COMM_WORLD, bad, p, make_meta());
  });
  EXPECT_NE(m.find("cannot create directory"), std::string::npos) << m;
  EXPECT_FALSE(fs::exists(bad));

  // The temporary name is taken by a directory: HDF5's collective create fails everywhere.
  const fs::path target = dir / "p.h5";
  if (rank() == 0) write_particle_file(target, make_set(5), make_meta());
  std::string pid = std::to_string(::getpid());
  pid = from_rank0(pid);
  if (rank() == 0) fs::create_directory(dir / (".p.h5.tmp-" + pid));
  barrier();
  expect_same_error_everywhere<Error>([&] {
    write_particle_file_collective(MPI_COMM_WORLD, target, p, make_meta());
  });
  expect_same(make_set(5), read_particle_file(target).particles);

  // A bad compression level or field name: refused before any file exists.
  expect_same_error_everywhere<Error>([&] {
    write_particle_file_collective(MPI_COMM_WORLD, dir / "q.h5", p, make_meta(), 10);
  });
  expect_same_error_everywhere<Error>([&] {
    write_particle_file_collective(MPI_COMM_WORLD, dir / "q.h5", p, make_meta(), 0,
                                   std::vector<std::string>{"densty"});
  });
  EXPECT_FALSE(fs::exists(dir / "q.h5"));

  // The final rename fails (the target is a directory): every rank learns it.
  if (rank() == 0) fs::create_directory(dir / "d.h5");
  barrier();
  expect_same_error_everywhere<Error>([&] {
    write_particle_file_collective(MPI_COMM_WORLD, dir / "d.h5", p, make_meta());
  });
  EXPECT_TRUE(fs::is_directory(dir / "d.h5"));
  barrier();
  // The target, the regular file and the directory d.h5: no temporary file remains (the
  // directory that took the temporary name was removed with it).
  EXPECT_EQ(entries(dir), 3u);
  barrier();
}

}  // namespace
}  // namespace sphworks::io
