#include "vkloco/slam/map_file.hpp"

#include <fcntl.h>
#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "vkloco/error.hpp"
#include "vkloco/files/files.hpp"

namespace vkloco::slam {
namespace {

namespace fs = std::filesystem;

// "VKLM" in ASCII, in `PRAGMA application_id`: it tells a vkloco map from any other SQLite
// file (file(1) prints it).
constexpr std::int32_t kApplicationId = 0x564B4C4D;

// ---------------------------------------------------------------------------------------
// The schema. Every table is STRICT, so that SQLite itself refuses a wrong type in an
// INTEGER, TEXT or BLOB column. Doubles and floats go into ANY columns: a REAL column
// stores an integral value as an integer and gives -0.0 back as +0.0 (SQLite 3.40,
// measured), while ANY keeps a bound double as its 8 IEEE bytes, so a round trip is
// bit-exact (floats widen to doubles exactly). Features are rows, not per-keyframe blobs,
// so that the sqlite3 shell can query them: 1000 keyframes x 1000 features save and load
// in about 2 s of CPU each that way, where per-keyframe blobs of the features took 0.15 s
// and 0.45 s (tools/bench/map_file_benchmark.cpp, on the 2-core development machine).

constexpr std::string_view kInteger = "INTEGER NOT NULL";
constexpr std::string_view kReal = "ANY NOT NULL";
constexpr std::string_view kOptionalReal = "ANY";
constexpr std::string_view kText = "TEXT NOT NULL";
constexpr std::string_view kBlob = "BLOB NOT NULL";

struct Column {
  std::string name;
  std::string_view type;
};

struct Table {
  std::string_view name;
  std::vector<Column> columns;
  std::string_view order_by;     // the order a load reads the rows in
  int key_columns;               // the leading columns that name a row in errors
  int since_version = 1;         // the first format version that has the table
  std::string_view constraints;  // table constraints after the columns, if any
};

// `name_<row><column>` for each entry of a rows x cols matrix, row-major.
void add_matrix_columns(std::vector<Column>& columns, std::string_view name, int rows, int cols) {
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      columns.push_back({std::string(name) + "_" + std::to_string(r) + std::to_string(c), kReal});
    }
  }
}

const Table& camera_table() {
  static const Table table{
      "camera",
      {{"model", kText}, {"width", kInteger}, {"height", kInteger}, {"fx", kReal}, {"fy", kReal},
       {"cx", kReal}, {"cy", kReal}, {"k1", kReal}, {"k2", kReal}, {"k3", kReal}, {"k4", kReal},
       {"k5", kReal}, {"k6", kReal}, {"p1", kReal}, {"p2", kReal}, {"codx", kReal}, {"cody", kReal},
       {"metric_radius", kReal}},
      "rowid", 0};
  return table;
}

const Table& keyframes_table() {
  static const Table table = [] {
    Table t{"keyframes",
            {{"id", "INTEGER PRIMARY KEY"}, {"timestamp_s", kReal}, {"layer", kText}},
            "id", 1};
    add_matrix_columns(t.columns, "w_T_c", 4, 4);
    return t;
  }();
  return table;
}

// The rows go in keyframe by keyframe, feature by feature, and a load reads them back in
// that (rowid) order. No primary key on (keyframe_id, idx): its b-tree made a save of
// 1000 x 1000 features take 2.8 s instead of 1.8 s and the file 8% larger (measured); a load checks
// instead that the indices of each keyframe run 0, 1, 2, ...
const Table& features_table() {
  static const Table table{
      "features",
      {{"keyframe_id", "INTEGER NOT NULL REFERENCES keyframes(id)"}, {"idx", kInteger},
       {"u_px", kReal}, {"v_px", kReal}, {"x", kReal}, {"y", kReal}, {"depth_m", kReal},
       {"octave", kInteger}, {"angle_deg", kReal}, {"descriptor", kBlob},
       {"point_id", "INTEGER REFERENCES points(id)"}},
      "rowid", 2};
  return table;
}

const Table& points_table() {
  static const Table table{
      "points",
      {{"id", "INTEGER PRIMARY KEY"}, {"x_w", kReal}, {"y_w", kReal}, {"z_w", kReal},
       {"descriptor", kBlob}, {"layer", kText},
       {"reference_keyframe_id", "INTEGER NOT NULL REFERENCES keyframes(id)"}},
      "id", 1};
  return table;
}

// `id` is the link's place in Map::links, which a load keeps.
const Table& links_table() {
  static const Table table = [] {
    Table t{"links",
            {{"id", "INTEGER PRIMARY KEY"},
             {"from_keyframe", "INTEGER NOT NULL REFERENCES keyframes(id)"},
             {"to_keyframe", "INTEGER NOT NULL REFERENCES keyframes(id)"},
             {"kind", kText}},
            "id", 1};
    add_matrix_columns(t.columns, "from_T_to", 4, 4);
    add_matrix_columns(t.columns, "information", 6, 6);
    return t;
  }();
  return table;
}

const Table& metadata_table() {
  static const Table table{
      "metadata", {{"key", "TEXT PRIMARY KEY NOT NULL"}, {"value", kText}}, "key", 1};
  return table;
}

// The enrichment's tables, from format version 2 on.

// One row. The points and normals are blobs of little-endian float32 x, y, z, 12 bytes a
// point, rather than a row a point: a room's cloud has some 200 000 points, which as rows
// would cost about 0.4 s a save at the features' rate above, where a map with such a cloud
// in blobs saves in 80 ms and loads in 80 ms (measured, same machine). point_count keeps
// the size readable in the shell.
const Table& cloud_table() {
  static const Table table{"cloud",
                           {{"voxel_m", kReal}, {"point_count", kInteger}, {"points_w", kBlob},
                            {"normals_w", kBlob}},
                           "rowid", 0, 2};
  return table;
}

// No row for a map without a ground plane.
const Table& ground_table() {
  static const Table table{"ground",
                           {{"normal_x_w", kReal}, {"normal_y_w", kReal}, {"normal_z_w", kReal},
                            {"offset_m", kReal}, {"rms_m", kReal}, {"inliers", kInteger},
                            {"gravity_angle_rad", kOptionalReal}},
                           "rowid", 0, 2};
  return table;
}

// `id` is the machine's place in Enrichment::machines.
const Table& machines_table() {
  static const Table table = [] {
    Table t{"machines",
            {{"id", "INTEGER PRIMARY KEY"}, {"name", "TEXT NOT NULL UNIQUE"}, {"model", kText}},
            "id", 2, 2};
    add_matrix_columns(t.columns, "map_T_machine", 4, 4);
    t.columns.push_back({"fitness", kReal});
    t.columns.push_back({"rmse_m", kReal});
    add_matrix_columns(t.columns, "covariance", 6, 6);
    return t;
  }();
  return table;
}

// `id` is the waypoint's place in the mission, Enrichment::waypoints.
const Table& waypoints_table() {
  static const Table table = [] {
    Table t{"waypoints",
            {{"id", "INTEGER PRIMARY KEY"}, {"machine", "TEXT NOT NULL REFERENCES machines(name)"},
             {"name", kText}, {"kind", kText}},
            "id", 3, 2, ", UNIQUE (machine, name)"};
    add_matrix_columns(t.columns, "machine_T_waypoint", 4, 4);
    add_matrix_columns(t.columns, "map_T_waypoint", 4, 4);
    t.columns.push_back({"tolerance_m", kReal});
    t.columns.push_back({"tolerance_rad", kReal});
    return t;
  }();
  return table;
}

