// An owned aerial_image and a view of its pixels, for the C ABI tests (destroyed with the object).
#pragma once

#include "aerial/aerial.h"

struct TestImage {
  aerial_image* image = nullptr;
  aerial_image_view view{};

  TestImage() = default;
  TestImage(const TestImage&) = delete;
  TestImage& operator=(const TestImage&) = delete;
  ~TestImage() { aerial_image_destroy(image); }

  // Takes over img (NULL: none) and borrows its view.
  void reset(aerial_image* img = nullptr) {
    aerial_image_destroy(image);
    image = img;
    view = aerial_image_view{};
    if (img) aerial_image_borrow(img, &view);
  }
  aerial_status load(const aerial_context* context, const char* path) {
    aerial_image* img = nullptr;
    const aerial_status s = aerial_image_load(context, path, &img);
    reset(img);
    return s;
  }
  aerial_status load(const char* path) { return load(nullptr, path); }
  aerial_status create(int32_t width, int32_t height, int32_t format, int32_t transfer) {
    aerial_image* img = nullptr;
    const aerial_status s = aerial_image_create(width, height, format, transfer, &img);
    reset(img);
    return s;
  }
};
