// solver/results/writers.cc: CSV and HDF5 result writers.
#include "solver/results/writers.h"

#include <hdf5.h>

#include <cerrno>
#include <cstring>

#include "core/base/error.h"

namespace netdae::results {

CsvWriter::CsvWriter(const std::string& path) : path_(path) {
  f_ = std::fopen(path.c_str(), "w");
  if (!f_) throw Error("cannot write result file '" + path + "': " + std::strerror(errno));
}

CsvWriter::~CsvWriter() {
  if (f_) std::fclose(f_);
}

void CsvWriter::Begin(const std::vector<compile::OutputSpec>& outputs) {
  std::fputs("time [s]", f_);
  for (const auto& o : outputs) {
    std::fprintf(f_, ",%s", o.name.c_str());
    if (!o.unit.empty() && o.unit != "1") std::fprintf(f_, " [%s]", o.unit.c_str());
  }
  std::fputc('\n', f_);
}

void CsvWriter::Row(double t, const std::vector<double>& values) {
  std::fprintf(f_, "%.17g", t);
  for (double v : values) std::fprintf(f_, ",%.17g", v);
  std::fputc('\n', f_);
}

void CsvWriter::End(bool complete, const std::string& message) {
  if (!complete) {
    std::string one_line = message.substr(0, message.find('\n'));
    std::fprintf(f_, "# incomplete: %s\n", one_line.c_str());
  }
  std::fclose(f_);
  f_ = nullptr;
}

Hdf5Writer::Hdf5Writer(const std::string& path, RunInfo info) : path_(path), info_(std::move(info)) {}

void Hdf5Writer::Begin(const std::vector<compile::OutputSpec>& outputs) {
  outputs_ = outputs;
  columns_.assign(outputs.size(), {});
}

void Hdf5Writer::Row(double t, const std::vector<double>& values) {
  times_.push_back(t);
  for (size_t i = 0; i < values.size(); ++i) columns_[i].push_back(values[i]);
}

namespace {

void StringAttribute(hid_t obj, const char* name, const std::string& value) {
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.empty() ? 1 : value.size());
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t attr = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(attr, type, value.empty() ? "" : value.c_str());
  H5Aclose(attr);
  H5Sclose(space);
  H5Tclose(type);
}

void DoubleAttribute(hid_t obj, const char* name, double value) {
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t attr = H5Acreate2(obj, name, H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(attr, H5T_NATIVE_DOUBLE, &value);
  H5Aclose(attr);
  H5Sclose(space);
}

void Dataset(hid_t file, const std::string& name, const std::vector<double>& data, const std::string& unit) {
  const hsize_t n = data.size();
  hid_t space = H5Screate_simple(1, &n, nullptr);
  // Names contain dots ("J1.w"), never slashes, so each is one dataset at the root.
  hid_t ds = H5Dcreate2(file, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (n) H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
  StringAttribute(ds, "unit", unit);
  H5Dclose(ds);
  H5Sclose(space);
}

}  // namespace

void Hdf5Writer::End(bool complete, const std::string& message) {
  hid_t file = H5Fcreate(path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0) throw Error("cannot write result file '" + path_ + "'");
  Dataset(file, "time", times_, "s");
  for (size_t i = 0; i < outputs_.size(); ++i) Dataset(file, outputs_[i].name, columns_[i], outputs_[i].unit);
  StringAttribute(file, "model", info_.model_name);
  DoubleAttribute(file, "complete", complete ? 1.0 : 0.0);
  StringAttribute(file, "message", message);
  hid_t params = H5Gcreate2(file, "parameters", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  for (const auto& [name, v] : info_.parameters) DoubleAttribute(params, name.c_str(), v);
  H5Gclose(params);
  hid_t stats = H5Gcreate2(file, "stats", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  for (const auto& [name, v] : info_.stats) DoubleAttribute(stats, name.c_str(), v);
  H5Gclose(stats);
  H5Fclose(file);
}

std::unique_ptr<run::ResultSink> OpenWriter(const std::string& path, const RunInfo& info) {
  auto ends = [&](const char* ext) {
    const size_t n = std::strlen(ext);
    return path.size() >= n && path.compare(path.size() - n, n, ext) == 0;
  };
  if (ends(".csv")) return std::make_unique<CsvWriter>(path);
  if (ends(".h5") || ends(".hdf5")) return std::make_unique<Hdf5Writer>(path, info);
  throw Error("result file '" + path + "': the extension must be .csv, .h5 or .hdf5");
}

}  // namespace netdae::results