// quick_check finds damaged pages, not a flipped bit inside a stored number; a checksum of
// every value, written with them and recomputed from the loaded map, does.
const Table& checksum_table() {
  static const Table table{"checksum", {{"value", kInteger}}, "rowid", 0};
  return table;
}

// The tables of a file of format `version`.
std::vector<const Table*> tables_of(int version) {
  std::vector<const Table*> tables;
  for (const Table* table : {&camera_table(), &keyframes_table(), &features_table(), &points_table(),
                             &links_table(), &metadata_table(), &cloud_table(), &ground_table(),
                             &machines_table(), &waypoints_table(), &checksum_table()}) {
    if (table->since_version <= version) tables.push_back(table);
  }
  return tables;
}

std::string column_list(const Table& table) {
  std::string list;
  for (const Column& column : table.columns) list += (list.empty() ? "" : ", ") + column.name;
  return list;
}

std::string create_sql(const Table& table) {
  std::string sql = "CREATE TABLE " + std::string(table.name) + " (";
  for (std::size_t i = 0; i < table.columns.size(); ++i) {
    sql += (i ? ", " : "") + table.columns[i].name + " " + std::string(table.columns[i].type);
  }
  return sql + std::string(table.constraints) + ") STRICT;\n";
}

std::string insert_sql(const Table& table) {
  std::string sql = "INSERT INTO " + std::string(table.name) + " (" + column_list(table) + ") VALUES (";
  for (std::size_t i = 0; i < table.columns.size(); ++i) sql += i ? ", ?" : "?";
  return sql + ")";
}

std::string select_sql(const Table& table) {
  return "SELECT " + column_list(table) + " FROM " + std::string(table.name) + " ORDER BY " +
         std::string(table.order_by);
}

// ---------------------------------------------------------------------------------------
// Owning SQLite handles.

struct DatabaseCloser {
  void operator()(sqlite3* db) const { sqlite3_close_v2(db); }
};
struct StatementFinalizer {
  void operator()(sqlite3_stmt* statement) const { sqlite3_finalize(statement); }
};
using Statement = std::unique_ptr<sqlite3_stmt, StatementFinalizer>;

// One open database; its errors name `named`, the map's path (for a save, rather than the
// temporary that is being written).
class Connection {
 public:
  Connection(const fs::path& file, int flags, const fs::path& named) : named_(named) {
    sqlite3* raw = nullptr;
    const int status = sqlite3_open_v2(file.c_str(), &raw, flags, nullptr);
    db_.reset(raw);
    if (status != SQLITE_OK) fail("cannot open the map");
    sqlite3_extended_result_codes(raw, 1);
  }

  // "<path>: <doing>: <SQLite's reason>", or the plainer diagnosis that the SQLite error
  // stands for: a file of another kind, or a damaged map.
  [[noreturn]] void fail(std::string_view doing) const {
    const int code = db_ ? sqlite3_extended_errcode(db_.get()) : SQLITE_NOMEM;
    const std::string reason = db_ ? sqlite3_errmsg(db_.get()) : "out of memory";
    if (code == SQLITE_NOTADB) error("is not an SQLite file, so not a vkloco map");
    if ((code & 0xff) == SQLITE_CORRUPT || code == SQLITE_IOERR_SHORT_READ) {
      error("the map is damaged (" + reason + ")");
    }
    error(std::string(doing) + ": " + reason);
  }

  [[noreturn]] void error(const std::string& problem) const { throw Error(named_.string() + ": " + problem); }

  void execute(const std::string& sql, std::string_view doing = "cannot write the map") {
    if (sqlite3_exec(db_.get(), sql.c_str(), nullptr, nullptr, nullptr) != SQLITE_OK) fail(doing);
  }

  Statement prepare(const std::string& sql, std::string_view doing) {
    sqlite3_stmt* raw = nullptr;
    const int status = sqlite3_prepare_v2(db_.get(), sql.c_str(), -1, &raw, nullptr);
    Statement statement(raw);
    if (status != SQLITE_OK) fail(doing);
    return statement;
  }

  // The first column of each row that `sql` returns, as text.
  std::vector<std::string> query_texts(const std::string& sql) {
    const Statement statement = prepare(sql, "cannot read the map");
    std::vector<std::string> texts;
    int status;
    while ((status = sqlite3_step(statement.get())) == SQLITE_ROW) {
      const unsigned char* text = sqlite3_column_text(statement.get(), 0);
      texts.emplace_back(text ? reinterpret_cast<const char*>(text) : "");
    }
    if (status != SQLITE_DONE) fail("cannot read the map");
    return texts;
  }

  std::int64_t query_integer(const std::string& sql) {
    const Statement statement = prepare(sql, "cannot read the map");
    if (sqlite3_step(statement.get()) != SQLITE_ROW) fail("cannot read the map");
    return sqlite3_column_int64(statement.get(), 0);
  }

  // Closes and reports what the close could not write.
  void close() {
    sqlite3* raw = db_.release();
    if (sqlite3_close(raw) != SQLITE_OK) {
      db_.reset(raw);
      fail("cannot close the map");
    }
  }

 private:
  std::unique_ptr<sqlite3, DatabaseCloser> db_;
  fs::path named_;
};

// ---------------------------------------------------------------------------------------
// The cloud's blobs: 3-vectors as little-endian float32 x, y, z, whatever the host's byte
// order, so that a map moves between machines.

constexpr std::size_t kBytesPerVector = 3 * sizeof(float);

std::vector<std::uint8_t> vectors_to_bytes(const std::vector<Eigen::Vector3f>& vectors) {
  std::vector<std::uint8_t> bytes(vectors.size() * kBytesPerVector);
  std::uint8_t* out = bytes.data();
  for (const Eigen::Vector3f& v : vectors) {
    for (int i = 0; i < 3; ++i) {
      const auto bits = std::bit_cast<std::uint32_t>(v[i]);
      for (int b = 0; b < 4; ++b) *out++ = static_cast<std::uint8_t>(bits >> (8 * b));
    }
  }
  return bytes;
}

// `bytes` holds a whole number of vectors.
std::vector<Eigen::Vector3f> vectors_from_bytes(std::span<const std::uint8_t> bytes) {
  std::vector<Eigen::Vector3f> vectors(bytes.size() / kBytesPerVector);
  const std::uint8_t* in = bytes.data();
  for (Eigen::Vector3f& v : vectors) {
    for (int i = 0; i < 3; ++i) {
      std::uint32_t bits = 0;
      for (int b = 0; b < 4; ++b) bits |= std::uint32_t{*in++} << (8 * b);
      v[i] = std::bit_cast<float>(bits);
    }
  }
  return vectors;
}

// ---------------------------------------------------------------------------------------
// Rows in, rows out: both walk a table's columns in their schema order.

