#include "core/io/media.hpp"

#include <dlfcn.h>
#include <elf.h>
#include <fcntl.h>
#include <link.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <mutex>

#include "core/common/error.hpp"

namespace aerial {
namespace {

constexpr const char* kModuleName = "libaerial_media.so";

std::string errno_text(int e) { return std::strerror(e); }

// Where libaerial (or the program that holds the core) is, and the working directory, both as
// absolute paths taken when the library loads (the constructor below), before a caller can chdir:
// the module is looked for there and nowhere else.
struct Origin {
  std::string self;    // the library's (or program's) own file, resolved (realpath)
  std::string dir;     // its directory, ending in '/'
  std::string cwd;     // the working directory at load time, for a relative $AERIAL_MEDIA_MODULE
  std::string reason;  // why self is empty
};

Origin find_origin() {
  Origin o;
  if (char* c = getcwd(nullptr, 0)) {
    o.cwd = c;
    std::free(c);
  }
  Dl_info info{};
  struct link_map* map = nullptr;
  if (!dladdr1(reinterpret_cast<void*>(&media_module), &info, reinterpret_cast<void**>(&map),
               RTLD_DL_LINKMAP) ||
      !map) {
    o.reason = "dladdr cannot name the file that holds libaerial";
    return o;
  }
  // The main program's link map has an empty name (dladdr would give argv[0], which may be a
  // bare name found on PATH): the kernel's own record of the executable instead.
  const char* name = map->l_name && map->l_name[0] ? map->l_name : "/proc/self/exe";
  char* real = realpath(name, nullptr);
  if (!real) {
    o.reason = std::string("cannot resolve '") + name + "': " + errno_text(errno);
    return o;
  }
  o.self = real;
  std::free(real);
  o.dir = o.self.substr(0, o.self.find_last_of('/') + 1);
  return o;
}

const Origin& origin() {
  static const Origin o = find_origin();
  return o;
}

// Resolved while the library loads (dlopen or program start): the working directory is then
// still the one the library was found relative to.
__attribute__((constructor)) void resolve_origin_at_load() { (void)origin(); }

// The ELF identity the module must share with libaerial: class, byte order, OS ABI, machine.
struct ElfIdentity {
  unsigned char cls = 0, data = 0, osabi = 0;
  ElfW(Half) machine = 0;
};

bool transient(int e) {
  return e == ENOENT || e == EMFILE || e == ENFILE || e == ENOMEM || e == EINTR || e == EAGAIN;
}

// Reads and checks the ELF header of `path`: a regular file, a shared object of libaerial's own
// class, byte order and machine, long enough to hold its program headers, its loadable segments
// and its section headers. "" when it may be handed to dlopen; otherwise what is wrong.
std::string check_elf(const std::string& path, const ElfIdentity* want, ElfIdentity* got) {
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int e = errno;
    return "cannot open: " + errno_text(e) + (transient(e) ? " (tried again on the next use)" : "");
  }
  struct Closer {
    int fd;
    ~Closer() { close(fd); }
  } closer{fd};
  struct stat st;
  if (fstat(fd, &st) != 0) return "cannot stat: " + errno_text(errno);
  if (!S_ISREG(st.st_mode)) return "not a regular file";
  ElfW(Ehdr) h;
  const ssize_t n = pread(fd, &h, sizeof h, 0);
  if (n < 0) return "cannot read: " + errno_text(errno);
  if (static_cast<std::size_t>(n) < sizeof h || std::memcmp(h.e_ident, ELFMAG, SELFMAG) != 0)
    return "not an ELF file (" + std::to_string(st.st_size) + " bytes)";
  if (h.e_ident[EI_CLASS] != (sizeof(void*) == 8 ? ELFCLASS64 : ELFCLASS32))
    return "an ELF file of another class (" +
           std::string(h.e_ident[EI_CLASS] == ELFCLASS32 ? "32" : "64") + "-bit, libaerial is " +
           std::to_string(8 * sizeof(void*)) + "-bit)";
  if (got) {
    got->cls = h.e_ident[EI_CLASS];
    got->data = h.e_ident[EI_DATA];
    got->osabi = h.e_ident[EI_OSABI];
    got->machine = h.e_machine;
  }
  if (want && (h.e_ident[EI_DATA] != want->data || h.e_machine != want->machine))
    return "an ELF file for another machine (e_machine " + std::to_string(h.e_machine) +
           ", libaerial's " + std::to_string(want->machine) + ")";
  if (h.e_type != ET_DYN) return "not a shared object (ELF type " + std::to_string(h.e_type) + ")";
  if (h.e_ehsize != sizeof h || (h.e_phnum && h.e_phentsize != sizeof(ElfW(Phdr))) ||
      (h.e_shnum && h.e_shentsize != sizeof(ElfW(Shdr))))
    return "a malformed ELF header (header or table entry sizes)";
  const auto size = static_cast<unsigned long long>(st.st_size);
  const unsigned long long ph_end = static_cast<unsigned long long>(h.e_phoff) +
                                    static_cast<unsigned long long>(h.e_phnum) * h.e_phentsize;
  const unsigned long long sh_end = static_cast<unsigned long long>(h.e_shoff) +
                                    static_cast<unsigned long long>(h.e_shnum) * h.e_shentsize;
  if (h.e_phnum == 0) return "an ELF file with no program headers";
  if (ph_end > size || sh_end > size)
    return "truncated: " + std::to_string(size) + " bytes, its headers end at byte " +
           std::to_string(ph_end > sh_end ? ph_end : sh_end);
  for (unsigned i = 0; i < h.e_phnum; ++i) {
    ElfW(Phdr) p;
    if (pread(fd, &p, sizeof p, static_cast<off_t>(h.e_phoff + i * sizeof p)) !=
        static_cast<ssize_t>(sizeof p))
      return "cannot read its program headers";
    if (p.p_type == PT_LOAD && static_cast<unsigned long long>(p.p_offset) + p.p_filesz > size)
      return "truncated: " + std::to_string(size) + " bytes, a loadable segment ends at byte " +
             std::to_string(static_cast<unsigned long long>(p.p_offset) + p.p_filesz);
  }
  return "";
}

const ElfIdentity* own_identity() {
  static const ElfIdentity* id = []() -> const ElfIdentity* {
    static ElfIdentity mine;
    const Origin& o = origin();
    if (o.self.empty()) return nullptr;
    return check_elf(o.self, nullptr, &mine).empty() ? &mine : nullptr;
  }();
  return id;
}

std::string loader_error() {
  const char* e = dlerror();
  return e ? e : "unknown dlopen error";
}

// A NUL within the first `capacity` bytes of s.
bool terminated(const char* s, std::size_t capacity) {
  return s && std::memchr(s, '\0', capacity) != nullptr;
}

// Checks the table the module's entry point returned: "" when every field is usable.
std::string check_table(const aerial_media_api* a) {
  if (!a) return "the entry point returned no table (the module speaks another version)";
  if (a->version != AERIAL_MEDIA_API_VERSION)
    return "media interface version " + std::to_string(a->version) + " (libaerial expects " +
           std::to_string(AERIAL_MEDIA_API_VERSION) + ")";
  if (a->struct_size < sizeof(aerial_media_api))
    return "its table is " + std::to_string(a->struct_size) + " bytes (libaerial expects " +
           std::to_string(sizeof(aerial_media_api)) + ")";
  if (!terminated(a->description, kMediaDescriptionMax))
    return "its description is missing or longer than " + std::to_string(kMediaDescriptionMax) +
           " bytes";
  const struct {
    const char* name;
    bool set;
  } fns[] = {{"video_open", a->video_open != nullptr},
             {"video_read", a->video_read != nullptr},
             {"video_close", a->video_close != nullptr},
             {"capture_available", a->capture_available != nullptr},
             {"capture_camera_count", a->capture_camera_count != nullptr},
             {"capture_camera_id", a->capture_camera_id != nullptr},
             {"capture_frame", a->capture_frame != nullptr},
             {"release", a->release != nullptr}};
  for (const auto& f : fns)
    if (!f.set) return std::string("its function ") + f.name + " is NULL";
  return "";
}

// Checks `path` (an absolute path), opens it and checks its table; "" on success.
std::string try_open(const std::string& path, const aerial_media_api** api) {
  const std::string bad = check_elf(path, own_identity(), nullptr);
  if (!bad.empty()) return path + ": " + bad;
  void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) return loader_error();
  auto entry = reinterpret_cast<aerial_media_entry_fn>(dlsym(h, AERIAL_MEDIA_ENTRY));
  if (!entry) {
    std::string e = path + ": no " AERIAL_MEDIA_ENTRY " symbol";
    dlclose(h);
    return e;
  }
  const aerial_media_api* a = entry(AERIAL_MEDIA_API_VERSION);
  const std::string wrong = check_table(a);
  if (!wrong.empty()) {
    dlclose(h);
    return path + ": " + wrong;
  }
  *api = a;  // the module stays loaded for the life of the process
  return "";
}

