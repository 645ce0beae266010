#include "core/io/media.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <mutex>

#include "core/common/error.hpp"

namespace aerial {
namespace {

constexpr const char* kModuleName = "libaerial_media.so";

struct Loaded {
  const aerial_media_api* api = nullptr;
  std::string reason;  // why api is null
};

std::string loader_error() {
  const char* e = dlerror();
  return e ? e : "unknown dlopen error";
}

// Opens `path` and checks the entry point and the table's version; "" on success.
std::string try_open(const std::string& path, const aerial_media_api** api) {
  void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) return loader_error();
  auto entry = reinterpret_cast<aerial_media_entry_fn>(dlsym(h, AERIAL_MEDIA_ENTRY));
  if (!entry) {
    std::string e = path + ": no " AERIAL_MEDIA_ENTRY " symbol";
    dlclose(h);
    return e;
  }
  const aerial_media_api* a = entry(AERIAL_MEDIA_API_VERSION);
  if (!a || a->version != AERIAL_MEDIA_API_VERSION || a->struct_size < sizeof(aerial_media_api)) {
    dlclose(h);
    return path + ": media interface version mismatch (libaerial expects " +
           std::to_string(AERIAL_MEDIA_API_VERSION) + ")";
  }
  *api = a;  // the module stays loaded for the life of the process
  return "";
}

Loaded load() {
  Loaded out;
  // secure_getenv: a set-user-ID program does not load a module its caller names
#if defined(__GLIBC__)
  const char* env = secure_getenv("AERIAL_MEDIA_MODULE");
#else
  const char* env = std::getenv("AERIAL_MEDIA_MODULE");
#endif
  if (env && *env) {
    const std::string e = try_open(env, &out.api);
    if (!out.api) out.reason = "AERIAL_MEDIA_MODULE=" + std::string(env) + ": " + e;
    return out;
  }
  std::string tried;
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&media_module), &info) && info.dli_fname) {
    std::string self = info.dli_fname;
    const auto slash = self.find_last_of('/');
    if (slash != std::string::npos) {
      const std::string path = self.substr(0, slash + 1) + kModuleName;
      const std::string e = try_open(path, &out.api);
      if (out.api) return out;
      tried = e + "; ";
    }
  }
  const std::string e = try_open(kModuleName, &out.api);
  if (!out.api) out.reason = tried + e;
  return out;
}

const Loaded& loaded() {
  static const Loaded l = load();
  return l;
}

}  // namespace

const aerial_media_api* media_module() { return loaded().api; }

std::string media_unavailable_reason() { return loaded().reason; }

const aerial_media_api& require_media(const char* what) {
  const Loaded& l = loaded();
  if (!l.api)
    fail(ErrorKind::Unsupported, what, " the aerial media component (", kModuleName,
         " next to libaerial.so); this build/installation has none (", l.reason, ")");
  return *l.api;
}

void media_fail(const aerial_media_error& err, const std::string& context) {
  ErrorKind kind = ErrorKind::Io;
  if (err.kind >= 0 && err.kind <= static_cast<int>(ErrorKind::OutOfMemory))
    kind = static_cast<ErrorKind>(err.kind);
  fail(kind, context, err.message);
}

}  // namespace aerial