class RowWriter {
 public:
  RowWriter(Connection& db, const Table& table)
      : db_(db), table_(table), statement_(db.prepare(insert_sql(table), "cannot write the map")) {}

  RowWriter& integer(std::int64_t value) { return check(sqlite3_bind_int64(statement(), next(), value)); }
  RowWriter& real(double value) { return check(sqlite3_bind_double(statement(), next(), value)); }
  RowWriter& optional_integer(std::optional<std::int64_t> value) {
    return value ? integer(*value) : check(sqlite3_bind_null(statement(), next()));
  }
  RowWriter& optional_real(std::optional<double> value) {
    return value ? real(*value) : check(sqlite3_bind_null(statement(), next()));
  }
  RowWriter& text(std::string_view value) {
    return check(sqlite3_bind_text64(statement(), next(), value.data(), value.size(), SQLITE_STATIC, SQLITE_UTF8));
  }
  // An empty span may have no data(), which SQLite would bind as NULL rather than as an
  // empty blob.
  RowWriter& blob(std::span<const std::uint8_t> bytes) {
    if (bytes.empty()) return check(sqlite3_bind_zeroblob64(statement(), next(), 0));
    return check(sqlite3_bind_blob64(statement(), next(), bytes.data(), bytes.size(), SQLITE_STATIC));
  }
  template <typename Derived>
  RowWriter& matrix(const Eigen::MatrixBase<Derived>& m) {
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
      for (Eigen::Index c = 0; c < m.cols(); ++c) real(m(r, c));
    }
    return *this;
  }

  void insert() {
    if (sqlite3_step(statement_.get()) != SQLITE_DONE) fail();
    sqlite3_reset(statement_.get());
    column_ = 0;
  }

 private:
  sqlite3_stmt* statement() const { return statement_.get(); }
  int next() { return ++column_; }
  RowWriter& check(int status) {
    if (status != SQLITE_OK) fail();
    return *this;
  }
  [[noreturn]] void fail() const { db_.fail("cannot write table " + std::string(table_.name)); }

  Connection& db_;
  const Table& table_;
  Statement statement_;
  int column_ = 0;
};

class RowReader {
 public:
  RowReader(Connection& db, const Table& table)
      : db_(db),
        table_(table),
        statement_(db.prepare(select_sql(table), "cannot read table " + std::string(table.name))) {}

  bool next_row() {
    column_ = 0;
    const int status = sqlite3_step(statement_.get());
    if (status == SQLITE_ROW) return true;
    if (status != SQLITE_DONE) db_.fail("cannot read table " + std::string(table_.name));
    return false;
  }

  std::int64_t integer() {
    expect(SQLITE_INTEGER, "an integer");
    return sqlite3_column_int64(statement_.get(), column_++);
  }
  std::int32_t integer32() {
    const std::int64_t value = integer();
    if (value < std::numeric_limits<std::int32_t>::min() || value > std::numeric_limits<std::int32_t>::max()) {
      damaged(column_ - 1, std::to_string(value) + " does not fit 32 bits");
    }
    return static_cast<std::int32_t>(value);
  }
  std::optional<std::int64_t> optional_integer() {
    if (sqlite3_column_type(statement_.get(), column_) == SQLITE_NULL) {
      ++column_;
      return std::nullopt;
    }
    return integer();
  }
  // Integers too: a hand-edited row may hold 1 for 1.0.
  double real() {
    const int type = sqlite3_column_type(statement_.get(), column_);
    if (type != SQLITE_FLOAT && type != SQLITE_INTEGER) damaged(column_, "holds " + type_name(type) + ", not a number");
    return sqlite3_column_double(statement_.get(), column_++);
  }
  std::optional<double> optional_real() {
    if (sqlite3_column_type(statement_.get(), column_) == SQLITE_NULL) {
      ++column_;
      return std::nullopt;
    }
    return real();
  }
  std::string text() {
    expect(SQLITE_TEXT, "text");
    const auto* bytes = reinterpret_cast<const char*>(sqlite3_column_text(statement_.get(), column_));
    const int size = sqlite3_column_bytes(statement_.get(), column_++);
    return std::string(bytes, static_cast<std::size_t>(size));
  }
  Descriptor descriptor() {
    expect(SQLITE_BLOB, "a blob");
    const int size = sqlite3_column_bytes(statement_.get(), column_);
    if (size != static_cast<int>(sizeof(Descriptor))) {
      inconsistent(column_, "is " + std::to_string(size) + " bytes, a descriptor has " +
                                std::to_string(sizeof(Descriptor)));
    }
    Descriptor descriptor;
    std::memcpy(descriptor.data(), sqlite3_column_blob(statement_.get(), column_++), descriptor.size());
    return descriptor;
  }
  // A blob of `count` 3-vectors (vectors_from_bytes); its length is checked before a byte
  // is read, so that a cut or padded blob is an error rather than a read past its end.
  std::vector<Eigen::Vector3f> vectors(std::int64_t count) {
    expect(SQLITE_BLOB, "a blob");
    const std::int64_t size = sqlite3_column_bytes(statement_.get(), column_);
    const auto per_vector = static_cast<std::int64_t>(kBytesPerVector);
    if (count < 0 || size % per_vector != 0 || size / per_vector != count) {
      inconsistent(column_, "is " + std::to_string(size) + " bytes, where point_count " + std::to_string(count) +
                                " needs " + std::to_string(count) + " x " + std::to_string(per_vector));
    }
    const auto* bytes = static_cast<const std::uint8_t*>(sqlite3_column_blob(statement_.get(), column_++));
    return vectors_from_bytes(std::span(bytes, static_cast<std::size_t>(size)));
  }
  template <int Rows, int Cols>
  Eigen::Matrix<double, Rows, Cols> matrix() {
    Eigen::Matrix<double, Rows, Cols> m;
    for (int r = 0; r < Rows; ++r) {
      for (int c = 0; c < Cols; ++c) m(r, c) = real();
    }
    return m;
  }

  // "table features, row keyframe_id 3 idx 5, column descriptor": where a problem is.
  std::string where(int column) const {
    std::string row;
    for (int i = 0; i < table_.key_columns; ++i) {
      const auto* value = reinterpret_cast<const char*>(sqlite3_column_text(statement_.get(), i));
      row += (i ? " " : "") + table_.columns[static_cast<std::size_t>(i)].name + " " + (value ? value : "NULL");
    }
    return "table " + std::string(table_.name) + (row.empty() ? "" : ", row " + row) + ", column " +
           table_.columns[static_cast<std::size_t>(column)].name;
  }
  [[noreturn]] void damaged(int column, const std::string& problem) const {
    db_.error("the map is damaged: " + where(column) + " " + problem);
  }
  [[noreturn]] void inconsistent(int column, const std::string& problem) const {
    db_.error("inconsistent map: " + where(column) + " " + problem);
  }
  int last_column() const { return column_ - 1; }

 private:
  static std::string type_name(int type) {
    switch (type) {
      case SQLITE_INTEGER: return "an integer";
      case SQLITE_FLOAT: return "a number";
      case SQLITE_TEXT: return "text";
      case SQLITE_BLOB: return "a blob";
      default: return "NULL";
    }
  }
  void expect(int type, std::string_view what) {
    const int actual = sqlite3_column_type(statement_.get(), column_);
    if (actual != type) damaged(column_, "holds " + type_name(actual) + ", not " + std::string(what));
  }

