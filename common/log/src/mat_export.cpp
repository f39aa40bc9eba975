#include "hdrive/log/mat_export.h"

#include <matio.h>

#include <memory>
#include <stdexcept>
#include <vector>

namespace hdrive::log {

namespace {

struct MatFileCloser {
  void operator()(mat_t* mat) const noexcept { Mat_Close(mat); }
};
struct MatVarFreer {
  void operator()(matvar_t* var) const noexcept { Mat_VarFree(var); }
};
using MatFile = std::unique_ptr<mat_t, MatFileCloser>;
using MatVar = std::unique_ptr<matvar_t, MatVarFreer>;

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error("hdrive::log: cannot write MAT file '" + path + "': " + what);
}

/// An N x 1 double column; matio copies the data.
matvar_t* make_doubles(const std::vector<double>& values) {
  std::size_t dims[2] = {values.size(), 1};
  return Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims,
                       const_cast<double*>(values.data()), 0);
}

/// An N x 1 cell array of 1 x length char arrays.
matvar_t* make_cells(const std::vector<std::string>& text) {
  std::size_t dims[2] = {text.size(), 1};
  MatVar cells(Mat_VarCreate(nullptr, MAT_C_CELL, MAT_T_CELL, 2, dims, nullptr, 0));
  if (!cells) return nullptr;
  for (std::size_t i = 0; i < text.size(); ++i) {
    std::size_t char_dims[2] = {1, text[i].size()};
    matvar_t* cell = Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UINT8, 2, char_dims,
                                   const_cast<char*>(text[i].data()), 0);
    if (cell == nullptr) return nullptr;
    Mat_VarSetCell(cells.get(), static_cast<int>(i), cell);
  }
  return cells.release();
}

}  // namespace

void export_mat(const LogReader& reader, std::string_view topic, const std::string& path) {
  const TableData table = reader.read(topic);
  std::vector<const char*> names;
  for (const ColumnData& column : table.columns) names.push_back(column.spec.name.c_str());

  std::size_t dims[2] = {1, 1};
  MatVar root(Mat_VarCreateStruct(table.topic.c_str(), 2, dims, names.data(),
                                  static_cast<unsigned>(names.size())));
  if (!root) fail(path, "cannot create struct '" + table.topic + "'");
  for (const ColumnData& column : table.columns) {
    matvar_t* field = column.spec.type == ColumnType::text ? make_cells(column.text)
                                                           : make_doubles(column.values);
    if (field == nullptr) fail(path, "cannot create field '" + column.spec.name + "'");
    Mat_VarSetStructFieldByName(root.get(), column.spec.name.c_str(), 0, field);
  }

  MatFile mat(Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5));
  if (!mat) fail(path, "cannot create the file");
  if (Mat_VarWrite(mat.get(), root.get(), MAT_COMPRESSION_NONE) != 0) {
    fail(path, "writing variable '" + table.topic + "' failed");
  }
}

}  // namespace hdrive::log
