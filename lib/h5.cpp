#include "h5.hpp"

#include <cstring>

#include "error.hpp"

namespace gs::h5 {

namespace {
/// HDF5 closes what is still open at exit. After a close that failed (a full disk under an
/// archive being written) its file object is left half closed, and that second close at exit
/// crashes (HDF5 1.10). Every file here is closed by its Handle, and a failed one's temporary
/// is removed by its writer, so the library's exit handler has nothing left to do: it is not
/// registered (this must precede every other HDF5 call, hence a static initialiser).
const bool no_exit_handler = [] {
  H5dont_atexit();
  return true;
}();
}  // namespace

Handle::Handle(hid_t id, Closer closer, const std::string& what) : m_id(id), m_closer(closer) {
  if (id < 0) throw InputError(what);
}

void Handle::reset() {
  if (m_id >= 0 && m_closer) m_closer(m_id);
  m_id = H5I_INVALID_HID;
}

void check(herr_t status, const std::string& what) {
  if (status < 0) throw InputError(what);
}

void silence_errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

Handle create_file(const std::string& path) {
  silence_errors();
  Handle plist(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "cannot create file access list");
  // The 1.8 format keeps the archive readable by every HDF5 still in use.
  check(H5Pset_libver_bounds(plist.get(), H5F_LIBVER_V18, H5F_LIBVER_LATEST),
        "cannot set HDF5 format bounds");
  Handle fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose, "cannot create file creation list");
  check(H5Pset_obj_track_times(fcpl.get(), 0), "cannot disable root group times");
  return {H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), plist.get()), H5Fclose,
          "cannot create HDF5 file " + path};
}

Handle open_file(const std::string& path) {
  silence_errors();
  return {H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
          "cannot open HDF5 file " + path};
}

Handle create_group(hid_t loc, const std::string& path) {
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose, "cannot create link property list");
  check(H5Pset_create_intermediate_group(lcpl.get(), 1), "cannot set intermediate groups");
  Handle gcpl(H5Pcreate(H5P_GROUP_CREATE), H5Pclose, "cannot create group property list");
  check(H5Pset_obj_track_times(gcpl.get(), 0), "cannot disable group times");
  return {H5Gcreate2(loc, path.c_str(), lcpl.get(), gcpl.get(), H5P_DEFAULT), H5Gclose,
          "cannot create group " + path};
}

Handle open_group(hid_t loc, const std::string& path) {
  return {H5Gopen2(loc, path.c_str(), H5P_DEFAULT), H5Gclose, "missing group " + path};
}

Handle open_dataset(hid_t loc, const std::string& path) {
  return {H5Dopen2(loc, path.c_str(), H5P_DEFAULT), H5Dclose, "missing dataset " + path};
}

bool exists(hid_t loc, const std::string& path) {
  // Walk the path so that a missing intermediate group answers false instead of failing.
  std::size_t pos = 0;
  while (true) {
    pos = path.find('/', pos + 1);
    const std::string prefix = path.substr(0, pos);
    if (H5Lexists(loc, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (pos == std::string::npos) return true;
  }
}

RowSelection select_rows(hid_t dataset, hsize_t start, hsize_t count, const std::string& what) {
  RowSelection rows;
  rows.file_space = Handle(H5Dget_space(dataset), H5Sclose, what + ": cannot get dataspace");
  const int rank = H5Sget_simple_extent_ndims(rows.file_space.get());
  if (rank <= 0) throw InputError(what + ": not a series");
  std::vector<hsize_t> offset(static_cast<std::size_t>(rank), 0), extent(offset.size());
  H5Sget_simple_extent_dims(rows.file_space.get(), extent.data(), nullptr);
  offset[0] = start;
  extent[0] = count;
  check(H5Sselect_hyperslab(rows.file_space.get(), H5S_SELECT_SET, offset.data(), nullptr, extent.data(), nullptr),
        what + ": bad selection");
  rows.memory_space = Handle(H5Screate_simple(rank, extent.data(), nullptr), H5Sclose, what + ": cannot create memory space");
  return rows;
}

std::vector<hsize_t> shape(hid_t dataset) {
  Handle space(H5Dget_space(dataset), H5Sclose, "cannot get dataspace");
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) throw InputError("cannot get dataset rank");
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

namespace {
Handle fixed_string_type(std::size_t size) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "cannot copy string type");
  check(H5Tset_size(type.get(), size == 0 ? 1 : size), "cannot size string type");
  check(H5Tset_strpad(type.get(), H5T_STR_NULLPAD), "cannot pad string type");
  check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "cannot set string charset");
  return type;
}
}  // namespace