  Connection& db_;
  const Table& table_;
  Statement statement_;
  int column_ = 0;
};

// ---------------------------------------------------------------------------------------
// The checksum of a map's values.

// Chains splitmix64's finalizer, a bijection, over the bits of every value: a change to any
// single value always changes the result, and several changes cancel out with odds of
// about 2^-64. Lengths go in too, so that values cannot move between entries unnoticed.
class Checksum {
 public:
  void add(std::uint64_t word) { state_ = mix(state_ ^ word); }
  void add(std::int64_t value) { add(static_cast<std::uint64_t>(value)); }
  void add(double value) { add(std::bit_cast<std::uint64_t>(value)); }
  void add(float value) { add(std::uint64_t{std::bit_cast<std::uint32_t>(value)}); }
  void add(std::span<const std::uint8_t> bytes) {
    add(std::uint64_t{bytes.size()});
    for (std::size_t i = 0; i < bytes.size(); i += 8) {
      std::uint64_t word = 0;
      std::memcpy(&word, bytes.data() + i, std::min<std::size_t>(8, bytes.size() - i));
      add(word);
    }
  }
  void add(std::string_view text) { add(std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size())); }
  template <typename Derived>
  void add(const Eigen::MatrixBase<Derived>& m) {
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
      for (Eigen::Index c = 0; c < m.cols(); ++c) add(static_cast<typename Derived::Scalar>(m(r, c)));
    }
  }

  std::int64_t value() const { return static_cast<std::int64_t>(state_); }

 private:
  static std::uint64_t mix(std::uint64_t x) {
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
  }

  std::uint64_t state_ = static_cast<std::uint64_t>(kApplicationId);
};

void add_camera(Checksum& sum, const camera::Intrinsics& camera) {
  sum.add(camera::to_string(camera.model));
  sum.add(std::int64_t{camera.width});
  sum.add(std::int64_t{camera.height});
  for (const double value : {camera.fx, camera.fy, camera.cx, camera.cy}) sum.add(value);
  for (const double value : camera.k) sum.add(value);
  for (const double value : {camera.p1, camera.p2, camera.codx, camera.cody, camera.metric_radius}) sum.add(value);
}

void add_keyframe(Checksum& sum, const Keyframe& keyframe) {
  sum.add(keyframe.id);
  sum.add(keyframe.timestamp_s);
  sum.add(to_string(keyframe.layer));
  sum.add(keyframe.w_T_c.matrix());
  sum.add(std::uint64_t{keyframe.features.size()});
  for (const Feature& feature : keyframe.features) {
    sum.add(feature.uv_px);
    sum.add(feature.xy);
    sum.add(feature.depth_m);
    sum.add(std::int64_t{feature.octave});
    sum.add(feature.angle_deg);
    sum.add(feature.descriptor);
    sum.add(feature.point);
  }
}

void add_enrichment(Checksum& sum, const Enrichment& enrichment) {
  const DenseCloud& cloud = enrichment.cloud;
  sum.add(cloud.voxel_m);
  sum.add(std::uint64_t{cloud.points_w.size()});
  for (const Eigen::Vector3f& point : cloud.points_w) sum.add(point);
  sum.add(std::uint64_t{cloud.normals_w.size()});
  for (const Eigen::Vector3f& normal : cloud.normals_w) sum.add(normal);
  sum.add(std::uint64_t{enrichment.ground.has_value()});
  if (const std::optional<GroundPlane>& ground = enrichment.ground) {
    sum.add(ground->normal_w);
    sum.add(ground->offset_m);
    sum.add(ground->rms_m);
    sum.add(ground->inliers);
    sum.add(std::uint64_t{ground->gravity_angle_rad.has_value()});
    if (ground->gravity_angle_rad) sum.add(*ground->gravity_angle_rad);
  }
  sum.add(std::uint64_t{enrichment.machines.size()});
  for (const Machine& machine : enrichment.machines) {
    sum.add(machine.name);
    sum.add(machine.model);
    sum.add(machine.map_T_machine.matrix());
    sum.add(machine.fitness);
    sum.add(machine.rmse_m);
    sum.add(machine.covariance);
  }
  sum.add(std::uint64_t{enrichment.waypoints.size()});
  for (const Waypoint& waypoint : enrichment.waypoints) {
    sum.add(waypoint.machine);
    sum.add(waypoint.name);
    sum.add(to_string(waypoint.kind));
    sum.add(waypoint.machine_T_waypoint.matrix());
    sum.add(waypoint.map_T_waypoint.matrix());
    sum.add(waypoint.tolerance_m);
    sum.add(waypoint.tolerance_rad);
  }
}

// Of the values a file of format `version` holds: a version-1 file's checksum covers no
// enrichment.
std::int64_t checksum(const Map& map, int version) {
  Checksum sum;
  add_camera(sum, map.camera);
  sum.add(std::uint64_t{map.keyframes.size()});
  for (const Keyframe& keyframe : map.keyframes) add_keyframe(sum, keyframe);
  sum.add(std::uint64_t{map.points.size()});
  for (const MapPoint& point : map.points) {
    sum.add(point.id);
    sum.add(point.position_w);
    sum.add(point.descriptor);
    sum.add(to_string(point.layer));
    sum.add(point.reference_keyframe);
  }
  sum.add(std::uint64_t{map.links.size()});
  for (const Link& link : map.links) {
    sum.add(link.from);
    sum.add(link.to);
    sum.add(to_string(link.kind));
    sum.add(link.from_T_to.matrix());
    sum.add(link.information);
  }
  sum.add(std::uint64_t{map.metadata.size()});
  for (const auto& [key, value] : map.metadata) {
    sum.add(key);
    sum.add(value);
  }
  if (version >= 2) add_enrichment(sum, map.enrichment);
  return sum.value();
}

// ---------------------------------------------------------------------------------------
// The rules every map follows, checked before a save (so that a save never writes a file
// that a load refuses) and after a load.

std::string keyframe_name(KeyframeId id) { return "keyframe " + std::to_string(id); }

template <typename Entry>
bool has_id(const std::vector<Entry>& entries, std::int64_t id) {
  const auto found = std::lower_bound(entries.begin(), entries.end(), id,
                                      [](const Entry& entry, std::int64_t value) { return entry.id < value; });
  return found != entries.end() && found->id == id;
}

// Ids increase strictly, so that lookups can bisect and a load, which reads in id order,
// gives the same vector back.
template <typename Entry>
std::optional<std::string> misordered_id(const std::vector<Entry>& entries, std::string_view what) {
  for (std::size_t i = 1; i < entries.size(); ++i) {
    if (entries[i].id <= entries[i - 1].id) {
      return std::string(what) + " are not in increasing id order: " + std::to_string(entries[i].id) + " follows " +
             std::to_string(entries[i - 1].id);
    }
  }
  return std::nullopt;
}