// One attempt: the module's table, or nullptr and *reason.
const aerial_media_api* load(std::string* reason) {
  const aerial_media_api* api = nullptr;
  // secure_getenv: a set-user-ID program does not load a module its caller names
#if defined(__GLIBC__)
  const char* env = secure_getenv("AERIAL_MEDIA_MODULE");
#else
  const char* env = std::getenv("AERIAL_MEDIA_MODULE");
#endif
  const Origin& o = origin();
  if (env && *env) {
    std::string path = env;
    if (path[0] != '/') {
      if (o.cwd.empty()) {
        *reason = "AERIAL_MEDIA_MODULE=" + path +
                  ": a relative path, and the working directory at load time is unknown";
        return nullptr;
      }
      path = o.cwd + "/" + path;  // relative to where the process was when libaerial loaded
    }
    const std::string e = try_open(path, &api);
    if (!api) *reason = "AERIAL_MEDIA_MODULE=" + std::string(env) + ": " + e;
    return api;
  }
  if (o.dir.empty()) {
    *reason = "libaerial's own directory is unknown (" + o.reason + ")";
    return nullptr;
  }
  const std::string e = try_open(o.dir + kModuleName, &api);
  if (!api) *reason = e;
  return api;
}

// A loaded module is kept for the process; a failed load is tried again on the next use (the
// file may appear later, a descriptor limit may pass), so no failure is remembered.
std::mutex g_load_mutex;
std::atomic<const aerial_media_api*> g_api{nullptr};

