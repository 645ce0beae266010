// Camera capture through libcamera, inside the media component (libaerial_media.so).
#include <string>
#include <vector>

#include "core/common/error.hpp"
#include "core/io/image_io.hpp"

#if defined(AERIAL_HAVE_LIBCAMERA)
#include <libcamera/libcamera.h>
#include <libcamera/logging.h>
#include <sys/mman.h>

#include <chrono>
#include <condition_variable>
#include <cstring>
#include <memory>
#include <mutex>
#endif

namespace aerial::media {

#if !defined(AERIAL_HAVE_LIBCAMERA)

bool capture_available() { return false; }
std::vector<std::string> capture_camera_ids() {
  fail(ErrorKind::Unsupported,
       "camera capture: this libaerial_media was built without libcamera "
       "(configure with -DAERIAL_WITH_LIBCAMERA=ON and libcamera-dev installed)");
}
OwnedImage capture_frame(int, int) {
  capture_camera_ids();
  return {};
}

#else

namespace {

// One CameraManager per process (libcamera allows only one), started on first use. libcamera's
// own logging is silenced: a plug-in must not write to the host application's stderr.
libcamera::CameraManager& manager() {
  static std::unique_ptr<libcamera::CameraManager> cm = [] {
    libcamera::logSetTarget(libcamera::LoggingTargetNone);
    auto m = std::make_unique<libcamera::CameraManager>();
    if (const int rc = m->start(); rc != 0)
      fail(ErrorKind::Io, "camera capture: libcamera CameraManager::start failed (",
           std::strerror(-rc), ")");
    return m;
  }();
  return *cm;
}

std::mutex g_capture_mutex;

}  // namespace

bool capture_available() { return true; }

std::vector<std::string> capture_camera_ids() {
  std::lock_guard<std::mutex> lock(g_capture_mutex);
  std::vector<std::string> ids;
  for (const auto& c : manager().cameras()) ids.push_back(c->id());
  return ids;
}

OwnedImage capture_frame(int index, int timeout_ms) {
  using namespace libcamera;
  std::lock_guard<std::mutex> lock(g_capture_mutex);
  const auto cameras = manager().cameras();
  if (index < 0 || index >= static_cast<int>(cameras.size()))
    fail(ErrorKind::NotFound, "camera index = ", index, ": ", cameras.size(),
         " camera(s) found by libcamera");
  if (timeout_ms <= 0 || timeout_ms > 600000)
    fail(ErrorKind::InvalidArgument, "timeout_ms = ", timeout_ms, ": must be in [1, 600000]");
  std::shared_ptr<Camera> cam = cameras[index];
  if (cam->acquire() != 0) fail(ErrorKind::Io, "camera '", cam->id(), "': busy (acquire failed)");
  struct Release {
    std::shared_ptr<Camera> c;
    ~Release() { c->release(); }
  } release{cam};

  std::unique_ptr<CameraConfiguration> config =
      cam->generateConfiguration({StreamRole::StillCapture});
  if (!config || config->empty())
    fail(ErrorKind::Io, "camera '", cam->id(), "': no still-capture configuration");
  StreamConfiguration& sc = config->at(0);
  sc.pixelFormat = formats::RGB888;  // DRM RG24: bytes B, G, R in memory
  if (config->validate() == CameraConfiguration::Invalid || cam->configure(config.get()) != 0)
    fail(ErrorKind::Io, "camera '", cam->id(), "': cannot configure a 24-bit RGB stream");
  const bool bgr = sc.pixelFormat == formats::RGB888;
  if (!bgr && sc.pixelFormat != formats::BGR888)
    fail(ErrorKind::Unsupported, "camera '", cam->id(), "': delivers ", sc.pixelFormat.toString(),
         ", not 24-bit RGB");

  FrameBufferAllocator allocator(cam);
  Stream* stream = sc.stream();
  if (allocator.allocate(stream) < 0 || allocator.buffers(stream).empty())
    fail(ErrorKind::Io, "camera '", cam->id(), "': cannot allocate frame buffers");
  FrameBuffer* buffer = allocator.buffers(stream)[0].get();
  std::unique_ptr<Request> request = cam->createRequest();
  if (!request || request->addBuffer(stream, buffer) != 0)
    fail(ErrorKind::Io, "camera '", cam->id(), "': cannot create a capture request");

  std::mutex m;
  std::condition_variable cv;
  bool done = false;
  Request::Status status = Request::RequestPending;
  struct Handler {
    std::mutex* m;
    std::condition_variable* cv;
    bool* done;
    Request::Status* status;
    void complete(Request* r) {
      std::lock_guard<std::mutex> l(*m);
      *status = r->status();
      *done = true;
      cv->notify_all();
    }
  } handler{&m, &cv, &done, &status};
  cam->requestCompleted.connect(&handler, &Handler::complete);
  if (cam->start() != 0) fail(ErrorKind::Io, "camera '", cam->id(), "': start failed");
  const int queued = cam->queueRequest(request.get());
  {
    std::unique_lock<std::mutex> l(m);
    if (queued == 0) cv.wait_for(l, std::chrono::milliseconds(timeout_ms), [&] { return done; });
  }
  cam->stop();
  cam->requestCompleted.disconnect(&handler, &Handler::complete);
  if (queued != 0) fail(ErrorKind::Io, "camera '", cam->id(), "': queueRequest failed");
  if (!done)
    fail(ErrorKind::Io, "camera '", cam->id(), "': no frame within timeout_ms = ", timeout_ms);
  if (status != Request::RequestComplete)
    fail(ErrorKind::Io, "camera '", cam->id(), "': capture cancelled");

  const FrameBuffer::Plane& plane = buffer->planes()[0];
  const std::size_t length = plane.length;
  void* map = mmap(nullptr, plane.offset + length, PROT_READ, MAP_SHARED, plane.fd.get(), 0);
  if (map == MAP_FAILED)
    fail(ErrorKind::Io, "camera '", cam->id(), "': cannot map the frame buffer");
  OwnedImage img;
  const int w = static_cast<int>(sc.size.width), h = static_cast<int>(sc.size.height);
  const std::size_t row = static_cast<std::size_t>(w) * 3;
  if (sc.stride < row || static_cast<std::size_t>(sc.stride) * (h - 1) + row > length) {
    munmap(map, plane.offset + length);
    fail(ErrorKind::Io, "camera '", cam->id(), "': frame buffer smaller than ", w, "x", h, " RGB");
  }
  img.bytes = MallocBytes::zeroed(row * h);
  const unsigned char* src = static_cast<const unsigned char*>(map) + plane.offset;
  for (int y = 0; y < h; ++y)
    std::memcpy(img.bytes.data() + row * y, src + static_cast<std::size_t>(sc.stride) * y, row);
  munmap(map, plane.offset + length);
  img.view.data = img.bytes.data();
  img.view.width = w;
  img.view.height = h;
  img.view.stride_bytes = static_cast<std::int64_t>(row);
  img.view.format = bgr ? PixelFormat::BGR8 : PixelFormat::RGB8;
  img.view.transfer = Transfer::Srgb;
  return img;
}

#endif

}  // namespace aerial::media