// The names in these messages are built only for a problem: a map has a million features.
std::optional<std::string> feature_problem(const Map& map, const Keyframe& keyframe, std::size_t index) {
  const Feature& feature = keyframe.features[index];
  const auto name = [&] { return keyframe_name(keyframe.id) + "'s feature " + std::to_string(index); };
  if (!feature.uv_px.allFinite() || !feature.xy.allFinite() || !std::isfinite(feature.depth_m) ||
      !std::isfinite(feature.angle_deg)) {
    return name() + " has a value that is not finite";
  }
  if (feature.point != kNoPoint && !has_id(map.points, feature.point)) {
    return name() + " observes point " + std::to_string(feature.point) + ", which is not in the map";
  }
  return std::nullopt;
}

std::optional<std::string> keyframe_problem(const Map& map, const Keyframe& keyframe) {
  if (!std::isfinite(keyframe.timestamp_s)) return keyframe_name(keyframe.id) + "'s timestamp is not finite";
  if (!keyframe.w_T_c.matrix().allFinite()) return keyframe_name(keyframe.id) + "'s pose w_T_c is not finite";
  for (std::size_t i = 0; i < keyframe.features.size(); ++i) {
    if (auto problem = feature_problem(map, keyframe, i)) return problem;
  }
  return std::nullopt;
}

std::optional<std::string> point_problem(const Map& map, const MapPoint& point) {
  const auto name = [&] { return "point " + std::to_string(point.id); };
  if (point.id == kNoPoint) return name() + ": the id stands for \"no point\" in features";
  if (!point.position_w.allFinite()) return name() + "'s position is not finite";
  if (!has_id(map.keyframes, point.reference_keyframe)) {
    return name() + "'s reference keyframe " + std::to_string(point.reference_keyframe) + " is not in the map";
  }
  return std::nullopt;
}

std::optional<std::string> link_problem(const Map& map, const Link& link, std::size_t index) {
  const auto name = [&] { return "link " + std::to_string(index) + " (" + std::string(to_string(link.kind)) + ")"; };
  for (const KeyframeId end : {link.from, link.to}) {
    if (!has_id(map.keyframes, end)) return name() + " names " + keyframe_name(end) + ", which is not in the map";
  }
  if (!link.from_T_to.matrix().allFinite()) return name() + "'s pose from_T_to is not finite";
  if (!link.information.allFinite()) return name() + "'s information is not finite";
  return std::nullopt;
}

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", value);
  return text;
}

bool is_finite_and_not_negative(double value) { return std::isfinite(value) && value >= 0.0; }

// What keeps `v` from being a direction, to follow its name. Unit within 1e-4: a normal
// normalized in double and rounded to floats is within 1e-7 of unit, one normalized in
// float within a few 1e-7, and anything that is no direction is far off.
template <typename Derived>
std::optional<std::string> direction_problem(const Eigen::MatrixBase<Derived>& v) {
  if (!v.allFinite()) return " is not finite";
  const double length = v.template cast<double>().norm();
  if (std::abs(length - 1.0) > 1e-4) return " is not a unit vector (its length is " + number(length) + ")";
  return std::nullopt;
}

std::optional<std::string> cloud_problem(const DenseCloud& cloud) {
  if (!is_finite_and_not_negative(cloud.voxel_m)) {
    return "the cloud's voxel_m " + number(cloud.voxel_m) + " is not a size (finite, >= 0)";
  }
  if (cloud.points_w.size() != cloud.normals_w.size()) {
    return "the cloud has " + std::to_string(cloud.points_w.size()) + " points but " +
           std::to_string(cloud.normals_w.size()) + " normals";
  }
  if (!cloud.points_w.empty() && cloud.voxel_m == 0.0) {
    return "the cloud has " + std::to_string(cloud.points_w.size()) + " points but voxel_m 0, an empty cloud's";
  }
  for (std::size_t i = 0; i < cloud.points_w.size(); ++i) {
    if (!cloud.points_w[i].allFinite()) return "the cloud's point " + std::to_string(i) + " is not finite";
    if (auto problem = direction_problem(cloud.normals_w[i])) {
      return "the cloud's normal " + std::to_string(i) + *problem;
    }
  }
  return std::nullopt;
}

std::optional<std::string> ground_problem(const GroundPlane& ground) {
  if (auto problem = direction_problem(ground.normal_w)) return "the ground plane's normal_w" + *problem;
  if (!std::isfinite(ground.offset_m)) return "the ground plane's offset_m is not finite";
  if (!is_finite_and_not_negative(ground.rms_m)) {
    return "the ground plane's rms_m " + number(ground.rms_m) + " is not a distance (finite, >= 0)";
  }
  if (ground.inliers < 0) return "the ground plane's inliers " + std::to_string(ground.inliers) + " is negative";
  if (const std::optional<double> angle_rad = ground.gravity_angle_rad;
      angle_rad && !(*angle_rad >= 0.0 && *angle_rad <= std::numbers::pi)) {
    return "the ground plane's gravity_angle_rad " + number(*angle_rad) + " is not an angle in [0, pi]";
  }
  return std::nullopt;
}

// `named` holds the names of the machines before `index`, with their places; the machine's
// own goes in.
std::optional<std::string> machine_problem(const Machine& machine, std::size_t index,
                                           std::map<std::string_view, std::size_t>& named) {
  const auto name = [&] { return "machine " + std::to_string(index) + " (\"" + machine.name + "\")"; };
  if (machine.name.empty()) return "machine " + std::to_string(index) + " has an empty name";
  if (const auto [earlier, added] = named.emplace(machine.name, index); !added) {
    return name() + " has the name of machine " + std::to_string(earlier->second);
  }
  if (!machine.map_T_machine.matrix().allFinite()) return name() + "'s pose map_T_machine is not finite";
  if (!(machine.fitness >= 0.0 && machine.fitness <= 1.0)) {
    return name() + "'s fitness " + number(machine.fitness) + " is not in [0, 1]";
  }
  if (!is_finite_and_not_negative(machine.rmse_m)) {
    return name() + "'s rmse_m " + number(machine.rmse_m) + " is not a distance (finite, >= 0)";
  }
  if (!machine.covariance.allFinite()) return name() + "'s covariance is not finite";
  return std::nullopt;
}

using WaypointNames = std::map<std::pair<std::string_view, std::string_view>, std::size_t>;

// `named` holds the (machine, name) of the waypoints before `index`, with their places; the
// waypoint's own goes in.
std::optional<std::string> waypoint_problem(const Waypoint& waypoint, std::size_t index,
                                            const std::map<std::string_view, std::size_t>& machines,
                                            WaypointNames& named) {
  const auto name = [&] {
    return "waypoint " + std::to_string(index) + " (\"" + waypoint.name + "\" of machine \"" + waypoint.machine + "\")";
  };
  if (waypoint.name.empty()) return name() + " has an empty name";
  if (!machines.contains(waypoint.machine)) return name() + " names a machine that is not in the map";
  const WaypointNames::key_type key(waypoint.machine, waypoint.name);
  if (const auto [earlier, added] = named.emplace(key, index); !added) {
    return name() + " has the name of waypoint " + std::to_string(earlier->second) + " of the same machine";
  }
  if (!waypoint.machine_T_waypoint.matrix().allFinite()) return name() + "'s pose machine_T_waypoint is not finite";
  if (!waypoint.map_T_waypoint.matrix().allFinite()) return name() + "'s pose map_T_waypoint is not finite";
  if (!is_finite_and_not_negative(waypoint.tolerance_m)) {
    return name() + "'s tolerance_m " + number(waypoint.tolerance_m) + " is not a distance (finite, >= 0)";
  }
  if (!is_finite_and_not_negative(waypoint.tolerance_rad)) {
    return name() + "'s tolerance_rad " + number(waypoint.tolerance_rad) + " is not an angle (finite, >= 0)";
  }
  return std::nullopt;
}