void write_string_attribute(hid_t loc, const std::string& name, const std::string& value) {
  Handle type = fixed_string_type(value.size());
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "cannot create scalar space");
  Handle attr(H5Acreate2(loc, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose, "cannot create attribute " + name);
  const std::string padded = value.empty() ? std::string(1, '\0') : value;
  check(H5Awrite(attr.get(), type.get(), padded.data()), "cannot write attribute " + name);
}

void write_string_array_attribute(hid_t loc, const std::string& name,
                                  const std::vector<std::string>& values) {
  std::size_t width = 1;
  for (const auto& v : values) width = std::max(width, v.size());
  std::string buffer(width * values.size(), '\0');
  for (std::size_t k = 0; k < values.size(); ++k) buffer.replace(k * width, values[k].size(), values[k]);
  Handle type = fixed_string_type(width);
  const hsize_t n = values.size();
  Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose, "cannot create space");
  Handle attr(H5Acreate2(loc, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose, "cannot create attribute " + name);
  check(H5Awrite(attr.get(), type.get(), buffer.data()), "cannot write attribute " + name);
}

void write_int_attribute(hid_t loc, const std::string& name, const std::vector<int>& values) {
  const hsize_t n = values.size();
  Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose, "cannot create space");
  Handle attr(H5Acreate2(loc, name.c_str(), H5T_STD_I32LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose, "cannot create attribute " + name);
  check(H5Awrite(attr.get(), H5T_NATIVE_INT, values.data()), "cannot write attribute " + name);
}

void write_int_scalar_attribute(hid_t loc, const std::string& name, int value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "cannot create space");
  Handle attr(H5Acreate2(loc, name.c_str(), H5T_STD_I32LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose, "cannot create attribute " + name);
  check(H5Awrite(attr.get(), H5T_NATIVE_INT, &value), "cannot write attribute " + name);
}

void write_double_scalar_attribute(hid_t loc, const std::string& name, double value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "cannot create space");
  Handle attr(H5Acreate2(loc, name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose, "cannot create attribute " + name);
  check(H5Awrite(attr.get(), H5T_NATIVE_DOUBLE, &value), "cannot write attribute " + name);
}

void write_double_dataset(hid_t loc, const std::string& path, const std::vector<hsize_t>& dims, const double* data) {
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose,
               path + ": cannot create dataspace");
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose, "cannot create link properties");
  check(H5Pset_create_intermediate_group(lcpl.get(), 1), "cannot set intermediate groups");
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "cannot create dataset properties");
  check(H5Pset_obj_track_times(dcpl.get(), 0), path + ": cannot disable times");
  Handle set(H5Dcreate2(loc, path.c_str(), H5T_IEEE_F64LE, space.get(), lcpl.get(), dcpl.get(), H5P_DEFAULT),
             H5Dclose, "cannot create dataset " + path);
  check(H5Dwrite(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "cannot write " + path);
}