const aerial_media_api* loaded(std::string* reason) {
  if (const aerial_media_api* a = g_api.load(std::memory_order_acquire)) return a;
  std::lock_guard<std::mutex> lock(g_load_mutex);
  if (const aerial_media_api* a = g_api.load(std::memory_order_acquire)) return a;
  std::string why;
  const aerial_media_api* a = load(&why);
  if (a) g_api.store(a, std::memory_order_release);
  if (reason) *reason = why;
  return a;
}

}  // namespace

const aerial_media_api* media_module() { return loaded(nullptr); }

std::string media_unavailable_reason() {
  std::string why;
  loaded(&why);
  return why;
}

std::string media_library_directory() { return origin().dir; }

const aerial_media_api& require_media(const char* what) {
  std::string why;
  const aerial_media_api* a = loaded(&why);
  if (!a)
    fail(ErrorKind::Unsupported, what, " the aerial media component (", kModuleName,
         " next to libaerial.so), which did not load: ", why);
  return *a;
}

void media_fail(aerial_media_error& err, const std::string& context) {
  ErrorKind kind = ErrorKind::Io;
  if (err.kind >= 0 && err.kind <= static_cast<int>(ErrorKind::OutOfMemory))
    kind = static_cast<ErrorKind>(err.kind);
  err.message[sizeof err.message - 1] = '\0';  // the module's text, cut at its buffer's end
  fail(kind, context, err.message);
}

OwnedImage adopt_media_pixels(const aerial_media_api& m, aerial_media_pixels& px,
                              const std::string& what) {
  // The buffer is the module's until it is checked: released through it when it is refused.
  auto refuse = [&](const std::string& why) {
    if (px.data) m.release(px.data);
    px.data = nullptr;
    fail(ErrorKind::Io, what, "the media component returned ", why);
  };
  if (!px.data) refuse("no pixels");
  if (px.channels != 3) refuse(std::to_string(px.channels) + " channel(s) (3 expected)");
  if (px.width <= 0 || px.height <= 0 || px.width > kMediaMaxSide || px.height > kMediaMaxSide)
    refuse("a frame of " + std::to_string(px.width) + " x " + std::to_string(px.height) +
           " pixels (each side 1 to " + std::to_string(kMediaMaxSide) + ")");
  if (px.bgr != 0 && px.bgr != 1) refuse("channel order " + std::to_string(px.bgr));
  OwnedImage o;
  const std::size_t row = static_cast<std::size_t>(px.width) * 3;
  o.bytes = MallocBytes::adopt(px.data, row * static_cast<std::size_t>(px.height));
  px.data = nullptr;
  o.view.data = o.bytes.data();
  o.view.width = px.width;
  o.view.height = px.height;
  o.view.stride_bytes = static_cast<std::int64_t>(row);
  o.view.format = px.bgr ? PixelFormat::BGR8 : PixelFormat::RGB8;
  o.view.transfer = Transfer::Srgb;
  return o;
}

}  // namespace aerial