std::optional<std::string> enrichment_problem(const Enrichment& enrichment) {
  if (auto problem = cloud_problem(enrichment.cloud)) return problem;
  if (enrichment.ground) {
    if (auto problem = ground_problem(*enrichment.ground)) return problem;
  }
  std::map<std::string_view, std::size_t> machines;
  for (std::size_t i = 0; i < enrichment.machines.size(); ++i) {
    if (auto problem = machine_problem(enrichment.machines[i], i, machines)) return problem;
  }
  WaypointNames waypoints;
  for (std::size_t i = 0; i < enrichment.waypoints.size(); ++i) {
    if (auto problem = waypoint_problem(enrichment.waypoints[i], i, machines, waypoints)) return problem;
  }
  return std::nullopt;
}

std::optional<std::string> map_problem(const Map& map) {
  if (auto problem = misordered_id(map.keyframes, "keyframes")) return problem;
  if (auto problem = misordered_id(map.points, "points")) return problem;
  for (const Keyframe& keyframe : map.keyframes) {
    if (auto problem = keyframe_problem(map, keyframe)) return problem;
  }
  for (const MapPoint& point : map.points) {
    if (auto problem = point_problem(map, point)) return problem;
  }
  for (std::size_t i = 0; i < map.links.size(); ++i) {
    if (auto problem = link_problem(map, map.links[i], i)) return problem;
  }
  return enrichment_problem(map.enrichment);
}

// Throws "<path>: <context>: <problem>" for the first rule `map` breaks.
void check_map(const Map& map, const fs::path& path, std::string_view context) {
  camera::validate(map.camera, path.string() + ": " + std::string(context) + ": camera");
  if (auto problem = map_problem(map)) throw Error(path.string() + ": " + std::string(context) + ": " + *problem);
}

// ---------------------------------------------------------------------------------------
// Writing.

void write_camera(Connection& db, const camera::Intrinsics& camera) {
  RowWriter row(db, camera_table());
  row.text(camera::to_string(camera.model)).integer(camera.width).integer(camera.height);
  row.real(camera.fx).real(camera.fy).real(camera.cx).real(camera.cy);
  for (const double k : camera.k) row.real(k);
  row.real(camera.p1).real(camera.p2).real(camera.codx).real(camera.cody).real(camera.metric_radius);
  row.insert();
}

void write_keyframes(Connection& db, const std::vector<Keyframe>& keyframes) {
  RowWriter keyframe_row(db, keyframes_table());
  RowWriter feature_row(db, features_table());
  for (const Keyframe& keyframe : keyframes) {
    keyframe_row.integer(keyframe.id).real(keyframe.timestamp_s).text(to_string(keyframe.layer));
    keyframe_row.matrix(keyframe.w_T_c.matrix()).insert();
    for (std::size_t i = 0; i < keyframe.features.size(); ++i) {
      const Feature& f = keyframe.features[i];
      feature_row.integer(keyframe.id).integer(static_cast<std::int64_t>(i));
      feature_row.real(f.uv_px.x()).real(f.uv_px.y()).real(f.xy.x()).real(f.xy.y()).real(f.depth_m);
      feature_row.integer(f.octave).real(f.angle_deg).blob(f.descriptor);
      feature_row.optional_integer(f.point == kNoPoint ? std::nullopt : std::optional(f.point)).insert();
    }
  }
}

void write_points(Connection& db, const std::vector<MapPoint>& points) {
  RowWriter row(db, points_table());
  for (const MapPoint& point : points) {
    row.integer(point.id).matrix(point.position_w.transpose()).blob(point.descriptor);
    row.text(to_string(point.layer)).integer(point.reference_keyframe).insert();
  }
}

void write_links(Connection& db, const std::vector<Link>& links) {
  RowWriter row(db, links_table());
  for (std::size_t i = 0; i < links.size(); ++i) {
    const Link& link = links[i];
    row.integer(static_cast<std::int64_t>(i)).integer(link.from).integer(link.to).text(to_string(link.kind));
    row.matrix(link.from_T_to.matrix()).matrix(link.information).insert();
  }
}

void write_metadata(Connection& db, const std::map<std::string, std::string>& metadata) {
  RowWriter row(db, metadata_table());
  for (const auto& [key, value] : metadata) row.text(key).text(value).insert();
}

void write_cloud(Connection& db, const DenseCloud& cloud) {
  const std::vector<std::uint8_t> points = vectors_to_bytes(cloud.points_w);
  const std::vector<std::uint8_t> normals = vectors_to_bytes(cloud.normals_w);
  RowWriter row(db, cloud_table());
  row.real(cloud.voxel_m).integer(static_cast<std::int64_t>(cloud.points_w.size())).blob(points).blob(normals);
  row.insert();
}

void write_ground(Connection& db, const std::optional<GroundPlane>& ground) {
  if (!ground) return;
  RowWriter row(db, ground_table());
  row.matrix(ground->normal_w.transpose()).real(ground->offset_m).real(ground->rms_m).integer(ground->inliers);
  row.optional_real(ground->gravity_angle_rad).insert();
}

void write_machines(Connection& db, const std::vector<Machine>& machines) {
  RowWriter row(db, machines_table());
  for (std::size_t i = 0; i < machines.size(); ++i) {
    const Machine& machine = machines[i];
    row.integer(static_cast<std::int64_t>(i)).text(machine.name).text(machine.model);
    row.matrix(machine.map_T_machine.matrix()).real(machine.fitness).real(machine.rmse_m);
    row.matrix(machine.covariance).insert();
  }
}

void write_waypoints(Connection& db, const std::vector<Waypoint>& waypoints) {
  RowWriter row(db, waypoints_table());
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const Waypoint& waypoint = waypoints[i];
    row.integer(static_cast<std::int64_t>(i)).text(waypoint.machine).text(waypoint.name).text(to_string(waypoint.kind));
    row.matrix(waypoint.machine_T_waypoint.matrix()).matrix(waypoint.map_T_waypoint.matrix());
    row.real(waypoint.tolerance_m).real(waypoint.tolerance_rad).insert();
  }
}