std::string read_string_attribute(hid_t loc, const std::string& name) {
  Handle attr(H5Aopen(loc, name.c_str(), H5P_DEFAULT), H5Aclose, "missing attribute " + name);
  Handle type(H5Aget_type(attr.get()), H5Tclose, "cannot get type of attribute " + name);
  if (H5Tget_class(type.get()) != H5T_STRING)
    throw InputError("attribute " + name + " is not a string (the parameters are text, as h5py writes a str)");
  Handle space(H5Aget_space(attr.get()), H5Sclose, "cannot get space of attribute " + name);
  if (H5Sget_simple_extent_npoints(space.get()) != 1)
    throw InputError("attribute " + name + " holds " + std::to_string(H5Sget_simple_extent_npoints(space.get())) +
                     " strings, not one");
  // Read in the file's own character set: HDF5 does not convert between ASCII and UTF-8.
  const H5T_cset_t cset = H5Tget_cset(type.get());
  if (H5Tis_variable_str(type.get()) > 0) {  // h5py's str, and other writers' variable length
    Handle memtype(H5Tcopy(H5T_C_S1), H5Tclose, "cannot copy string type");
    check(H5Tset_size(memtype.get(), H5T_VARIABLE), "cannot size string type");
    check(H5Tset_cset(memtype.get(), cset), "cannot set string charset");
    char* buffer = nullptr;
    check(H5Aread(attr.get(), memtype.get(), &buffer), "cannot read attribute " + name);
    std::string value = buffer ? std::string(buffer, std::strlen(buffer)) : std::string();
    H5free_memory(buffer);
    return value;
  }
  const std::size_t size = H5Tget_size(type.get());
  if (size == 0 || size > (std::size_t(1) << 24))
    throw InputError("attribute " + name + " has a damaged size (" + std::to_string(size) + " bytes)");
  const H5T_str_t pad = H5Tget_strpad(type.get());
  std::string value(size, '\0');
  Handle memtype = fixed_string_type(size);
  check(H5Tset_cset(memtype.get(), cset), "cannot set string charset");
  check(H5Tset_strpad(memtype.get(), pad), "cannot pad string type");
  check(H5Aread(attr.get(), memtype.get(), value.data()), "cannot read attribute " + name);
  if (pad == H5T_STR_SPACEPAD)  // Fortran's padding
    value.resize(value.find_last_not_of(' ') == std::string::npos ? 0 : value.find_last_not_of(' ') + 1);
  else
    value.resize(value.find('\0') == std::string::npos ? size : value.find('\0'));
  return value;
}

std::vector<int> read_int_attribute(hid_t loc, const std::string& name) {
  Handle attr(H5Aopen(loc, name.c_str(), H5P_DEFAULT), H5Aclose, "missing attribute " + name);
  Handle space(H5Aget_space(attr.get()), H5Sclose, "cannot get space of attribute " + name);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (n < 0 || n > (1 << 16))
    throw InputError("attribute " + name + " has a damaged size (" + std::to_string(n) + " values)");
  std::vector<int> values(static_cast<std::size_t>(n));
  check(H5Aread(attr.get(), H5T_NATIVE_INT, values.data()), "cannot read attribute " + name);
  return values;
}

std::vector<std::string> attribute_names(hid_t loc) {
  H5O_info_t info;
  check(H5Oget_info2(loc, &info, H5O_INFO_NUM_ATTRS), "cannot get object info");
  std::vector<std::string> names;
  for (hsize_t k = 0; k < info.num_attrs; ++k) {
    const ssize_t size =
        H5Aget_name_by_idx(loc, ".", H5_INDEX_NAME, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
    if (size < 0 || size > (1 << 16))
      throw InputError("attribute " + std::to_string(k) + " has a damaged name (length " +
                       std::to_string(size) + ")");
    std::string name(static_cast<std::size_t>(size), '\0');
    H5Aget_name_by_idx(loc, ".", H5_INDEX_NAME, H5_ITER_INC, k, name.data(), name.size() + 1,
                       H5P_DEFAULT);
    names.push_back(name);
  }
  return names;
}

}  // namespace gs::h5
