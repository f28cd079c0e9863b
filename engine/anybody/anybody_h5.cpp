// .anydata.h5 through Debian's libhdf5 (C API).
#include "anybody/anybody_results.hpp"

#include "util/error.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cstring>
#include <functional>
#include <memory>

// HDF5 1.10 (Debian 12) and 1.12+ name the link and object info calls differently.
#if H5_VERSION_GE(1, 12, 0)
using LinkInfo = H5L_info2_t;
using ObjectInfo = H5O_info2_t;
#define ROSEMOTION_H5_ITERATE H5Literate2
#define ROSEMOTION_H5_OBJECT_INFO(loc, name, info) H5Oget_info_by_name3(loc, name, info, H5O_INFO_BASIC, H5P_DEFAULT)
#else
using LinkInfo = H5L_info_t;
using ObjectInfo = H5O_info_t;
#define ROSEMOTION_H5_ITERATE H5Literate
#define ROSEMOTION_H5_OBJECT_INFO(loc, name, info) H5Oget_info_by_name2(loc, name, info, H5O_INFO_BASIC, H5P_DEFAULT)
#endif

namespace rosemotion {

namespace {

// Closes an HDF5 id when it goes out of scope.
struct Hid {
    hid_t id = H5I_INVALID_HID;
    herr_t (*close)(hid_t) = nullptr;
    Hid(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
    Hid(const Hid&) = delete;
    Hid& operator=(const Hid&) = delete;
    ~Hid() {
        if (id >= 0 && close) close(id);
    }
    explicit operator bool() const { return id >= 0; }
};

// HDF5 prints its error stack to stderr by default; we report our own errors.
void quiet_hdf5() {
    static bool done = false;
    if (!done) {
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
        done = true;
    }
}

std::string read_string_attribute(hid_t obj, const char* name) {
    if (H5Aexists(obj, name) <= 0) return {};
    Hid attr(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
    if (!attr) return {};
    Hid type(H5Aget_type(attr.id), H5Tclose);
    if (!type || H5Tget_class(type.id) != H5T_STRING) return {};
    if (H5Tis_variable_str(type.id) > 0) {
        Hid mem(H5Tcopy(H5T_C_S1), H5Tclose);
        H5Tset_size(mem.id, H5T_VARIABLE);
        char* s = nullptr;
        if (H5Aread(attr.id, mem.id, &s) < 0 || !s) return {};
        std::string out(s);
        H5free_memory(s);
        return out;
    }
    std::size_t n = H5Tget_size(type.id);
    std::string buf(n + 1, '\0');
    Hid mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem.id, n + 1);
    H5Tset_strpad(mem.id, H5T_STR_NULLTERM);
    if (H5Aread(attr.id, mem.id, buf.data()) < 0) return {};
    buf.resize(std::strlen(buf.c_str()));
    return buf;
}

struct Walk {
    H5Results* out;
    std::string error;
};

herr_t visit(hid_t group, const char* name, const LinkInfo* info, void* data);

void walk_group(hid_t group, const std::string& h5_path, Walk& w) {
    hsize_t idx = 0;
    struct Ctx {
        Walk* w;
        std::string base;
    } ctx{&w, h5_path};
    ROSEMOTION_H5_ITERATE(group, H5_INDEX_NAME, H5_ITER_INC, &idx, visit, &ctx);
}

herr_t visit(hid_t group, const char* name, const LinkInfo* info, void* data) {
    struct Ctx {
        Walk* w;
        std::string base;
    };
    auto* ctx = static_cast<Ctx*>(data);
    Walk& w = *ctx->w;
    std::string h5_path = (ctx->base == "/" ? "/" : ctx->base + "/") + name;
    if (info->type != H5L_TYPE_HARD) {
        // AnyBody writes hard links only; note others without following them.
        H5Entry e;
        e.h5_path = h5_path;
        e.path = h5_path;
        e.class_name = info->type == H5L_TYPE_SOFT ? "HDF5 soft link" : "HDF5 external link";
        w.out->entries.push_back(std::move(e));
        return 0;
    }
    ObjectInfo oinfo;
    if (ROSEMOTION_H5_OBJECT_INFO(group, name, &oinfo) < 0) {
        w.error = "cannot read the object " + h5_path;
        return -1;
    }
    Hid obj(H5Oopen(group, name, H5P_DEFAULT), H5Oclose);
    if (!obj) {
        w.error = "cannot open the object " + h5_path;
        return -1;
    }
    H5Entry e;
    e.h5_path = h5_path;
    e.path = read_string_attribute(obj.id, "CompleteName");
    if (e.path.empty()) e.path = h5_path;
    e.class_name = read_string_attribute(obj.id, "ClassName");
    e.ref_target = read_string_attribute(obj.id, "RefTarget");
    if (oinfo.type == H5O_TYPE_DATASET) {
        e.dataset = true;
        Hid space(H5Dget_space(obj.id), H5Sclose);
        int rank = space ? H5Sget_simple_extent_ndims(space.id) : -1;
        if (rank < 0) {
            w.error = "cannot read the shape of " + h5_path;
            return -1;
        }
        std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
        if (rank > 0) H5Sget_simple_extent_dims(space.id, dims.data(), nullptr);
        for (hsize_t d : dims) e.shape.push_back(static_cast<std::size_t>(d));
        w.out->entries.push_back(std::move(e));
    } else if (oinfo.type == H5O_TYPE_GROUP) {
        w.out->entries.push_back(std::move(e));
        walk_group(obj.id, h5_path, w);
        if (!w.error.empty()) return -1;
    }
    return 0;
}

}  // namespace

H5Results read_anydata_h5_index(const std::string& path) {
    quiet_hdf5();
    H5Results r;
    r.file = path;
    if (H5Fis_hdf5(path.c_str()) <= 0)
        throw InputError(path, "not an HDF5 file (or damaged): an .anydata.h5 saved by AnyBody was expected");
    Hid f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    if (!f) throw InputError(path, "cannot open the HDF5 file (damaged or truncated?)");
    if (H5Lexists(f.id, "Output", H5P_DEFAULT) <= 0)
        throw InputError(path, "no /Output group: not a study output saved by AnyBody (\"Save data\")");
    Walk w{&r, {}};
    walk_group(f.id, "/", w);
    if (!w.error.empty()) throw InputError(path, w.error);
    for (const auto& e : r.entries)
        if (e.h5_path == "/Output") r.study_output = e.path;
    return r;
}

Series read_anydata_h5_series(const H5Results& index, const std::string& want) {
    auto by_model = [&](const std::string& p) -> const H5Entry* {
        for (const auto& e : index.entries)
            if (e.path == p) return &e;
        return nullptr;
    };
    auto by_h5 = [&](const std::string& p) -> const H5Entry* {
        for (const auto& e : index.entries)
            if (e.h5_path == p) return &e;
        return nullptr;
    };
    // Candidate full model paths for what the user typed.
    std::vector<std::string> candidates;
    const H5Entry* hit = nullptr;
    if (!want.empty() && want[0] == '/') {
        hit = by_h5(want);
    } else {
        candidates.push_back(want);
        const std::string& so = index.study_output;  // e.g. Main.MyStudy.Output
        if (!so.empty()) {
            candidates.push_back(so + "." + want);
            auto dot = so.rfind('.');
            if (dot != std::string::npos) candidates.push_back(so.substr(0, dot) + "." + want);  // Output.X
        }
    }
    std::string resolved;
    const H5Entry* folder = nullptr;  // the path names a group
    for (const auto& c : candidates) {
        if (hit) break;
        // Follow AnyRefObject references: replace the longest prefix that is a reference by its target.
        std::string p = c;
        for (int hop = 0; hop < 32 && !hit; ++hop) {
            const H5Entry* e = by_model(p);
            if (e && e->dataset) {
                hit = e;
                break;
            }
            if (e && !e->ref_target.empty()) {
                p = e->ref_target;
                continue;
            }
            if (e) {
                folder = e;
                break;
            }
            bool moved = false;
            for (std::size_t cut = p.rfind('.'); cut != std::string::npos && cut > 0; cut = p.rfind('.', cut - 1)) {
                const H5Entry* pre = by_model(p.substr(0, cut));
                if (pre && !pre->ref_target.empty()) {
                    p = pre->ref_target + p.substr(cut);
                    moved = true;
                    break;
                }
                if (cut == 0) break;
            }
            if (!moved) break;
        }
        if (hit) resolved = p;
    }
    if (hit && !hit->dataset) {
        folder = hit;
        hit = nullptr;
    }
    if (!hit) {
        std::vector<std::string> names;
        for (const auto& e : index.entries)
            if (e.dataset) names.push_back(e.path);
        std::string last = want.substr(want.find_last_of("./") == std::string::npos ? 0 : want.find_last_of("./") + 1);
        std::string hint;
        int n = 0;
        for (const auto& nm : names)
            if (n < 5 && nm.size() >= last.size() && nm.compare(nm.size() - last.size(), last.size(), last) == 0)
                hint += std::string(n++ ? ", " : " (did you mean ") + nm;
        hint = n ? hint + "?)" : " (`anybody results FILE --list` lists what it holds)";
        if (folder)
            throw InputError(index.file, "\"" + want + "\" is a folder (" + folder->class_name +
                                             "), not a series; the "
                                             "series in it are listed by `anybody results FILE --list`");
        throw InputError(index.file, "no series \"" + want + "\"" + hint);
    }
    quiet_hdf5();
    Hid f(H5Fopen(index.file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    if (!f) throw InputError(index.file, "cannot open the HDF5 file");
    Hid d(H5Dopen2(f.id, hit->h5_path.c_str(), H5P_DEFAULT), H5Dclose);
    if (!d) throw InputError(index.file, "cannot open the dataset " + hit->h5_path);
    Hid type(H5Dget_type(d.id), H5Tclose);
    H5T_class_t cls = H5Tget_class(type.id);
    if (cls != H5T_FLOAT && cls != H5T_INTEGER)
        throw InputError(index.file, hit->h5_path + " holds no numbers (HDF5 type class " + std::to_string(cls) + ")");
    Series s;
    s.path = want;
    s.resolved = hit->path.empty() ? resolved : hit->path;
    s.shape = hit->shape;
    std::size_t n = 1;
    for (auto k : s.shape) n *= k;
    s.data.assign(n, 0.0);
    if (n > 0 && H5Dread(d.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, s.data.data()) < 0)
        throw InputError(index.file, "cannot read the dataset " + hit->h5_path);
    return s;
}

}  // namespace rosemotion