// The temporary is not the map until it is renamed, so it needs neither a rollback journal
// nor syncs of its own: one fsync after the close makes it durable before it replaces the
// map. A fixed page size keeps the bytes the same whatever SQLite's compiled-in default.
void write_map(Connection& db, const Map& map) {
  db.execute("PRAGMA page_size = 4096; PRAGMA journal_mode = OFF; PRAGMA synchronous = OFF; BEGIN;");
  db.execute("PRAGMA application_id = " + std::to_string(kApplicationId) +
             "; PRAGMA user_version = " + std::to_string(kMapFormatVersion) + ";");
  std::string schema;
  for (const Table* table : tables_of(kMapFormatVersion)) schema += create_sql(*table);
  db.execute(schema);
  write_camera(db, map.camera);
  write_keyframes(db, map.keyframes);
  write_points(db, map.points);
  write_links(db, map.links);
  write_metadata(db, map.metadata);
  write_cloud(db, map.enrichment.cloud);
  write_ground(db, map.enrichment.ground);
  write_machines(db, map.enrichment.machines);
  write_waypoints(db, map.enrichment.waypoints);
  RowWriter(db, checksum_table()).integer(checksum(map, kMapFormatVersion)).insert();
  db.execute("COMMIT;");
}

// The temporary a save builds; it removes itself unless it became the map.
class TemporaryFile {
 public:
  explicit TemporaryFile(fs::path path) : path_(std::move(path)) {
    // A leftover of a killed save whose process id this one reuses.
    std::error_code ignored;
    fs::remove(path_, ignored);
  }
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  ~TemporaryFile() {
    if (path_.empty()) return;
    std::error_code ignored;
    fs::remove(path_, ignored);
  }

  const fs::path& path() const { return path_; }

  void rename_over(const fs::path& target) {
    std::error_code error;
    fs::rename(path_, target, error);
    if (error) throw Error(target.string() + ": cannot replace the map: " + error.message());
    path_.clear();
  }

 private:
  fs::path path_;
};

// Flushes `file` to the disk; a failure is `target`'s.
void sync_file(const fs::path& file, const fs::path& target) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  const bool synced = fd >= 0 && ::fsync(fd) == 0;
  const int reason = errno;
  if (fd >= 0) ::close(fd);
  if (!synced) throw Error(target.string() + ": cannot flush the map to the disk: " + std::strerror(reason));
}

// Makes the rename itself survive a power cut. Best effort: the map is already replaced
// when this runs, and some file systems refuse to sync a folder.
void sync_folder(const fs::path& folder) {
  const int fd = ::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

// ---------------------------------------------------------------------------------------
// Reading.

template <typename Enum>
Enum parse_name(RowReader& row, std::initializer_list<Enum> values, std::string_view what) {
  const std::string name = row.text();
  for (const Enum value : values) {
    if (to_string(value) == name) return value;
  }
  row.inconsistent(row.last_column(), "names an unknown " + std::string(what) + " \"" + name + "\"");
}

Layer read_layer(RowReader& row) { return parse_name(row, {Layer::prior, Layer::temporary}, "layer"); }

LinkKind read_kind(RowReader& row) {
  return parse_name(row, {LinkKind::neighbour, LinkKind::loop, LinkKind::layer}, "link kind");
}

WaypointKind read_waypoint_kind(RowReader& row) {
  return parse_name(row, {WaypointKind::approach, WaypointKind::milestone, WaypointKind::insertion}, "waypoint kind");
}

Eigen::Isometry3d read_pose(RowReader& row) {
  Eigen::Isometry3d pose;
  pose.matrix() = row.matrix<4, 4>();
  return pose;
}

camera::Intrinsics read_camera(Connection& db) {
  RowReader row(db, camera_table());
  if (!row.next_row()) db.error("inconsistent map: table camera has no row");
  camera::Intrinsics camera;
  const std::string model = row.text();
  try {
    camera.model = camera::parse_lens_model(model);
  } catch (const Error& error) {
    row.inconsistent(0, std::string("names an ") + error.what());
  }
  camera.width = row.integer32();
  camera.height = row.integer32();
  camera.fx = row.real();
  camera.fy = row.real();
  camera.cx = row.real();
  camera.cy = row.real();
  for (double& k : camera.k) k = row.real();
  camera.p1 = row.real();
  camera.p2 = row.real();
  camera.codx = row.real();
  camera.cody = row.real();
  camera.metric_radius = row.real();
  if (row.next_row()) db.error("inconsistent map: table camera has more than one row");
  return camera;
}

std::vector<Keyframe> read_keyframes(Connection& db) {
  std::vector<Keyframe> keyframes;
  RowReader row(db, keyframes_table());
  while (row.next_row()) {
    Keyframe& keyframe = keyframes.emplace_back();
    keyframe.id = row.integer();
    keyframe.timestamp_s = row.real();
    keyframe.layer = read_layer(row);
    keyframe.w_T_c = read_pose(row);
  }
  return keyframes;
}

Feature read_feature(RowReader& row) {
  Feature f;
  f.uv_px.x() = static_cast<float>(row.real());
  f.uv_px.y() = static_cast<float>(row.real());
  f.xy.x() = static_cast<float>(row.real());
  f.xy.y() = static_cast<float>(row.real());
  f.depth_m = static_cast<float>(row.real());
  f.octave = row.integer32();
  f.angle_deg = static_cast<float>(row.real());
  f.descriptor = row.descriptor();
  const std::optional<PointId> point = row.optional_integer();
  if (point == kNoPoint) row.inconsistent(row.last_column(), "holds -1, which a map writes as NULL");
  f.point = point.value_or(kNoPoint);
  return f;
}

// One pass over the features in the order they were written, beside the keyframes in id
// order.
void read_features(Connection& db, std::vector<Keyframe>& keyframes) {
  RowReader row(db, features_table());
  auto keyframe = keyframes.begin();
  std::optional<KeyframeId> previous;
  while (row.next_row()) {
    const KeyframeId id = row.integer();
    if (previous && id < *previous) {
      row.inconsistent(0, "comes after the features of " + keyframe_name(*previous) +
                              ": features are not grouped by keyframe in id order");
    }
    previous = id;
    while (keyframe != keyframes.end() && keyframe->id < id) ++keyframe;
    if (keyframe == keyframes.end() || keyframe->id != id) {
      row.inconsistent(0, "names " + keyframe_name(id) + ", which is not in the map");
    }
    if (row.integer() != static_cast<std::int64_t>(keyframe->features.size())) {
      row.inconsistent(1, "is out of sequence: " + keyframe_name(id) + " has " +
                              std::to_string(keyframe->features.size()) + " features before it");
    }
    keyframe->features.push_back(read_feature(row));
  }
}

std::vector<MapPoint> read_points(Connection& db) {
  std::vector<MapPoint> points;
  RowReader row(db, points_table());
  while (row.next_row()) {
    MapPoint& point = points.emplace_back();
    point.id = row.integer();
    point.position_w = row.matrix<1, 3>().transpose();
    point.descriptor = row.descriptor();
    point.layer = read_layer(row);
    point.reference_keyframe = row.integer();
  }
  return points;
}

// The rows of links, machines and waypoints are numbered 0, 1, 2, ... by their place, their
// first column.
void check_place(RowReader& row, std::size_t before, std::string_view what) {
  if (row.integer() != static_cast<std::int64_t>(before)) {
    row.inconsistent(0, "skips a " + std::string(what) + ": " + std::to_string(before) + " " + std::string(what) +
                            "s come before it");
  }
}

std::vector<Link> read_links(Connection& db) {
  std::vector<Link> links;
  RowReader row(db, links_table());
  while (row.next_row()) {
    check_place(row, links.size(), "link");
    Link& link = links.emplace_back();
    link.from = row.integer();
    link.to = row.integer();
    link.kind = read_kind(row);
    link.from_T_to = read_pose(row);
    link.information = row.matrix<6, 6>();
  }
  return links;
}

std::map<std::string, std::string> read_metadata(Connection& db) {
  std::map<std::string, std::string> metadata;
  RowReader row(db, metadata_table());
  while (row.next_row()) {
    std::string key = row.text();
    metadata.emplace(std::move(key), row.text());
  }
  return metadata;
}

DenseCloud read_cloud(Connection& db) {
  RowReader row(db, cloud_table());
  if (!row.next_row()) db.error("inconsistent map: table cloud has no row");
  DenseCloud cloud;
  cloud.voxel_m = row.real();
  const std::int64_t count = row.integer();
  cloud.points_w = row.vectors(count);
  cloud.normals_w = row.vectors(count);
  if (row.next_row()) db.error("inconsistent map: table cloud has more than one row");
  return cloud;
}

std::optional<GroundPlane> read_ground(Connection& db) {
  RowReader row(db, ground_table());
  if (!row.next_row()) return std::nullopt;
  GroundPlane ground;
  ground.normal_w = row.matrix<1, 3>().transpose();
  ground.offset_m = row.real();
  ground.rms_m = row.real();
  ground.inliers = row.integer();
  ground.gravity_angle_rad = row.optional_real();
  if (row.next_row()) db.error("inconsistent map: table ground has more than one row");
  return ground;
}

std::vector<Machine> read_machines(Connection& db) {
  std::vector<Machine> machines;
  RowReader row(db, machines_table());
  while (row.next_row()) {
    check_place(row, machines.size(), "machine");
    Machine& machine = machines.emplace_back();
    machine.name = row.text();
    machine.model = row.text();
    machine.map_T_machine = read_pose(row);
    machine.fitness = row.real();
    machine.rmse_m = row.real();
    machine.covariance = row.matrix<6, 6>();
  }
  return machines;
}

std::vector<Waypoint> read_waypoints(Connection& db) {
  std::vector<Waypoint> waypoints;
  RowReader row(db, waypoints_table());
  while (row.next_row()) {
    check_place(row, waypoints.size(), "waypoint");
    Waypoint& waypoint = waypoints.emplace_back();
    waypoint.machine = row.text();
    waypoint.name = row.text();
    waypoint.kind = read_waypoint_kind(row);
    waypoint.machine_T_waypoint = read_pose(row);
    waypoint.map_T_waypoint = read_pose(row);
    waypoint.tolerance_m = row.real();
    waypoint.tolerance_rad = row.real();
  }
  return waypoints;
}

std::int64_t read_checksum(Connection& db) {
  RowReader row(db, checksum_table());
  if (!row.next_row()) db.error("inconsistent map: table checksum has no row");
  const std::int64_t value = row.integer();
  if (row.next_row()) db.error("inconsistent map: table checksum has more than one row");
  return value;
}

// The header's marks, read before anything else so that another file gets named for what
// it is rather than for the tables it lacks; the file's format version.
int check_identity(Connection& db) {
  const std::int64_t application_id = db.query_integer("PRAGMA application_id");
  if (application_id != kApplicationId) {
    char hex[16];
    std::snprintf(hex, sizeof hex, "0x%08llX", static_cast<unsigned long long>(application_id & 0xffffffff));
    db.error(std::string("is an SQLite file but not a vkloco map (application_id ") + hex +
             ", a map has 0x564B4C4D \"VKLM\")");
  }
  const std::int64_t version = db.query_integer("PRAGMA user_version");
  if (version > kMapFormatVersion) {
    db.error("format version " + std::to_string(version) + ", this build reads up to " +
             std::to_string(kMapFormatVersion));
  }
  if (version < 1) db.error("format version " + std::to_string(version) + " is not a vkloco map version");
  return static_cast<int>(version);
}

void check_integrity(Connection& db) {
  const std::vector<std::string> findings = db.query_texts("PRAGMA quick_check");
  if (findings.size() != 1 || findings[0] != "ok") {
    db.error("the map is damaged (integrity check: " + (findings.empty() ? "no answer" : findings[0]) + ")");
  }
}

void check_tables(Connection& db, int version) {
  const std::vector<std::string> names = db.query_texts("SELECT name FROM sqlite_schema WHERE type = 'table'");
  const std::set<std::string> present(names.begin(), names.end());
  for (const Table* table : tables_of(version)) {
    if (!present.contains(std::string(table->name))) {
      db.error("is not a complete vkloco map: it has no table \"" + std::string(table->name) + "\"");
    }
  }
}

Map read_map(Connection& db, int version) {
  Map map;
  map.camera = read_camera(db);
  map.keyframes = read_keyframes(db);
  read_features(db, map.keyframes);
  map.points = read_points(db);
  map.links = read_links(db);
  map.metadata = read_metadata(db);
  if (version >= 2) {
    map.enrichment.cloud = read_cloud(db);
    map.enrichment.ground = read_ground(db);
    map.enrichment.machines = read_machines(db);
    map.enrichment.waypoints = read_waypoints(db);
  }
  return map;
}

void require_regular_file(const fs::path& path) {
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (!fs::exists(status)) throw Error(path.string() + ": no such map file");
  if (!fs::is_regular_file(status)) throw Error(path.string() + ": is not a map file (not a regular file)");
}

void require_folder(const fs::path& path) {
  const fs::path folder = path.parent_path();
  std::error_code error;
  if (!folder.empty() && !fs::is_directory(folder, error)) {
    throw Error(path.string() + ": cannot save the map: the folder " + folder.string() + " does not exist");
  }
}

}  // namespace

void save_map(const Map& map, const std::filesystem::path& path) {
  check_map(map, path, "cannot save the map");
  require_folder(path);
  // A map is large (15 MB for 200 keyframes with a cloud): the temporaries of killed saves
  // would fill the disk over a robot's restarts (140 after 200 kills, tools/reliability).
  files::remove_stale_temporaries_beside(path);
  TemporaryFile temporary(files::temporary_path_beside(path));
  {
    Connection db(temporary.path(), SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX, path);
    write_map(db, map);
    db.close();
  }
  sync_file(temporary.path(), path);
  temporary.rename_over(path);
  sync_folder(path.parent_path());
}

Map load_map(const std::filesystem::path& path) {
  require_regular_file(path);
  Connection db(path, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX, path);
  // One read transaction: one lock and one snapshot for the whole load, where each
  // statement on its own would lock, look for a hot journal and revalidate SQLite's page
  // cache again (40 system calls per statement, measured). No memory mapping (PRAGMA
  // mmap_size), although it reads 20% faster: a file truncated while mapped would crash
  // the process with SIGBUS instead of failing the load.
  db.execute("BEGIN", "cannot read the map");
  const int version = check_identity(db);
  check_integrity(db);
  check_tables(db, version);
  Map map = read_map(db, version);
  const std::int64_t saved_checksum = read_checksum(db);
  check_map(map, path, "inconsistent map");
  if (checksum(map, version) != saved_checksum) db.error("the map is damaged: its values do not match their checksum");
  return map;
}

}  // namespace vkloco::slam
